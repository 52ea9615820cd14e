-- cells_spec: the runner of cached cells (lua/bonelab/cells.lua) on the cells of cells_fixture.lua: every
-- cell computed once, in phases, whatever the number of workers; jobs = 0 and jobs = 2 give the same
-- results; a second run reads them back; a run whose workers stop resumes; a failing cell function; a folder
-- that cannot be written returns nil and a message (the experiment's too); the backend contract; misuse.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local here = arg[0]:match("^(.*/)")
local fixture = dofile(here .. "cells_fixture.lua")
local bl = require "bonelab"
local cells = bl.cells
local core = require "bonelab.experiment_core"
local to_text = require("bonelab.store").to_text

local root = helper.tmpdir()
local N = 10 -- squares; 4 sums

local function listing(dir)
  local p = io.popen("ls -A '" .. dir .. "' 2>/dev/null")
  local names = {}
  for name in p:lines() do names[#names + 1] = name end
  p:close()
  table.sort(names)
  return table.concat(names, " ")
end

-- Every cell of the job has its result, each computed exactly once.
local function check_complete(dir, job)
  local counts = fixture.computed(dir)
  for _, phase in ipairs(job.phases) do
    for _, c in ipairs(phase.cells) do
      assert(cells.read(dir, c.key) ~= nil, c.key .. " has no result")
      assert(counts[c.key] == 1, string.format("%s computed %s times", c.key, tostring(counts[c.key])))
    end
  end
end

local function results(dir, job)
  local out = {}
  for _, phase in ipairs(job.phases) do
    for _, c in ipairs(phase.cells) do out[#out + 1] = c.key .. "=" .. to_text(cells.read(dir, c.key)) end
  end
  return table.concat(out, " ")
end

local function once_in_phases_and_read_back()
  for _, jobs in ipairs({0, 2}) do
    local dir = root .. "/once-" .. jobs
    local job = fixture.job(dir, jobs, N)
    local stats = assert(cells.run(job))
    assert(stats.cells == N + 4 and stats.computed == N + 4 and stats.cached == 0, to_text(stats))
    check_complete(dir, job)
    -- the sums (phase 2) read the squares (phase 1): 3 * (1 + 4 + 9) for the first
    assert(cells.read(dir, "sum01") == 42 and cells.read(dir, "sq03").y == 27)
    -- a second run computes nothing
    local again = assert(cells.run(fixture.job(dir, jobs, N)))
    assert(again.computed == 0 and again.cached == N + 4)
    check_complete(dir, job)
    -- the phase files, claims and logs of finished phases are gone
    assert(not listing(dir):find("phase-", 1, true), listing(dir))
    assert(listing(dir .. "/claims") == "" and listing(dir .. "/logs") == "", listing(dir .. "/claims"))
  end
  assert(results(root .. "/once-0", fixture.job("", 0, N)) == results(root .. "/once-2", fixture.job("", 0, N)))
  -- more workers than cells, and a key that appears twice is one cell
  local dir = root .. "/few"
  local job = fixture.job(dir, 4, 2)
  table.insert(job.phases[1].cells, {key = "sq01", kind = "square", x = 1})
  local stats = assert(cells.run(job))
  assert(stats.cells == 3 and stats.computed == 3)
  assert(fixture.computed(dir).sq01 == 1)
end

-- A child bonelab that runs the job of fixture.job(dir, 2, N), with env; its status and its output.
local function run_child(dir, env)
  local exe = assert(core.executable())
  local chunk = string.format("local fx = dofile(%q); assert(require('bonelab.cells').run(fx.job(%q, 2, %d)))",
                              here .. "cells_fixture.lua", dir, N)
  local log = root .. "/child.log"
  local pid = assert(core.spawn(exe, {exe, "-e", chunk}, {env = env, log = log}))
  local how, code = core.wait(pid)
  return how == "exit" and code == 0, helper.read(log)
end

local function resume_after_stopped_workers()
  local dir = root .. "/stopped"
  -- each worker stops after one cell: the run says so, and each rerun advances
  local ok, out = run_child(dir, {BONELAB_EXPERIMENT_STOP = "1"})
  assert(not ok and out:find("squares: %d+ of 10 cells were not computed %(a worker stopped%); run again to resume"), out)
  local function done()
    local n = 0
    for _ in pairs(fixture.computed(dir)) do n = n + 1 end
    return n
  end
  local first = done()
  assert(first >= 1 and first <= 2, first)
  ok, out = run_child(dir, {BONELAB_EXPERIMENT_STOP = "1"})
  assert(not ok and done() > first, out)
  -- then a run without the stop finishes; nothing finished before is computed again
  local before = done()
  local stats = assert(cells.run(fixture.job(dir, 2, N)))
  assert(stats.cached == before and stats.computed == N + 4 - before, to_text(stats))
  check_complete(dir, fixture.job(dir, 2, N))
  assert(results(dir, fixture.job("", 0, N)) == results(root .. "/once-0", fixture.job("", 0, N)))
  -- issue 16: the phase files, claims and logs of the stopped runs stayed after the one that finished
  assert(not listing(dir):find("phase-", 1, true), listing(dir))
  assert(listing(dir .. "/claims") == "" and listing(dir .. "/logs") == "", listing(dir .. "/claims") .. listing(dir .. "/logs"))
end

-- issue 16: a cell counted as done if its file existed, so a truncated, empty, garbage or edited file, or
-- one cell's file copied over another's, failed every rerun the same way or gave wrong values quietly
local function damaged_files_heal()
  local dir = root .. "/damaged"
  local clean = fixture.job(dir, 0, N)
  assert(cells.run(clean))
  local function path(key) return cells.path(dir, key) end
  local function put(key, text) assert(core.write_atomic(path(key), text)) end
  local whole = helper.read(path("sq01"))
  put("sq01", whole:sub(1, #whole // 2))                          -- truncated
  put("sq02", "")                                                 -- empty
  put("sq03", "\0\1garbage\255")                                  -- garbage
  put("sq04", helper.read(path("sq05")))                          -- another cell's file
  local text = helper.read(path("sum01"))
  put("sum01", (text:gsub("= ?42", "=43")))                       -- a one-byte edit of the value
  assert(helper.read(path("sum01")) ~= text)
  local task = assert(io.popen("ls " .. dir .. "/task-*.lua")):read("l")
  assert(core.write_atomic(task, "return {scale = 1}\n"))         -- an old task file, without a checksum
  local damaged = {"sq01", "sq02", "sq03", "sq04", "sum01"}
  for _, key in ipairs(damaged) do
    local v, why = cells.read(dir, key)
    assert(v == nil and type(why) == "string", key)
  end
  local ok, out = run_child(dir, {})
  assert(ok, out)
  for _, key in ipairs(damaged) do
    assert(out:find("bonelab: '" .. path(key) .. "' ", 1, true), key .. " not named in: " .. out)
  end
  assert(out:find("bonelab: '" .. path("sq04") .. "' holds the value of another key (a copy of another file?): "
                  .. "computing it again", 1, true), out)
  assert(out:find("bonelab: '" .. task .. "' has no checksum line at its end", 1, true), out)
  -- the damaged cells were computed again, the others not, and the results are a clean run's
  local counts = fixture.computed(dir)
  for _, phase in ipairs(clean.phases) do
    for _, c in ipairs(phase.cells) do
      local again = 0
      for _, key in ipairs(damaged) do if key == c.key then again = 1 end end
      assert(counts[c.key] == 1 + again, c.key .. " computed " .. tostring(counts[c.key]) .. " times")
    end
  end
  assert(results(dir, fixture.job("", 0, N)) == results(root .. "/once-0", fixture.job("", 0, N)))
  -- and a rerun says nothing
  ok, out = run_child(dir, {})
  assert(ok and out == "", out)
end

local function failing_cell_function()
  local fail = {{key = "bad1", kind = "fail"}}
  -- in this process the error is raised as it is; the cells before it are kept
  local dir = root .. "/fail-0"
  helper.checkerr("cell bad1 failed on purpose", cells.run, fixture.job(dir, 0, N, fail))
  assert(cells.read(dir, "sq10") ~= nil and cells.read(dir, "bad1") == nil)
  -- in a worker it stops the worker: the run raises with the end of its log; the other cells are done
  dir = root .. "/fail-2"
  local ok, err = pcall(cells.run, fixture.job(dir, 2, N, fail))
  assert(not ok and err:find("squares: 1 of 11 cells were not computed (a worker stopped); run again to resume", 1, true), err)
  assert(err:find("cell bad1 failed on purpose", 1, true), err)
  for i = 1, N do assert(cells.read(dir, string.format("sq%02d", i)) ~= nil) end
  -- a failure of the outside world in the cell function: nil and its message
  helper.checkfail("cannot read 'nothing.blm': no such file or directory",
                   cells.run(fixture.job(root .. "/missing", 0, 2, {{key = "gone", kind = "missing"}})))
  -- a cell function that gives nothing is a mistake
  local f = assert(io.open(root .. "/nothing.lua", "w"))
  f:write("return {setup = function() return function() end end}\n")
  f:close()
  local job = fixture.job(root .. "/nothing", 0, 1)
  job.compute = root .. "/nothing.lua"
  helper.checkerr("the cell function returned no value for cell 'sq01' (square)", cells.run, job)
end

-- issue 16: workers whose logs were on a full disk left them empty, and the run said only "a worker stopped"
local function the_reason_of_a_worker_without_a_log()
  local local_backend = cells.backends["local"]
  cells.backends.full = {
    start = function(run)
      local r = {}
      for k, v in pairs(run) do r[k] = v end
      r.logs = {}
      for k = 1, run.workers do r.logs[k] = "/dev/full" end -- every write fails, as on a full disk
      return local_backend.start(r)
    end,
    running = local_backend.running, stop = local_backend.stop, reasons = local_backend.reasons,
  }
  local job = fixture.job(root .. "/full", 2, N, {{key = "bad1", kind = "fail"}})
  job.backend = "full"
  local ok, err = pcall(cells.run, job)
  cells.backends.full = nil
  assert(not ok and err:find("1 of 11 cells were not computed (a worker stopped); run again to resume", 1, true), err)
  assert(err:find("\nworker %d: [^\n]*cell bad1 failed on purpose"), err)
end

-- A child bonelab running fixture.job(dir, 2, n) with a pause per cell, started in the background; its pid.
local function start_child(dir, n, pause)
  local exe = assert(core.executable())
  local chunk = string.format("local fx = dofile(%q); local job = fx.job(%q, 2, %d); job.task.pause = %g; "
                              .. "assert(require('bonelab.cells').run(job))", here .. "cells_fixture.lua", dir, n, pause)
  return assert(core.spawn(exe, {exe, "-e", chunk}, {log = dir .. ".log"}))
end

-- The pids of the workers of the runs in dir (in their claim files), once there are two.
local function worker_pids(dir)
  local deadline = core.now() + 30
  while core.now() < deadline do
    local p = io.popen("cat '" .. dir .. "'/claims/* 2>/dev/null")
    local pids = {}
    for line in p:lines() do
      local pid = math.tointeger(tonumber(line:match("^%d+")))
      if pid then pids[pid] = true end
    end
    p:close()
    local list = {}
    for pid in pairs(pids) do list[#list + 1] = pid end
    if #list >= 2 then return list end
    core.sleep(0.05)
  end
  error("no workers in " .. dir)
end

local function gone(pids, seconds)
  local deadline = core.now() + seconds
  repeat
    local alive = 0
    for _, pid in ipairs(pids) do if core.kill(pid, "alive") then alive = alive + 1 end end
    if alive == 0 then return true end
    core.sleep(0.05)
  until core.now() > deadline
  return false
end

-- issue 16: after a kill -9 or a SIGTERM of the run, its workers ran to the end of their phase
local function workers_end_with_their_run()
  local dir = root .. "/orphans"
  local pid = start_child(dir, 40, 0.5)
  local workers = worker_pids(dir)
  assert(core.kill(pid, "kill") and core.wait(pid) == "signal")
  assert(gone(workers, 3), "the workers outlived their run")
  -- SIGTERM is Ctrl-C: the run ends its workers, and says what it kept
  dir = root .. "/terminated"
  pid = start_child(dir, 40, 0.5)
  workers = worker_pids(dir)
  assert(core.kill(pid, "term"))
  local how, code = core.wait(pid)
  assert(how == "exit" and code == 1, how .. " " .. code)
  local log = helper.read(dir .. ".log")
  assert(log:find("interrupted: squares: %d+ of 40 cells done and kept; run again to resume"), log)
  assert(gone(workers, 1), "the workers outlived their run")
end

-- issue 16: two runs on one folder claimed cells each in its own folder, and computed almost all twice
local function two_runs_on_one_folder_compute_each_cell_once()
  local dir = root .. "/two"
  local a = start_child(dir, 16, 0.1)
  local b = start_child(dir, 16, 0.1)
  local how, code = core.wait(a)
  assert(how == "exit" and code == 0, helper.read(dir .. ".log"))
  how, code = core.wait(b)
  assert(how == "exit" and code == 0, helper.read(dir .. ".log"))
  local counts = fixture.computed(dir)
  local job = fixture.job(dir, 2, 16)
  for _, phase in ipairs(job.phases) do
    for _, c in ipairs(phase.cells) do
      assert(counts[c.key] == 1, string.format("%s computed %s times", c.key, tostring(counts[c.key])))
    end
  end
  assert(listing(dir .. "/claims") == "" and not listing(dir):find("phase-", 1, true), listing(dir .. "/claims"))
  -- a claim whose owner has died is taken over: a run after a kill -9 computes the cell
  local dead = assert(core.spawn("/bin/sh", {"sh", "-c", "exit 0"}))
  core.wait(dead)
  dir = root .. "/taken-over"
  assert(core.mkdir(dir .. "/claims"))
  assert(core.write_atomic(dir .. "/claims/sq01.0", string.format("%d %s\n", dead, core.hostname())))
  local stats = assert(cells.run(fixture.job(dir, 2, 3)))
  assert(stats.computed == 4 and fixture.computed(dir).sq01 == 1)
  assert(listing(dir .. "/claims") == "", listing(dir .. "/claims"))
end

local function unwritable_folders()
  local file = root .. "/a-file"
  assert(core.write_atomic(file, "x"))
  helper.checkfail("cannot make folder '" .. file .. "/results': not a directory",
                   cells.run(fixture.job(file .. "/results", 0, N)))
  -- the workers' logs cannot be made
  local dir = root .. "/no-logs"
  assert(core.mkdir(dir))
  assert(core.write_atomic(dir .. "/logs", "x"))
  helper.checkfail("cannot make folder '" .. dir .. "/logs': a file of that name exists", cells.run(fixture.job(dir, 2, N)))
  -- a result cannot be stored (in this process)
  dir = root .. "/no-cells"
  assert(core.mkdir(dir .. "/cells"))
  assert(core.write_atomic(dir .. "/cells/sq", "x"))
  helper.checkfail("cannot make folder '" .. dir .. "/cells/sq': a file of that name exists", cells.run(fixture.job(dir, 0, N)))
  -- an experiment whose results folder cannot be made: nil and the message from ex:run, ex:model, ex:sample
  -- and ex:deviation_map (ex:run raised it, from an assert in experiment.lua)
  local ds = bl.synth.population("chicken-metatarsus", {n = 4, seed = 5, vertices = 800})
  local ex = bl.experiment.new{data = ds, dir = file .. "/ex", quiet = true, models = {{vertices = 6, params = "1"}}}
  local why = "cannot make folder '" .. file .. "/ex': not a directory"
  helper.checkfail(why, ex:run{jobs = 0})
  helper.checkfail(why, ex:run{jobs = 2})
  helper.checkfail(why, ex:model(1))
  helper.checkfail(why, ex:sample(1))
  helper.checkfail(why, ex:deviation_map{model = 1, bone = 1, path = root .. "/map"})
end

local function the_backend_contract()
  local local_backend = cells.backends["local"]
  local seen = {running = 0, stop = 0}
  cells.backends.spy = {
    start = function(run) seen.run = run; return local_backend.start(run) end,
    running = function(h) seen.running = seen.running + 1; return local_backend.running(h) end,
    stop = function(h) seen.stop = seen.stop + 1; return local_backend.stop(h) end,
  }
  local dir = root .. "/spy"
  local job = fixture.job(dir, 2, N)
  job.backend = "spy"
  assert(cells.run(job))
  check_complete(dir, job)
  local run = seen.run
  assert(run.dir == dir and run.workers == 2 and #run.logs == 2 and run.threads == math.max(1, cells.cores() // 2))
  assert(run.phase_file:find(dir .. "/phase-", 1, true) == 1 and run.logs[1]:find(dir .. "/logs/worker-", 1, true) == 1)
  assert(seen.running >= 2 and seen.stop == 2) -- polled, and stopped at the end of each phase
  cells.backends.spy = nil
  -- a backend that cannot start its workers: nil and its message
  cells.backends.broken = {start = function() return nil, "cannot submit: no scheduler" end,
                           running = function() return 0 end, stop = function() end}
  job = fixture.job(root .. "/broken", 2, N)
  job.backend = "broken"
  helper.checkfail("cannot submit: no scheduler", cells.run(job))
  cells.backends.broken = nil
  cells.stop() -- nothing runs: nothing to do
end

local function the_cell_function_is_made_once()
  local task = {scale = 1, dir = root, log = root .. "/unused.log"}
  local f = assert(cells.computer(fixture.file, task))
  assert(cells.computer(fixture.file, task) == f)
  assert(cells.computer(fixture.file, {scale = 2, dir = root, log = root .. "/unused.log"}) ~= f)
  helper.checkerr("'bonelab.store' has no function setup(task) that makes a cell function", cells.computer,
                  "bonelab.store", task)
end

local function misuse()
  local function run(job) return cells.run(job) end
  local function job_with(k, v)
    local job = fixture.job(root .. "/misuse", 0, 2)
    job[k] = v
    return job
  end
  helper.checkerr("bad argument #1 to 'run' (table of options expected)", run, "x")
  helper.checkerr("bad argument #1 to 'run' (unknown option 'job')", run, job_with("job", 2))
  helper.checkerr("bad argument #1 to 'run' (option 'jobs': an integer >= 0 expected)", run, job_with("jobs", -1))
  helper.checkerr("bad argument #1 to 'run' (option 'backend': the name of one of cells.backends expected)", run,
                  job_with("backend", "slurm"))
  helper.checkerr("bad argument #1 to 'run' (option 'dir': a folder name expected)", run, job_with("dir", nil))
  helper.checkerr("bad argument #1 to 'run' (option 'compute': a module name or a .lua file expected)", run,
                  job_with("compute", nil))
  helper.checkerr("bad argument #1 to 'run' (option 'task': a table expected, got number)", run, job_with("task", 3))
  helper.checkerr("bad argument #1 to 'run' (phase 1, cell 1: a table with a key of two or more letters", run,
                  job_with("phases", {{cells = {{key = "../x", kind = "square"}}}}))
  helper.checkerr("bad argument #1 to 'run' (phase 1, cell 1: its kind: a string expected)", run,
                  job_with("phases", {{cells = {{key = "ab"}}}}))
  helper.checkerr("bad argument #1 to 'run' (phase 2: a table {label =, cells = {...}} expected)", run,
                  job_with("phases", {{cells = {}}, 5}))
end

once_in_phases_and_read_back()
resume_after_stopped_workers()
damaged_files_heal()
failing_cell_function()
the_reason_of_a_worker_without_a_log()
workers_end_with_their_run()
two_runs_on_one_folder_compute_each_cell_once()
unwritable_folders()
the_backend_contract()
the_cell_function_is_made_once()
misuse()
assert(core.remove_tree(root))
assert(not core.exists(root))
print("cells_spec: ok")
