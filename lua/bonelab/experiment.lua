-- experiment: a grid of parametric bone models over control-vertex counts, parameter sets and training
-- samples, evaluated on every sample of a dataset, as in Section 4 of the first paper (its Tables 1-3).
--
-- A grid is cut into cells, the pure functions of their inputs: a control mesh per size (phase "lattice"), a fit
-- per size and sample (phase "fit"), and a deviation per model, sample and way of evaluating (phase "evaluate").
-- Every cell's result is a file in the results folder named by the SHA-256 of the cell's inputs (the meshes'
-- contents, the parameters, the options), written atomically. A run computes the cells whose file is absent, on
-- worker processes (the bonelab program itself) that claim cells one at a time, so an interrupted run (Ctrl-C,
-- kill, power loss) resumes where it stopped and a finished grid costs only the reading of its files. The fits
-- go through model.lua's cache in the same folder, which model.train shares.
local core = require "bonelab.experiment_core"
local store = require "bonelab.store"
local argcheck = require "bonelab.argcheck"
local hausdorff = require "bonelab.hausdorff"
local dataset = require "bonelab.dataset"

local align = require "bonelab.align"
local measure = require "bonelab.measure"

local experiment = {}
experiment.VERSION = 1 -- part of every key: a change of what a cell computes must change this

-- The first paper's parameter sets (Section 4.1); experiment.new{sets = {...}} adds others.
experiment.sets = {
  ["1"] = {"length"},
  ["3"] = {"length", "head_width", "tail_width"},
  ["4a"] = {"length", "head_width", "tail_width", "body_angle"},
  ["4b"] = {"length", "head_width", "tail_width", "twist_angle"},
  ["5a"] = {"length", "head_width", "tail_width", "head_angle", "tail_angle"},
  ["5b"] = {"length", "head_width", "tail_width", "head_height", "tail_height"},
}

local metric_names = {max = true, p95 = true, mean = true, rms = true}

------------------------------------------------------------------------------------------------------------
-- Values as text (result files): numbers round-trip exactly.

local to_text, read_value, quote = store.to_text, store.read_value, store.quote
experiment.to_text = to_text

local function fmt_time(s)
  s = math.floor(s + 0.5)
  if s >= 3600 then return string.format("%d:%02d:%02d", s // 3600, s // 60 % 60, s % 60) end
  return string.format("%d:%02d", s // 60, s % 60)
end

------------------------------------------------------------------------------------------------------------
-- The experiment object.

-- The methods, and the metatable whose __index they are (kept apart so that the methods table holds methods only).
local Experiment = {}
local meta = {__name = "bonelab.experiment", __index = Experiment}
debug.getregistry()["bonelab.experiment"] = meta

experiment.render = require "bonelab.render"

local test = argcheck.test
-- In the order of their checks; data, template, models and the values of sets, metrics and evaluate get
-- theirs in experiment.new.
local new_options = {
  {"data", true}, {"template", true},
  {"sets", "table"}, {"metrics", "table"}, {"fit", "table"}, {"distance", "table"},
  {"evaluate", {"\"all\", \"loo\" or a list of them", test.string_or_table}},
  {"dir", {"a folder name", function(v) return type(v) == "string" end}},
  {"beta", {"a positive number", test.positive}},
  {"align", {"true, false or a table of align.dataset options", test.boolean_or_table}},
  {"models", true},
  {"measure", {"\"auto\", \"given\" or \"measured\"", test.one_of("auto", "given", "measured")}},
  {"name", true}, {"quiet", true},
}
local model_options = {
  {"vertices", true}, {"params", true}, {"samples", true},
  {"regression", {"a kind or a table of regression options", test.string_or_table}},
  {"name", true},
}

local function bad(msg) error("bad argument #1 to 'new' (" .. msg .. ")", 3) end

local function default_dir(name)
  local base = os.getenv("BONELAB_RESULTS") or "results"
  return base .. "/" .. name
end

-- Resolves a model description to {vertices, names, set, samples (list), regression, label}.
local function resolve_model(j, m, sets, n)
  if type(m) ~= "table" then bad(string.format("model %d: a table expected", j)) end
  argcheck.options(m, model_options, "new", string.format("model %d: ", j), 4)
  if math.type(m.vertices) ~= "integer" or m.vertices < 4 then
    bad(string.format("model %d: option 'vertices': an integer >= 4 expected", j))
  end
  local set, names = m.params, nil
  if type(set) == "string" then
    names = sets[set]
    if not names then
      local known = {}
      for k in pairs(sets) do known[#known + 1] = k end
      table.sort(known)
      bad(string.format("model %d: unknown parameter set '%s' (known: %s)", j, set, table.concat(known, ", ")))
    end
  elseif type(set) == "table" and #set > 0 then
    for r, k in ipairs(set) do
      if type(k) ~= "string" then bad(string.format("model %d: option 'params': item %d is not a string", j, r)) end
    end
    names = set
    set = table.concat(set, "+")
  else
    bad(string.format("model %d: option 'params': a set name or a list of parameter names expected", j))
  end
  local samples = m.samples or n
  local list = {}
  if math.type(samples) == "integer" then
    if samples < 1 or samples > n then
      bad(string.format("model %d: option 'samples': %d samples asked, the data has %d", j, samples, n))
    end
    for i = 1, samples do list[i] = i end
  elseif type(samples) == "table" then
    local seen = {}
    for r, i in ipairs(samples) do
      if math.type(i) ~= "integer" or i < 1 or i > n or seen[i] then
        bad(string.format("model %d: option 'samples': item %d is not a new sample index (1..%d)", j, r, n))
      end
      seen[i] = true
      list[r] = i
    end
  else
    bad(string.format("model %d: option 'samples': a count or a list of sample indices expected", j))
  end
  if #list < #names + 1 then
    bad(string.format("model %d: %d training samples for %d parameters: at least %d needed", j, #list, #names,
                      #names + 1))
  end
  local reg = m.regression or "linear"
  if type(reg) == "string" then reg = {kind = reg} end
  return {vertices = m.vertices, names = names, set = set, samples = list, regression = reg,
          label = m.name or tostring(j)}
end

-- experiment.new{data =, template =, models = {...}, metrics =, evaluate =, dir =, ...} -> ex
function experiment.new(opts)
  argcheck.options(opts, new_options, "new")
  local ds = opts.data
  if type(ds) ~= "table" or #ds == 0 then bad("option 'data': a dataset with samples expected") end
  local why = dataset.invalid(ds)
  if why then bad("option 'data': " .. why) end
  local n = #ds
  local template = opts.template or 1
  if math.type(template) ~= "integer" or template < 1 or template > n then
    bad(string.format("option 'template': a sample index (1..%d) expected", n))
  end
  local sets = {}
  for k, v in pairs(experiment.sets) do sets[k] = v end
  for k, v in pairs(opts.sets or {}) do
    if type(v) ~= "table" or #v == 0 then bad(string.format("option 'sets': set '%s' is not a list of names", k)) end
    sets[k] = v
  end
  if type(opts.models) ~= "table" or #opts.models == 0 then bad("option 'models': a list of models expected") end
  local models = {}
  for j, m in ipairs(opts.models) do models[j] = resolve_model(j, m, sets, n) end
  local metrics = opts.metrics or {"max", "p95", "mean"}
  for _, k in ipairs(metrics) do
    if not metric_names[k] then bad(string.format("option 'metrics': unknown metric '%s' (max, p95, mean, rms)", tostring(k))) end
  end
  local evaluate = opts.evaluate or "all"
  if type(evaluate) == "string" then evaluate = {evaluate} end
  for _, e in ipairs(evaluate) do
    if e ~= "all" and e ~= "loo" then bad(string.format("option 'evaluate': \"all\" or \"loo\" expected, got '%s'", tostring(e))) end
  end
  local name = opts.name or (ds[1].name and tostring(ds[1].name):gsub("[-_]?%d+$", "")) or "experiment"
  local how = opts.measure or "auto"
  return setmetatable({
    data = ds, template = template, models = models, metrics = metrics, evaluate = evaluate,
    dir = opts.dir or default_dir(name), align = opts.align, measure = how, fit = opts.fit or {},
    distance = opts.distance or {}, beta = opts.beta or 2, name = name, quiet = opts.quiet,
    results = nil,
  }, meta)
end

------------------------------------------------------------------------------------------------------------
-- Preparing the data: a common frame, the parameters, the meshes in the results folder.

local function is_identity(M)
  if type(M) ~= "table" then return false end
  for r = 1, 4 do
    for c = 1, 4 do
      if math.abs(((M[r] or {})[c] or 0) - (r == c and 1 or 0)) > 1e-12 then return false end
    end
  end
  return true
end

local function needed_names(ex)
  local seen, names = {}, {}
  for _, m in ipairs(ex.models) do
    for _, k in ipairs(m.names) do
      if not seen[k] then seen[k] = true; names[#names + 1] = k end
    end
  end
  return names
end

local function prepare(ex)
  if ex.prepared then return ex.prepared end
  local ds = ex.data
  local do_align = ex.align
  if do_align == nil then
    do_align = false
    for i = 1, #ds do if not is_identity(ds[i].pose) then do_align = true end end
  end
  local work = ds
  if do_align then
    local aopts = type(do_align) == "table" and do_align or {}
    local a = {}
    for k, v in pairs(aopts) do a[k] = v end
    a.reference = ex.template
    work = align.dataset(ds, a)
  end
  -- level 3: the line that called ex:run (or ex:model, ex:sample)
  local rows, source = measure.rows(work, needed_names(ex), ex.measure, 3)
  assert(core.mkdir(ex.dir .. "/meshes"))
  assert(core.mkdir(ex.dir .. "/cells"))
  local samples, hashes = {}, {}
  for i = 1, #work do
    local h = core.hash_mesh(work[i].mesh)
    local file = ex.dir .. "/meshes/" .. h .. ".blm"
    if not core.exists(file) then assert(core.save_mesh(file, work[i].mesh)) end
    hashes[i] = h
    samples[i] = {name = tostring(work[i].name or ("sample" .. i)), hash = h, params = rows[i]}
  end
  -- the fit options as model.train completes them, so that the fit cells and the models' fits are the same
  -- cache entries (and a change of model.fit_defaults changes the keys)
  local fit = {}
  for k, v in pairs(require("bonelab.model").fit_defaults or {}) do fit[k] = v end
  for k, v in pairs(ex.fit) do fit[k] = v end
  -- the task description the workers read: everything a cell needs, by value or by content-named file
  local task = {version = experiment.VERSION, dir = ex.dir, samples = samples, template = ex.template,
                beta = ex.beta, fit = fit, distance = ex.distance}
  local tkey = core.sha256(to_text(task))
  local tfile = ex.dir .. "/task-" .. tkey:sub(1, 16) .. ".lua"
  if not core.exists(tfile) then assert(core.write_atomic(tfile, "return " .. to_text(task) .. "\n")) end
  ex.prepared = {work = work, rows = rows, source = source, hashes = hashes, task = task, task_file = tfile}
  return ex.prepared
end

------------------------------------------------------------------------------------------------------------
-- Cells and their keys.

local function lattice_key(task, N)
  return core.sha256("lattice", tostring(experiment.VERSION), task.samples[task.template].hash, tostring(N),
                     to_text(task.beta))
end

local function fit_key(task, N, i)
  return core.sha256("fit", tostring(experiment.VERSION), task.samples[task.template].hash, tostring(N),
                     to_text(task.beta), task.samples[i].hash, to_text(task.fit))
end

-- The training set of model m for evaluating sample i in mode e.
local function training(m, i, e)
  if e == "all" then return m.samples end
  local list = {}
  for _, s in ipairs(m.samples) do if s ~= i then list[#list + 1] = s end end
  return list
end

local function eval_key(task, m, i, e)
  local train = training(m, i, e)
  local parts = {"evaluate", tostring(experiment.VERSION), task.samples[task.template].hash, tostring(m.vertices),
                 to_text(task.beta), to_text(task.fit), to_text(m.names), to_text(m.regression), to_text(task.distance)}
  for _, s in ipairs(train) do
    local row = {}
    for r, k in ipairs(m.names) do row[r] = task.samples[s].params[k] end
    parts[#parts + 1] = task.samples[s].hash .. to_text(row)
  end
  local target = {}
  for r, k in ipairs(m.names) do target[r] = task.samples[i].params[k] end
  parts[#parts + 1] = "target"
  parts[#parts + 1] = task.samples[i].hash .. to_text(target)
  return core.sha256(table.unpack(parts))
end

-- The phases' cells: {key =, kind =, ...}; duplicates (fits shared by models) appear once.
local function cells_of(ex, task)
  local phases = {{}, {}, {}}
  local seen = {}
  local function add(p, c)
    if not seen[c.key] then seen[c.key] = true; phases[p][#phases[p] + 1] = c end
  end
  for _, m in ipairs(ex.models) do
    add(1, {key = lattice_key(task, m.vertices), kind = "lattice", vertices = m.vertices})
  end
  for _, m in ipairs(ex.models) do
    for _, i in ipairs(m.samples) do
      add(2, {key = fit_key(task, m.vertices, i), kind = "fit", vertices = m.vertices, sample = i})
    end
  end
  -- grouped by model so that a worker reuses its lattice and regression for consecutive cells
  for _, e in ipairs(ex.evaluate) do
    for _, m in ipairs(ex.models) do
      for i = 1, #task.samples do
        add(3, {key = eval_key(task, m, i, e), kind = "evaluate", vertices = m.vertices, names = m.names,
                regression = m.regression, samples = training(m, i, e), sample = i})
      end
    end
  end
  return phases
end

local function cell_path(dir, key) return dir .. "/cells/" .. key:sub(1, 2) .. "/" .. key .. ".lua" end

------------------------------------------------------------------------------------------------------------
-- Computing one cell (in a worker, or in the calling process with jobs = 0).

local Worker = {}
Worker.__index = Worker

local function new_worker(task)
  local model = require "bonelab.model"
  local w = setmetatable({task = task, model = model, cache = assert(model.cache(task.dir .. "/cache")),
                          meshes = {}, models = {}}, Worker)
  return w
end

function Worker.mesh(w, i)
  local m = w.meshes[i]
  if not m then
    local s = w.task.samples[i]
    m = assert(core.load_mesh(w.task.dir .. "/meshes/" .. s.hash .. ".blm"))
    w.meshes[i] = m
  end
  return m
end

function Worker.dataset(w)
  if not w.ds then
    local list = {}
    for i, s in ipairs(w.task.samples) do list[i] = {name = s.name, mesh = w:mesh(i), params = s.params} end
    w.ds = dataset.new(list)
  end
  return w.ds
end

function Worker.compute(w, cell)
  local task = w.task
  if cell.kind == "lattice" then
    local lat = w.cache:lattice(w:mesh(task.template), cell.vertices, task.beta)
    return {nvertices = lat:nvertices(), nfacets = lat:nfacets()}
  elseif cell.kind == "fit" then
    local lat, lkey = w.cache:lattice(w:mesh(task.template), cell.vertices, task.beta)
    local _, report = w.cache:fit(lat, lkey, w:mesh(cell.sample), task.fit)
    return {max = report.max, p95 = report.p95, mean = report.mean, time = report.time}
  end
  local mkey = to_text({cell.vertices, cell.names, cell.regression, cell.samples})
  local mdl = w.models[mkey]
  if not mdl then
    local ok, m = pcall(w.model.train, {data = w:dataset(), template = task.template, vertices = cell.vertices,
                                        beta = task.beta, params = cell.names, regression = cell.regression,
                                        samples = cell.samples, align = false, measure = "given", fit = task.fit,
                                        cache = w.cache, quiet = true})
    if not ok then return {error = tostring(m)} end
    mdl = m
    w.models = {[mkey] = mdl} -- one at a time: cells come grouped by model
  end
  local pred = mdl:predict(cell.sample)
  local h = hausdorff(pred, w:mesh(cell.sample), task.distance)
  pred:close()
  return {max = h.max, p95 = h.p95, mean = h.mean, rms = h.rms}
end

local function store(dir, cell, value)
  local path = cell_path(dir, cell.key)
  assert(core.mkdir(path:match("^(.*)/")))
  local text = "-- bonelab experiment cell (" .. cell.kind .. ")\nreturn " .. to_text({key = cell.key, value = value}) .. "\n"
  assert(core.write_atomic(path, text))
end

-- experiment.worker(phase_file): the body of a worker process. Claims the phase's cells one at a time (an
-- exclusive create of a claim file), computes those without a result and stores them. BONELAB_EXPERIMENT_STOP
-- = k makes it exit after k cells, for the tests of interruption.
function experiment.worker(phase_file)
  local phase = assert(read_value(phase_file), "cannot read the phase file '" .. phase_file .. "'")
  local task = assert(read_value(phase.task_file), "cannot read the task file '" .. phase.task_file .. "'")
  local w = new_worker(task)
  local stop = tonumber(os.getenv("BONELAB_EXPERIMENT_STOP") or "")
  local done = 0
  assert(core.mkdir(phase.claims))
  for _, cell in ipairs(phase.cells) do
    if not core.exists(cell_path(task.dir, cell.key)) and core.claim(phase.claims .. "/" .. cell.key) then
      store(task.dir, cell, w:compute(cell))
      done = done + 1
      if stop and done >= stop then os.exit(3) end
    end
  end
end

------------------------------------------------------------------------------------------------------------
-- Running.

local function progress(ex, label, done, total, start, last, final)
  if ex.quiet then return last end
  local now = core.now()
  local tty = core.isatty(io.stderr)
  if not final and now - last < (tty and 0.2 or 5) then return last end
  local elapsed = now - start
  local remaining = done > 0 and elapsed / done * (total - done) or nil
  local line = string.format("%-9s %4d of %d cells  elapsed %s  remaining %s", label, done, total, fmt_time(elapsed),
                             remaining and fmt_time(remaining) or "?")
  if tty then
    io.stderr:write("\r", line, "\027[K")
    if final then io.stderr:write("\n") end
  else
    io.stderr:write(line, "\n")
  end
  io.stderr:flush()
  return now
end

-- Each worker gets its share of the cores for its OpenMP loops: spinning threads of several processes on
-- the same cores would slow every one of them down.
local function spawn(exe, phase_file, log, threads)
  local chunk = string.format("require('bonelab.experiment').worker(%q)", phase_file)
  local cmd = string.format("OMP_NUM_THREADS=%d OMP_WAIT_POLICY=passive %s -e %s > %s 2>&1 & echo $!", threads,
                            quote(exe), quote(chunk), quote(log))
  local p = assert(io.popen(cmd, "r"))
  local pid = math.tointeger(tonumber(p:read("l") or ""))
  p:close()
  if not pid then error("cannot start a worker process: " .. cmd, 3) end
  return pid
end

local function tail(path)
  local f = io.open(path, "r")
  if not f then return "" end
  local text = f:read("a")
  f:close()
  return text:sub(-2000)
end

local phase_labels = {"lattices", "fits", "evaluate"}

-- experiment.cores() -> the number of online processors (getconf), 1 when unknown
function experiment.cores()
  if not experiment.ncores then
    local p = io.popen("getconf _NPROCESSORS_ONLN 2>/dev/null", "r")
    experiment.ncores = p and math.tointeger(tonumber(p:read("l") or "")) or 1
    if p then p:close() end
  end
  return experiment.ncores
end

local function run_phase(ex, p, cells, jobs, stats)
  local pending = {}
  for _, c in ipairs(cells) do
    if not core.exists(cell_path(ex.dir, c.key)) then pending[#pending + 1] = c end
  end
  stats.cached = stats.cached + (#cells - #pending)
  local label = phase_labels[p]
  if #pending == 0 then return end
  local start = core.now()
  local last = -math.huge
  if jobs == 0 then
    local w = ex.local_worker or new_worker(ex.prepared.task)
    ex.local_worker = w
    for k, c in ipairs(pending) do
      store(ex.dir, c, w:compute(c))
      stats.computed = stats.computed + 1
      last = progress(ex, label, k, #pending, start, last, k == #pending)
    end
    return
  end
  local runid = string.format("%d-%d-%d", core.getpid(), os.time(), p)
  local list = {}
  for k, c in ipairs(pending) do list[k] = c end
  local phase = {task_file = ex.prepared.task_file, claims = ex.dir .. "/claims/" .. runid, cells = list}
  local pfile = ex.dir .. "/phase-" .. runid .. ".lua"
  assert(core.mkdir(ex.dir .. "/logs"))
  assert(core.write_atomic(pfile, "return " .. to_text(phase) .. "\n"))
  local exe = core.executable() or (arg and arg[-1]) or "bonelab"
  local pids, logs = {}, {}
  for k = 1, math.min(jobs, #pending) do
    logs[k] = string.format("%s/logs/worker-%s-%d.log", ex.dir, runid, k)
    pids[k] = spawn(exe, pfile, logs[k], math.max(1, experiment.cores() // jobs))
  end
  ex.workers = pids
  local function count()
    local d = 0
    for _, c in ipairs(pending) do if core.exists(cell_path(ex.dir, c.key)) then d = d + 1 end end
    return d
  end
  local ok, err = pcall(function()
    while true do
      local alive = 0
      for _, pid in ipairs(pids) do if core.kill(pid, "alive") then alive = alive + 1 end end
      local d = count()
      if alive == 0 or d == #pending then
        -- workers that are done exit on their own; wait for them so that none writes after we return
        for _ = 1, 50 do
          local any = false
          for _, pid in ipairs(pids) do if core.kill(pid, "alive") then any = true end end
          if not any then break end
          core.sleep(0.05)
        end
        last = progress(ex, label, d, #pending, start, last, true)
        return d
      end
      last = progress(ex, label, d, #pending, start, last, false)
      core.sleep(0.1)
    end
  end)
  if not ok then
    for _, pid in ipairs(pids) do core.kill(pid, "term") end
    if not ex.quiet and core.isatty(io.stderr) then io.stderr:write("\n") end
    if tostring(err):find("interrupted!", 1, true) then
      err = string.format("interrupted: %s: %d of %d cells done and kept; run again to resume", label, count(), #pending)
    end
    error(err, 0)
  end
  ex.workers = nil
  os.remove(pfile)
  os.execute("rm -rf " .. quote(phase.claims))
  local d = count()
  stats.computed = stats.computed + d
  if d < #pending then
    local why = ""
    for k = 1, #logs do
      local t = tail(logs[k])
      if t:find("%S") then why = why .. "\n-- " .. logs[k] .. ":\n" .. t end
    end
    error(string.format("%s: %d of %d cells were not computed (a worker stopped); run again to resume%s", label,
                        #pending - d, #pending, why), 0)
  end
  for k = 1, #logs do os.remove(logs[k]) end
end

local run_options = {{"jobs", {"an integer >= 0", function(v) return math.type(v) == "integer" and v >= 0 end}}}

-- ex:run([{jobs = 2}]) -> ex: computes every cell without a result, then reads them all
function Experiment.run(ex, opts)
  argcheck.self(ex, meta, "run")
  opts = opts or {}
  if type(opts) ~= "table" then error("bad argument #1 to 'run' (options table expected)", 2) end
  argcheck.options(opts, run_options, "run")
  local jobs = opts.jobs or 2
  local t0 = core.now()
  local prep = prepare(ex)
  local phases = cells_of(ex, prep.task)
  local total = #phases[1] + #phases[2] + #phases[3]
  local stats = {cached = 0, computed = 0}
  for p = 1, 3 do run_phase(ex, p, phases[p], jobs, stats) end
  -- every result, by model, evaluation and sample
  local results = {lattices = {}, fits = {}}
  for _, c in ipairs(phases[1]) do results.lattices[c.vertices] = read_value(cell_path(ex.dir, c.key)).value end
  for _, e in ipairs(ex.evaluate) do
    results[e] = {}
    for j, m in ipairs(ex.models) do
      results[e][j] = {}
      for i = 1, #prep.task.samples do
        local rec = read_value(cell_path(ex.dir, eval_key(prep.task, m, i, e)))
        if not rec then error(string.format("the result of model %s, sample %d (%s) is missing or unreadable", m.label, i, e), 2) end
        results[e][j][i] = rec.value
      end
    end
  end
  ex.results = results
  ex.stats = {cells = total, cached = stats.cached, computed = stats.computed, time = core.now() - t0}
  return ex
end

-- ex:result(model, sample [, evaluate]) -> {max =, p95 =, mean =, rms =} | {error =}
function Experiment.result(ex, j, i, e)
  argcheck.self(ex, meta, "result")
  if not ex.results then error("the experiment has not been run (ex:run() first)", 2) end
  e = e or ex.evaluate[1]
  local r = ex.results[e]
  if not r then error(string.format("bad argument #3 to 'result' (the experiment was not evaluated '%s')", tostring(e)), 2) end
  if not r[j] then error(string.format("bad argument #1 to 'result' (no model %s)", tostring(j)), 2) end
  local v = r[j][i]
  if not v then error(string.format("bad argument #2 to 'result' (no sample %s)", tostring(i)), 2) end
  return v
end

-- ex:model(j [, sample left out]) -> the trained model (through the cache: no fit is redone)
function Experiment.model(ex, j, leave_out)
  argcheck.self(ex, meta, "model")
  local m = ex.models[j]
  if not m then error(string.format("bad argument #1 to 'model' (no model %s)", tostring(j)), 2) end
  local prep = prepare(ex)
  local w = ex.local_worker or new_worker(prep.task)
  ex.local_worker = w
  local samples = leave_out and training(m, leave_out, "loo") or m.samples
  return w.model.train{data = w:dataset(), template = ex.template, vertices = m.vertices, beta = ex.beta,
                       params = m.names, regression = m.regression, samples = samples, align = false,
                       measure = "given", fit = prep.task.fit, cache = w.cache, quiet = true}
end

-- ex:sample(i) -> the sample's mesh as the experiment uses it (aligned), and its parameters
function Experiment.sample(ex, i)
  argcheck.self(ex, meta, "sample")
  local prep = prepare(ex)
  local s = prep.task.samples[i]
  if not s then error(string.format("bad argument #1 to 'sample' (no sample %s)", tostring(i)), 2) end
  return prep.work[i].mesh, s.params, s.name
end

-- ex:deviation_map{model =, bone =, path =, evaluate =, range =, width =, height =} -> files
function Experiment.deviation_map(ex, opts)
  argcheck.self(ex, meta, "deviation_map")
  if type(opts) ~= "table" then error("bad argument #1 to 'deviation_map' (table of options expected)", 2) end
  local j, i, path = opts.model, opts.bone, opts.path
  if not ex.models[j] then error(string.format("bad argument #1 to 'deviation_map' (option 'model': no model %s)", tostring(j)), 2) end
  if math.type(i) ~= "integer" or i < 1 or i > #ex.data then
    error(string.format("bad argument #1 to 'deviation_map' (option 'bone': a sample index 1..%d expected)", #ex.data), 2)
  end
  if type(path) ~= "string" then error("bad argument #1 to 'deviation_map' (option 'path': a file name without extension expected)", 2) end
  local render = require "bonelab.render"
  local e = opts.evaluate or ex.evaluate[1]
  local mdl = ex:model(j, e == "loo" and i or nil)
  local pred = mdl:predict(i)
  local actual = ex:sample(i)
  local h = hausdorff(pred, actual, {signed = true})
  local values = h:values("forward")
  pred:set_field("deviation", values)
  local dir = path:match("^(.*)/")
  if dir then
    local ok, err = core.mkdir(dir)
    if not ok then return nil, err end
  end
  local a = math.max(math.abs(h.forward.max_outside or 0), math.abs(h.forward.max_inside or 0), 1e-6)
  local range = opts.range or {-a, a}
  local files = {}
  local ok, err = pred:save(path .. ".ply", {field = "deviation", range = range})
  if not ok then return nil, err end
  files[#files + 1] = path .. ".ply"
  ok, err = pred:save(path .. ".vtp")
  if not ok then return nil, err end
  files[#files + 1] = path .. ".vtp"
  local title = opts.title or string.format("%s  model %s  bone %d  (%s)", ex.name, ex.models[j].label, i,
                                            e == "loo" and "leave-one-out" or "all")
  ok, err = render.png(pred, path .. ".png", {field = "deviation", range = range, title = title,
                                              width = opts.width, height = opts.height})
  if not ok then return nil, err end
  files[#files + 1] = path .. ".png"
  return files, h
end

function Experiment.table(ex, opts)
  argcheck.self(ex, meta, "table")
  return require("bonelab.report_table").new(ex, opts)
end

function Experiment.plot(ex, opts)
  argcheck.self(ex, meta, "plot")
  return require("bonelab.plot").deviation(ex, opts)
end

meta.__tostring = function(ex)
  return string.format("experiment '%s' (%d models on %d samples, template %d, evaluated %s; results in '%s')",
                       ex.name, #ex.models, #ex.data, ex.template, table.concat(ex.evaluate, " and "), ex.dir)
end

-- Kills the workers of a run that the calling chunk abandoned (an error while polling kills them already).
function Experiment.close(ex)
  argcheck.self(ex, meta, "close")
  for _, pid in ipairs(ex.workers or {}) do core.kill(pid, "term") end
  ex.workers = nil
end

return experiment
