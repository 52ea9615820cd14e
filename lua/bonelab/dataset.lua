-- dataset: a list of bone samples, each with a name, a scan-like mesh and, where known, the clean mesh in
-- the canonical frame, the pose that maps clean to mesh, and a table of parameters. Saved as a folder of STL
-- files with params.csv and manifest.csv; any folder of scans with an optional params.csv loads as one.
local mesh = require "bonelab.mesh"

local dataset = {}
local methods = {}
local meta = {__name = "bonelab.dataset"}

meta.__index = function(ds, k)
  if math.type(k) == "integer" then return rawget(ds, "samples")[k] end
  return methods[k]
end
meta.__len = function(ds) return #rawget(ds, "samples") end
meta.__tostring = function(ds) return string.format("dataset: %d samples", #ds) end

local argcheck = require "bonelab.argcheck"
local typename = argcheck.typename

-- What is wrong with ds as the 'data' option of an entry point (model.train, experiment.new), or nil: it must
-- be a dataset with at least one sample.
function dataset.data_option_problem(ds)
  if type(ds) ~= "table" or #ds == 0 then return "option 'data': a dataset with samples expected" end
  local why = dataset.invalid(ds)
  return why and "option 'data': " .. why
end

-- What is wrong with ds as a list of samples (a dataset, or a plain list of {name =, mesh =, ...}), or nil:
-- the functions that take a dataset raise with it, naming their own argument.
function dataset.invalid(ds)
  if type(ds) ~= "table" then return "dataset expected, got " .. typename(ds) end
  for i = 1, #ds do
    local s = ds[i]
    if type(s) ~= "table" then return string.format("sample %d is a %s, not a table {name =, mesh =}", i, typename(s)) end
    if typename(s.mesh) ~= "bonelab.mesh" then return string.format("sample %d: mesh expected, got %s", i, typename(s.mesh)) end
    if s.clean ~= nil and typename(s.clean) ~= "bonelab.mesh" then
      return string.format("sample %d: clean mesh expected, got %s", i, typename(s.clean))
    end
  end
  return nil
end

-- dataset.new(samples) -> ds; samples is a list of {name =, mesh =, clean =, pose =, params =}
function dataset.new(samples)
  if type(samples) ~= "table" then error("bad argument #1 to 'new' (table of samples expected)", 2) end
  for i, s in ipairs(samples) do
    if type(s) == "table" and (type(s.name) ~= "string" or s.mesh == nil) then
      error(string.format("bad argument #1 to 'new' (sample %d needs a name and a mesh)", i), 2)
    end
  end
  local why = dataset.invalid(samples)
  if why then error("bad argument #1 to 'new' (" .. why .. ")", 2) end
  return setmetatable({samples = samples}, meta)
end

local store = require "bonelab.store"
local quote, mkdir = store.quote, store.mkdir

-- The parameter names of the dataset, in the order of synth.param_names first, then the rest sorted.
local function param_names(ds)
  local seen, out = {}, {}
  local ok, core = pcall(require, "bonelab.synth_core")
  local order = ok and core.param_names or {}
  local all = {}
  for i = 1, #ds do
    for k in pairs(ds[i].params or {}) do all[k] = true end
  end
  for _, k in ipairs(order) do
    if all[k] then out[#out + 1] = k; seen[k] = true end
  end
  local rest = {}
  for k in pairs(all) do if not seen[k] then rest[#rest + 1] = k end end
  table.sort(rest)
  for _, k in ipairs(rest) do out[#out + 1] = k end
  return out
end

local function fmt(x) return string.format("%.17g", x) end

-- landmarks.csv: a row per landmark of the samples that have them (ds[i].landmarks, {name = vertex}): the
-- vertex of the clean mesh (1-based) and its coordinates there. The femur's landmarks come in their own
-- order (synth.femur_landmarks), any others after them by name. nil when no sample has landmarks.
local function landmark_rows(ds)
  local ok, core = pcall(require, "bonelab.synth_core")
  local order = {}
  for i, k in ipairs(ok and core.femur_landmarks or {}) do order[k] = i end
  local rows = {"name,landmark,vertex,x,y,z"}
  for i = 1, #ds do
    local s, names = ds[i], {}
    for k in pairs(s.landmarks or {}) do names[#names + 1] = k end
    table.sort(names, function(a, b)
      if order[a] and order[b] then return order[a] < order[b] end
      if order[a] or order[b] then return order[a] ~= nil end
      return a < b
    end)
    for _, k in ipairs(names) do
      local v = s.landmarks[k]
      local x, y, z = (s.clean or s.mesh):vertex(v)
      rows[#rows + 1] = table.concat({s.name, k, string.format("%d", v), fmt(x), fmt(y), fmt(z)}, ",")
    end
  end
  return #rows > 1 and rows or nil
end

-- ds:save(dir) -> true, or nil and a message. Every file is written atomically, the meshes first and the
-- two tables last, so a save that fails half-way leaves the tables of the folder's previous contents whole.
function methods.save(ds, dir)
  argcheck.self(ds, meta, "save")
  if type(dir) ~= "string" then error("bad argument #1 to 'save' (directory name expected)", 2) end
  local made, why = mkdir(dir .. "/clean")
  if not made then return nil, string.format("cannot save dataset to '%s': %s", dir, why) end
  local names = param_names(ds)
  local params = {"name," .. table.concat(names, ",")}
  local manifest = {"name,file,clean,pose"}
  for i = 1, #ds do
    local s = ds[i]
    local file = s.name .. ".stl"
    local ok, err = s.mesh:save(dir .. "/" .. file)
    if not ok then return nil, err end
    local clean = ""
    if s.clean then
      -- a clean mesh with label sets (a femur's regions) goes to PLY, which keeps them (STL cannot)
      clean = "clean/" .. (#s.clean:label_sets() > 0 and s.name .. ".ply" or file)
      ok, err = s.clean:save(dir .. "/" .. clean)
      if not ok then return nil, err end
    end
    local pose = {}
    for r = 1, 4 do for c = 1, 4 do pose[#pose + 1] = fmt((s.pose or {})[r] and s.pose[r][c] or (r == c and 1 or 0)) end end
    manifest[#manifest + 1] = table.concat({s.name, file, clean, table.concat(pose, " ")}, ",")
    local row = {s.name}
    for _, k in ipairs(names) do
      local v = (s.params or {})[k]
      row[#row + 1] = v and fmt(v) or ""
    end
    params[#params + 1] = table.concat(row, ",")
  end
  local tables, landmarks = {{"params.csv", params}, {"manifest.csv", manifest}}, landmark_rows(ds)
  if landmarks then tables[3] = {"landmarks.csv", landmarks} end
  for _, t in ipairs(tables) do
    local ok, err = store.write_atomic(dir .. "/" .. t[1], table.concat(t[2], "\n") .. "\n")
    if not ok then return nil, err end
  end
  return true
end

local function split(line)
  local out = {}
  for field in (line .. ","):gmatch("([^,]*),") do out[#out + 1] = field:match("^%s*(.-)%s*$") end
  return out
end

-- params.csv: first column the file name (with or without extension), one column per parameter. Returns
-- the parameters by name and the rows ({name =, line =}) in the file's order.
local function read_params(path)
  local f = io.open(path, "r")
  if not f then return {}, {} end
  local header, rows = nil, {}
  local byname = {}
  local lineno = 0
  for line in f:lines() do
    lineno = lineno + 1
    line = line:gsub("\r$", "")
    if line ~= "" then
      local row = split(line)
      if not header then
        header = row
      else
        local p = {}
        for c = 2, #header do
          if row[c] and row[c] ~= "" then
            local v = tonumber(row[c])
            -- tonumber reads 1e999 as inf, which no measurement is
            local why = not v and "not a number" or (v ~= v or v == math.huge or v == -math.huge) and "not a finite number"
            if why then
              f:close()
              return nil, string.format("%s:%d: column '%s' is %s ('%s')", path, lineno, header[c], why, row[c])
            end
            p[header[c]] = v
          end
        end
        byname[row[1]] = p
        byname[(row[1]:gsub("%.%w+$", ""))] = p
        rows[#rows + 1] = {name = row[1], line = lineno}
      end
    end
  end
  f:close()
  return byname, rows
end

-- landmarks.csv (see landmark_rows): {sample name = {landmark = vertex}}, {} without the file.
local function read_landmarks(path)
  local f = io.open(path, "r")
  if not f then return {} end
  local byname, lineno = {}, 0
  for line in f:lines() do
    lineno = lineno + 1
    line = line:gsub("\r$", "")
    if lineno > 1 and line ~= "" then
      local row = split(line)
      local v = row[3] and row[3]:find("^%d+$") and math.tointeger(tonumber(row[3]))
      if not v or v < 1 or not row[2] or row[2] == "" then
        f:close()
        return nil, string.format("%s:%d: a landmark needs a name and a vertex number, got '%s'", path, lineno, line)
      end
      byname[row[1]] = byname[row[1]] or {}
      byname[row[1]][row[2]] = v
    end
  end
  f:close()
  return byname
end

local scan_ext = {stl = true, ply = true, obj = true, off = true}

local function list_scans(dir)
  local p = io.popen("ls -1 " .. quote(dir) .. " 2>/dev/null")
  if not p then return nil end
  local files = {}
  for name in p:lines() do
    local ext = name:match("%.(%w+)$")
    if ext and scan_ext[ext:lower()] then files[#files + 1] = name end
  end
  p:close()
  table.sort(files)
  return files
end

-- dataset.load(dir [, opts]) -> ds, or nil and a message. opts are passed to mesh.load (e.g. units).
-- nil when dir is a folder, else why it is not one: reading a folder fails with EISDIR (21) on Linux
local function not_a_folder(dir)
  local f, err = io.open(dir, "r")
  if not f then
    if err:sub(1, #dir + 2) == dir .. ": " then err = err:sub(#dir + 3) end
    return err:sub(1, 1):lower() .. err:sub(2)
  end
  local _, _, code = f:read(1)
  f:close()
  if code ~= 21 then return "not a folder" end
end

-- Raises at dataset.load's caller for options that mesh.load refuses: checked before any file is read, where
-- mesh.load would check them only at the first scan (a folder without scans returned "no scans" for them).
-- mesh.load checks its options before it opens its file, so a file name that cannot open asks it only that.
-- Returns the options for mesh.load and dataset.load's own (quiet, repair).
local own_options = {quiet = true, repair = true}
local function check_load_options(opts)
  local own = {}
  if type(opts) == "table" then
    local rest = {}
    for k, v in pairs(opts) do
      if own_options[k] then
        if type(v) ~= "boolean" then
          error(string.format("bad argument #2 to 'load' (option '%s': a boolean expected, got %s)", k, typename(v)), 3)
        end
        own[k] = v
      else
        rest[k] = v
      end
    end
    opts = rest
  end
  local ok, err = pcall(mesh.load, "", opts)
  if ok then return opts, own end
  local why = tostring(err):match("bad argument #2 to '[^']*' (%(.*%))$")
  if why then error("bad argument #2 to 'load' " .. why, 3) end
  error(err, 0)
end

-- The kinds of bone, by a word of the sample's name (FemurL, 2008_tibia_r, FifthMetatarsalR).
local bone_words = {
  {"femur", "femur"}, {"femor", "femur"}, {"tibia", "tibia"}, {"fibula", "fibula"}, {"patella", "patella"},
  {"metatars", "metatarsal"}, {"metacarp", "metacarpal"}, {"humer", "humerus"}, {"radius", "radius"},
  {"ulna", "ulna"}, {"phalan", "phalanx"}, {"clavic", "clavicle"}, {"scapul", "scapula"}, {"pelvi", "pelvis"},
  {"vertebr", "vertebra"}, {"calcane", "calcaneus"}, {"talus", "talus"},
}

local function kind_of(name)
  local low = tostring(name or ""):lower()
  for _, w in ipairs(bone_words) do
    if low:find(w[1], 1, true) then return w[2] end
  end
  return nil
end

-- ds:kinds() -> {{kind =, samples = {i, ...}, names = {...}}, ...}, text: the samples grouped by the kind of
-- bone that their names say, sorted by kind (names that say none are of kind "unknown"), and the groups as
-- text for messages: "femur (FemurL, FemurR), metatarsal (10)".
function methods.kinds(ds)
  argcheck.self(ds, meta, "kinds")
  local by, out = {}, {}
  for i = 1, #ds do
    local k = kind_of(ds[i].name) or "unknown"
    if not by[k] then
      by[k] = {kind = k, samples = {}, names = {}}
      out[#out + 1] = by[k]
    end
    local g = by[k]
    g.samples[#g.samples + 1] = i
    g.names[#g.names + 1] = tostring(ds[i].name)
  end
  table.sort(out, function(a, b) return a.kind < b.kind end)
  local text = {}
  for r, g in ipairs(out) do
    text[r] = string.format("%s (%s)", g.kind, #g.names <= 3 and table.concat(g.names, ", ") or #g.names)
  end
  return out, table.concat(text, ", ")
end

-- A bone's largest extent below 5 mm or above 2000 mm is not in millimetres: the unit that makes it a bone's
-- (nearest to 100 mm, the middle of that range by ratio), for the warning.
local unit_scale = {{"m", 1000}, {"cm", 10}}
local function unit_warning(name, m)
  local lo, hi = m:bbox()
  local extent = math.max(hi[1] - lo[1], hi[2] - lo[2], hi[3] - lo[3])
  if extent >= 5 and extent <= 2000 then return nil end
  local likely, best
  if extent > 0 and extent < 5 then
    for _, u in ipairs(unit_scale) do
      local e = extent * u[2]
      local off = math.abs(math.log(e / 100))
      if e >= 5 and e <= 2000 and (not best or off < best) then likely, best = u[1], off end
    end
  end
  local advice = likely and string.format("the scans are likely in %s: load them with {units = \"%s\"}",
                                          likely == "m" and "metres" or "centimetres", likely)
      or extent > 2000 and "the scans are likely in micrometres (scale them by 0.001)"
      or "check the scans' unit"
  return string.format("sample '%s' is %.3g mm across, implausible for a bone in millimetres (5 to 2000 mm): %s",
                       name, extent, advice)
end

-- The warnings of a loaded dataset (and the repairs): scans in another unit, inside-out scans, rows of
-- params.csv that name no scan, kinds of bone mixed.
local function load_warnings(ds, dir, rows, repair)
  local out, unit_warned = {}, 0
  for i = 1, #ds do
    local s = ds[i]
    local w = unit_warning(s.name, s.mesh)
    if w then
      unit_warned = unit_warned + 1
      if unit_warned <= 3 then out[#out + 1] = w end
    end
    local c = s.mesh:check()
    if c.closed and c.oriented and not c.outward then
      if repair then
        s.mesh:repair()
        out[#out + 1] = string.format("sample '%s' was inside out (its normals pointed in): turned (repair = true)", s.name)
      else
        out[#out + 1] = string.format("sample '%s' is inside out (its normals point in): load with {repair = true} " ..
                                      "to turn it, or call m:repair()", s.name)
      end
    end
  end
  if unit_warned > 3 then out[#out + 1] = string.format("(%d samples in all are not in millimetres)", unit_warned) end
  local names = {}
  for i = 1, #ds do names[ds[i].name] = true end
  for _, r in ipairs(rows) do
    if not names[r.name] and not names[(r.name:gsub("%.%w+$", ""))] then
      out[#out + 1] = string.format("%s/params.csv:%d: row '%s' names no scan of the folder: it is not used", dir,
                                    r.line, r.name)
    end
  end
  local kinds, text = ds:kinds()
  local known = 0
  for _, g in ipairs(kinds) do if g.kind ~= "unknown" then known = known + 1 end end
  if known > 1 then
    out[#out + 1] = string.format("the samples are of %d kinds of bone: %s; a model is of one kind: take one " ..
                                  "group of ds:kinds(), or put each kind in a folder of its own", #kinds, text)
  end
  return out
end

function dataset.load(dir, opts)
  if type(dir) ~= "string" then error("bad argument #1 to 'load' (directory name expected)", 2) end
  local own
  opts, own = check_load_options(opts)
  local why = not_a_folder(dir)
  if why then return nil, string.format("cannot load dataset '%s': %s", dir, why) end
  local params, perr = read_params(dir .. "/params.csv")
  if not params then return nil, perr end
  local rows = perr
  local landmarks, lerr = read_landmarks(dir .. "/landmarks.csv")
  if not landmarks then return nil, lerr end
  local samples = {}
  local mf = io.open(dir .. "/manifest.csv", "r")
  if mf then
    local first = true
    for line in mf:lines() do
      if first then
        first = false
      elseif line ~= "" then
        local row = split(line)
        local m, err = mesh.load(dir .. "/" .. row[2], opts)
        if not m then mf:close(); return nil, err end
        local clean
        if row[3] ~= "" then
          clean, err = mesh.load(dir .. "/" .. row[3], opts)
          if not clean then mf:close(); return nil, err end
        end
        local v = {}
        for x in (row[4] or ""):gmatch("%S+") do v[#v + 1] = tonumber(x) end
        local pose
        if #v == 16 then pose = {{v[1], v[2], v[3], v[4]}, {v[5], v[6], v[7], v[8]}, {v[9], v[10], v[11], v[12]}, {v[13], v[14], v[15], v[16]}} end
        samples[#samples + 1] = {name = row[1], mesh = m, clean = clean, pose = pose, params = params[row[1]] or {},
                                 landmarks = landmarks[row[1]], labels = clean and (clean:labels("regions"))}
      end
    end
    mf:close()
  else
    local files = list_scans(dir)
    if not files then return nil, string.format("cannot read directory '%s'", dir) end
    if #files == 0 then return nil, string.format("no scans (.stl, .ply, .obj, .off) in '%s'", dir) end
    for _, file in ipairs(files) do
      local m, err = mesh.load(dir .. "/" .. file, opts)
      if not m then return nil, err end
      local name = file:gsub("%.%w+$", "")
      samples[#samples + 1] = {name = name, mesh = m, params = params[file] or params[name] or {}}
    end
  end
  local ds = dataset.new(samples)
  ds.warnings = load_warnings(ds, dir, rows, own.repair)
  if not own.quiet then
    for _, w in ipairs(ds.warnings) do io.stderr:write("dataset.load: warning: ", w, "\n") end
  end
  return ds
end

-- ds:params(name) -> list of the values of one parameter, in sample order (nil where unknown)
function methods.column(ds, name)
  argcheck.self(ds, meta, "column")
  local out = {}
  for i = 1, #ds do out[i] = (ds[i].params or {})[name] end
  return out
end

return dataset
