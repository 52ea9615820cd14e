-- cells: a runner of cached cells. A cell is a pure function of its inputs, named by a key (the SHA-256 of
-- those inputs): {key =, kind =, ...} with whatever else its computation needs. A run computes, phase by
-- phase, the cells whose result is not yet in the results folder, and stores each as DIR/cells/KK/KEY.lua,
-- written atomically: an interrupted run (Ctrl-C, kill, power loss) resumes where it stopped, and a finished
-- one costs the reading of its files. The experiment's grid (experiment.lua) and the second paper's pipeline
-- run through it.
--
-- The cells are computed in this process (jobs = 0) or by worker processes that claim them one at a time
-- (an exclusive create of DIR/claims/KEY.0, shared by every run on the folder), so a cell is computed once
-- however the workers and runs race. The
-- workers are started by a backend; the one backend now is "local" (processes of this program on this
-- machine). A backend only starts, counts and stops workers: the workers and the runner talk through the
-- results folder alone (claims, atomic results), so that a backend whose workers run elsewhere on a shared
-- folder (a Slurm job array, a later issue) needs nothing else. The contract is in cells.backends below and
-- in lua/bonelab/doc/cells.lua.
local core = require "bonelab.experiment_core"
local store = require "bonelab.store"
local argcheck = require "bonelab.argcheck"
local progress = require "bonelab.progress"

local cells = {}

local to_text, read_value = store.to_text, store.read_value

------------------------------------------------------------------------------------------------------------
-- Results.

-- cells.path(dir, key) -> the file of the cell's result
function cells.path(dir, key) return dir .. "/cells/" .. key:sub(1, 2) .. "/" .. key .. ".lua" end

-- cells.read(dir, key) -> the cell's value | nil, problem: nil alone when it has none, and the problem of a
-- file that is there but damaged, edited or another cell's (store.read_record)
function cells.read(dir, key) return store.read_record(cells.path(dir, key), key) end

local function store_cell(dir, cell, value)
  local path = cells.path(dir, cell.key)
  local ok, err = core.mkdir(path:match("^(.*)/"))
  if not ok then return nil, err end
  return store.write_record(path, "cell (" .. cell.kind .. ")", cell.key, value)
end

-- Whether the record of key at path is missing; a damaged one is removed (so that it is made again, and a
-- file that exists is one written whole) and named on stderr, the first few of a run by name (a folder of
-- an older version has all its files without a checksum), the others counted in said.more.
local function missing(path, key, said, redo)
  local v, why = store.read_record(path, key)
  if v ~= nil then return false end
  if why then
    said.n = said.n + 1
    if said.n <= 10 then io.stderr:write(string.format("bonelab: '%s' %s: %s\n", path, why, redo))
    else said.more = said.more + 1 end
    os.remove(path)
  end
  return true
end

------------------------------------------------------------------------------------------------------------
-- The cell function.

-- The cell functions made in this process, by module and task; weak, so that one lives as long as its user
-- (an experiment keeps its own for ex:model) and no longer.
local computers = setmetatable({}, {__mode = "v"})

-- cells.computer(compute, task) -> f | nil, message: the cell function of the module compute (a name for
-- require, or a file ending in .lua for dofile) for task: compute's setup(task), made once per process.
function cells.computer(compute, task)
  local id = compute .. "\n" .. core.sha256(to_text(task))
  local f = computers[id]
  if f then return f end
  local module = compute:match("%.lua$") and dofile(compute) or require(compute)
  if type(module) ~= "table" or type(module.setup) ~= "function" then
    error(string.format("'%s' has no function setup(task) that makes a cell function", compute), 2)
  end
  local err
  f, err = module.setup(task)
  if not f then return nil, err end
  computers[id] = f
  return f
end

-- The value of one cell: the cell function's result, or nil and its message (a failure of the outside
-- world); a function that gives neither is a mistake.
local function compute_cell(f, cell)
  local v, err = f(cell)
  if v == nil and type(err) ~= "string" then
    error(string.format("the cell function returned no value for cell '%s' (%s)", cell.key, cell.kind), 0)
  end
  return v, err
end

------------------------------------------------------------------------------------------------------------
-- Workers.

-- Claims. A cell's claim is DIR/claims/KEY.G, made whole or not at all by core.claim and holding its
-- owner's "PID HOST": one per cell for every run and worker on the folder, so a cell is computed once
-- however many race. When the owner of the last generation G has died (a killed run), the next one to come
-- claims KEY.G+1; one create decides each generation, so two takers never both win. An owner on another
-- machine is taken to be alive (its host cannot be asked).
local host = core.hostname()
-- in the names of a run's files, which a '-' ends; as atomic_file.c writes it in its temporary files
local run_host = host:gsub("[^%w]", "_")

local function claim_file(claims, key, g) return string.format("%s/%s.%d", claims, key, g) end

local function owner_alive(path)
  local f = io.open(path, "rb")
  if not f then return false end
  local pid, who = (f:read("a") or ""):match("^(%d+) (%S+)\n$")
  f:close()
  pid = math.tointeger(tonumber(pid))
  if not pid or pid <= 1 then return false end -- not a claim that core.claim wrote
  return who ~= host or core.kill(pid, "alive")
end

-- "mine" (this process computes it), "taken" (a live owner does) | nil, message
local function claim(claims, key)
  local g = 0
  while core.exists(claim_file(claims, key, g)) do g = g + 1 end
  if g > 0 and owner_alive(claim_file(claims, key, g - 1)) then return "taken" end
  local mine, err = core.claim(claim_file(claims, key, g))
  if mine == nil then return nil, err end
  return mine and "mine" or "taken"
end

-- Removes the claims of a cell that has its result: nobody needs them any more.
local function release(claims, key)
  local g = 0
  while os.remove(claim_file(claims, key, g)) do g = g + 1 end
end

-- cells.worker(phase_file): the body of a worker process (bonelab -e "require('bonelab.cells').worker(FILE)").
-- Claims the phase's cells one at a time, computes those without a result and stores them, then waits for
-- the cells that others compute (another worker, another run on the folder), taking over those whose owner
-- dies; raises (the message goes to the worker's log and report pipe) on any failure.
-- BONELAB_EXPERIMENT_STOP = k makes it exit after k cells, for the tests of interruption.
local function work(phase_file)
  -- a run that has ended (a kill -9) stops its workers: SIGTERM, handled as Ctrl-C, when it goes
  local parent = math.tointeger(tonumber(os.getenv("BONELAB_WORKER_PARENT") or ""))
  if parent then assert(core.end_with_parent(parent)) end
  local phase = assert(read_value(phase_file), "cannot read the phase file '" .. phase_file .. "'")
  local task = assert(store.read_record(phase.task_file, phase.task_key),
                      "cannot read the task file '" .. phase.task_file .. "'")
  local f = assert(cells.computer(phase.compute, task))
  local stop = tonumber(os.getenv("BONELAB_EXPERIMENT_STOP") or "")
  local done = 0
  assert(core.mkdir(phase.claims))
  local function has_result(cell) return core.exists(cells.path(phase.dir, cell.key)) end
  local waiting = phase.cells
  while #waiting > 0 do
    local others = {}
    for _, cell in ipairs(waiting) do
      if not has_result(cell) then
        local state, why = claim(phase.claims, cell.key)
        if state == nil then error(why, 0) end
        -- a result stored between the look and the claim (its claims then removed) is not computed again
        if state == "mine" and not has_result(cell) then
          -- a failure of the outside world (a full disk) is its message alone, without this line's position
          local v, err = compute_cell(f, cell)
          if v ~= nil then v, err = store_cell(phase.dir, cell, v) end
          if not v then error(err, 0) end
          done = done + 1
          if stop and done >= stop then os.exit(3) end
        elseif state == "taken" then
          others[#others + 1] = cell
        end
      end
    end
    waiting = others
    if #waiting > 0 then core.sleep(0.2) end
  end
end

function cells.worker(phase_file)
  local ok, err = pcall(work, phase_file)
  if ok then return end
  -- the reason also goes to the report pipe of a worker started with one: its log may be on a full disk
  local fd = os.getenv("BONELAB_WORKER_REPORT")
  local pipe = fd and io.open("/dev/fd/" .. fd, "w")
  if pipe then
    pipe:write(tostring(err))
    pipe:close()
  end
  error(err, 0)
end

-- cells.cores() -> the number of online processors
cells.cores = core.cores

-- The backends, by name. A backend starts the workers of one phase and counts and stops them:
--   backend.start(run) -> handle | nil, message: starts run.workers processes, each running
--     cells.worker(run.phase_file) with run.threads OpenMP threads, worker k's output and errors going to
--     run.logs[k] (run.dir is the results folder, which every worker must see);
--   backend.running(handle) -> the number of workers that have not ended;
--   backend.stop(handle): ends the workers that run, and returns once none does;
--   backend.reasons(handle) -> {"worker k: why", ...}, optional: what the workers that failed said (their
--     logs may be on a full disk).
cells.backends = {}

local processes = {}
cells.backends["local"] = processes

-- Each worker gets its share of the cores for its OpenMP loops: spinning threads of several processes on
-- the same cores would slow every one of them down.
function processes.start(run)
  local exe = core.executable() or (arg and arg[-1]) or "bonelab"
  local chunk = string.format("require('bonelab.cells').worker(%q)", run.phase_file)
  local env = {OMP_NUM_THREADS = tostring(run.threads), OMP_WAIT_POLICY = "passive",
               BONELAB_WORKER_PARENT = tostring(core.getpid()), BONELAB_WORKER_REPORT = "3"}
  local h = {pids = {}, ended = {}, reports = {}, said = {}}
  for k = 1, run.workers do
    local pid, report = core.spawn(exe, {exe, "-e", chunk}, {env = env, log = run.logs[k], report = true})
    if not pid then
      processes.stop(h)
      return nil, report
    end
    h.pids[k], h.reports[k] = pid, report
  end
  return h
end

local function ended(h, k, how, code)
  h.ended[k] = true
  local said = core.read_report(h.reports[k])
  if how == "signal" then said = string.format("ended by signal %d", code) .. (said ~= "" and ": " .. said or "")
  elseif how == "exit" and code ~= 0 and said == "" then said = string.format("exited with status %d", code) end
  h.said[k] = said
end

-- A worker that has ended is waited for (reaped) here, so none is left a zombie.
function processes.running(h)
  local n = 0
  for k, pid in ipairs(h.pids) do
    if not h.ended[k] then
      local how, code = core.wait(pid, "poll")
      if how == "running" then n = n + 1 else ended(h, k, how, code) end
    end
  end
  return n
end

-- The workers have SIGTERM, then 5 s to end (a worker ends at its next Lua step, after the C call it is
-- in), then SIGKILL.
function processes.stop(h)
  for k, pid in ipairs(h.pids) do
    if not h.ended[k] then core.kill(pid, "term") end
  end
  local deadline = core.now() + 5
  while processes.running(h) > 0 and core.now() < deadline do core.sleep(0.02) end
  for k, pid in ipairs(h.pids) do
    if not h.ended[k] then
      core.kill(pid, "kill")
      ended(h, k, core.wait(pid))
    end
  end
end

-- What the workers that failed said, one line each: "worker k: reason".
function processes.reasons(h)
  local out = {}
  for k in ipairs(h.pids) do
    if h.said[k] and h.said[k] ~= "" then out[#out + 1] = string.format("worker %d: %s", k, h.said[k]) end
  end
  return out
end

-- The workers of runs of this process that have not ended (for cells.stop).
local active = {}

-- cells.stop(): ends the workers of this process's runs that still run (a run that raises stops its own)
function cells.stop()
  for h, backend in pairs(active) do
    backend.stop(h)
    active[h] = nil
  end
end

------------------------------------------------------------------------------------------------------------
-- Running.

local function tail(path)
  local f = io.open(path, "r")
  if not f then return "" end
  local text = f:read("a")
  f:close()
  return text:sub(-2000)
end

local function in_process(job, label, pending, stats)
  local f, err = cells.computer(job.compute, job.task)
  if not f then return nil, err end
  local p = progress.new(label, #pending, {quiet = job.quiet})
  local ok, done, why = pcall(function()
    for k, c in ipairs(pending) do
      local v, e = compute_cell(f, c)
      if v == nil then return nil, e end
      local stored, serr = store_cell(job.dir, c, v)
      if not stored then return nil, serr end
      stats.computed = stats.computed + 1
      p:update(k)
    end
    return true
  end)
  if ok and done then
    p:finish(#pending)
    return true
  end
  if not ok then error(p:stopped(done), 0) end
  p:abandon()
  return nil, why
end

-- Polls the results folder until every pending cell has a result or no worker runs; the count done.
local function watch(backend, h, pending, count, p)
  while true do
    local alive = backend.running(h)
    local d = count()
    if alive == 0 or d == #pending then
      -- workers that are done exit on their own; wait for them so that none writes after we return
      for _ = 1, 50 do
        if backend.running(h) == 0 then break end
        core.sleep(0.05)
      end
      p:finish(d)
      return d
    end
    p:update(d)
    core.sleep(0.1)
  end
end

local function on_workers(job, p, label, pending, stats)
  local dir = job.dir
  local runid = string.format("%s-%d-%d-%d", run_host, core.getpid(), os.time(), p)
  local ok, err = core.mkdir(dir .. "/logs")
  if not ok then return nil, err end
  local phase = {dir = dir, task_file = job.task_file, task_key = job.task_key, compute = job.compute,
                 claims = dir .. "/claims",
                 cells = pending}
  local pfile = dir .. "/phase-" .. runid .. ".lua"
  ok, err = core.write_atomic(pfile, "return " .. to_text(phase) .. "\n")
  if not ok then return nil, err end
  local n = math.min(job.jobs, #pending)
  local logs = {}
  for k = 1, n do logs[k] = string.format("%s/logs/worker-%s-%d.log", dir, runid, k) end
  local backend = cells.backends[job.backend]
  local h
  h, err = backend.start{dir = dir, phase_file = pfile, workers = n, threads = math.max(1, cells.cores() // job.jobs),
                         logs = logs}
  if not h then
    os.remove(pfile)
    return nil, err
  end
  active[h] = backend
  local function count()
    local d = 0
    for _, c in ipairs(pending) do if core.exists(cells.path(dir, c.key)) then d = d + 1 end end
    return d
  end
  local p = progress.new(label, #pending, {quiet = job.quiet})
  local watched, d = pcall(watch, backend, h, pending, count, p)
  backend.stop(h)
  active[h] = nil
  if not watched then
    error(p:stopped(d, count()), 0)
  end
  os.remove(pfile)
  for _, c in ipairs(pending) do
    if core.exists(cells.path(dir, c.key)) then release(phase.claims, c.key) end
  end
  stats.computed = stats.computed + d
  if d < #pending then
    local why = ""
    local said = backend.reasons and backend.reasons(h) or {}
    for k = 1, #said do why = why .. "\n" .. said[k] end
    for k = 1, #logs do
      local t = tail(logs[k])
      if t:find("%S") then why = why .. "\n-- " .. logs[k] .. ":\n" .. t end
    end
    error(string.format("%s: %d of %d cells were not computed (a worker stopped); run again to resume%s", label,
                        #pending - d, #pending, why), 0)
  end
  for k = 1, #logs do os.remove(logs[k]) end
  return true
end

-- Removes what the runs on this machine that have ended left in dir (interrupted, killed): their phase
-- files, workers' logs, half-made claims, the temporary files of its writers, and the claim folders of
-- earlier versions; and the claims of cells that have their result (an interrupted phase keeps those of
-- the cells it finished). Those of a run that still runs stay; this process runs none when cells.run ends.
local function remove_leftovers(dir)
  local function ended(h, pid)
    pid = math.tointeger(tonumber(pid))
    return h == run_host and pid ~= nil and (pid == core.getpid() or not core.kill(pid, "alive"))
  end
  local function run_ended(runid)
    local h, pid = runid:match("^(.-)%-(%d+)%-%d+%-%d+$")
    if not h then h, pid = run_host, runid:match("^(%d+)%-%d+%-%d+$") end -- a run of an earlier version
    return ended(h, pid)
  end
  for _, name in ipairs(core.list(dir) or {}) do
    local runid = name:match("^phase%-(.+)%.lua$")
    if runid and run_ended(runid) then os.remove(dir .. "/" .. name) end
  end
  for _, name in ipairs(core.list(dir .. "/logs") or {}) do
    local runid = name:match("^worker%-(.+)%-%d+%.log$")
    if runid and run_ended(runid) then os.remove(dir .. "/logs/" .. name) end
  end
  -- the temporary files of writers killed mid-write (atomic_file.h names them .NAME.tmp-HOST-PID-XXXXXX)
  local function temporaries(folder, depth)
    for _, name in ipairs(core.list(folder) or {}) do
      local h, pid = name:match("^%..*%.tmp%-([%w_]+)%-(%d+)%-%w%w%w%w%w%w")
      if h then
        if ended(h, pid) then os.remove(folder .. "/" .. name) end
      elseif depth > 0 and not name:match("^%.") then
        temporaries(folder .. "/" .. name, depth - 1)
      end
    end
  end
  temporaries(dir, 2)
  for _, name in ipairs(core.list(dir .. "/claims") or {}) do
    local pid = name:match("%.%d+%.(%d+)%.tmp$")
    local key = name:match("^(.+)%.%d+$")
    if pid and ended(run_host, pid) then os.remove(dir .. "/claims/" .. name)
    elseif key and core.exists(cells.path(dir, key)) then os.remove(dir .. "/claims/" .. name) -- done: not needed
    elseif run_ended(name) then core.remove_tree(dir .. "/claims/" .. name) end
  end
end

local function is_string(v) return type(v) == "string" and v ~= "" end

local run_options = {
  {"dir", {"a folder name", is_string}},
  {"task", "table"},
  {"compute", {"a module name or a .lua file", is_string}},
  {"phases", "table"},
  {"jobs", {"an integer >= 0", function(v) return math.type(v) == "integer" and v >= 0 end}},
  {"backend", {"the name of one of cells.backends", function(v) return cells.backends[v] ~= nil end}},
  {"quiet", true},
}

-- level: as error's, from bad (3 when cells.run calls it, 4 from a helper of cells.run)
local function bad(msg, level) error("bad argument #1 to 'run' (" .. msg .. ")", level) end

-- The phases' cells, checked, without repeated keys (a key that appears twice is one cell).
local function check_phases(phases)
  local seen = {}
  local out = {}
  for p, phase in ipairs(phases) do
    if type(phase) ~= "table" or type(phase.cells) ~= "table" then
      bad(string.format("phase %d: a table {label =, cells = {...}} expected", p), 4)
    end
    local list = {}
    for i, c in ipairs(phase.cells) do
      if type(c) ~= "table" or type(c.key) ~= "string" or not c.key:match("^[%w_%-][%w_%-]+$") then
        bad(string.format("phase %d, cell %d: a table with a key of two or more letters, digits, '_' or '-' expected",
                          p, i), 4)
      end
      if type(c.kind) ~= "string" then bad(string.format("phase %d, cell %d: its kind: a string expected", p, i), 4) end
      if not seen[c.key] then
        seen[c.key] = true
        list[#list + 1] = c
      end
    end
    out[p] = {label = tostring(phase.label or p), cells = list}
  end
  return out
end

-- cells.run{dir =, compute =, phases = {{label =, cells = {...}}, ...} [, task =, jobs = 2, backend = "local",
-- quiet =]} -> stats | nil, message
function cells.run(job)
  argcheck.options(job, run_options, "run")
  if job.dir == nil then bad("option 'dir': a folder name expected", 3) end
  if job.compute == nil then bad("option 'compute': a module name or a .lua file expected", 3) end
  if job.phases == nil then bad("option 'phases': a list of phases expected", 3) end
  local phases = check_phases(job.phases)
  local t0 = core.now()
  local r = {dir = job.dir, task = job.task or {}, compute = job.compute, jobs = job.jobs or 2,
             backend = job.backend or "local", quiet = job.quiet}
  local ok, err = core.mkdir(r.dir .. "/cells")
  if not ok then return nil, err end
  -- the task the workers read, by content
  r.task_key = core.sha256(to_text(r.task))
  r.task_file = r.dir .. "/task-" .. r.task_key:sub(1, 16) .. ".lua"
  local said = {n = 0, more = 0}
  if missing(r.task_file, r.task_key, said, "writing it again") then
    ok, err = store.write_record(r.task_file, "task", r.task_key, r.task)
    if not ok then return nil, err end
  end
  local stats = {cells = 0, cached = 0, computed = 0}
  for p, phase in ipairs(phases) do
    local pending = {}
    for _, c in ipairs(phase.cells) do
      if missing(cells.path(r.dir, c.key), c.key, said, "computing it again") then pending[#pending + 1] = c end
    end
    if said.more > 0 then
      io.stderr:write(string.format("bonelab: and %d more damaged cell files of %s: computing them again\n", said.more,
                                    phase.label))
      said.more = 0
    end
    stats.cells = stats.cells + #phase.cells
    stats.cached = stats.cached + (#phase.cells - #pending)
    if #pending > 0 then
      if r.jobs == 0 then ok, err = in_process(r, phase.label, pending, stats)
      else ok, err = on_workers(r, p, phase.label, pending, stats) end
      if not ok then return nil, err end
    end
  end
  remove_leftovers(r.dir)
  stats.time = core.now() - t0
  return stats
end

return cells
