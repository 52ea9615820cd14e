-- dataset_warnings_spec: bad data that dataset.load used to pass silently, now in ds.warnings (and on stderr
-- unless quiet): scans whose extent is implausible in millimetres (naming the likely unit), inside-out scans
-- (with the repair, option repair = true), params.csv rows that name no scan (naming the row), and a folder
-- of several kinds of bone (ds:kinds()). Synthetic scans only.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local bonelab = require "bonelab"
local mesh, dataset = bonelab.mesh, bonelab.dataset

local function bone(length) return bonelab.synth.long_bone({length = length}, {vertices = 800}) end

-- the same surface with every face reversed: its normals point in
local function inside_out(m)
  local faces = m:faces()
  for _, f in ipairs(faces) do f[2], f[3] = f[3], f[2] end
  return mesh.from(m:vertices(), faces)
end

local function folder(files, params)
  local dir = helper.tmpdir()
  for name, m in pairs(files) do assert(m:save(dir .. "/" .. name)) end
  if params then
    local f = assert(io.open(dir .. "/params.csv", "w"))
    f:write(params)
    f:close()
  end
  return dir
end

local function has(ds, text)
  for _, w in ipairs(ds.warnings) do if w:find(text, 1, true) then return w end end
  error("no warning with '" .. text .. "' among: " .. table.concat(ds.warnings, " | "), 2)
end

local function units()
  local metres = bone(80):transform({{0.001, 0, 0, 0}, {0, 0.001, 0, 0}, {0, 0, 0.001, 0}, {0, 0, 0, 1}})
  local dir = folder({["a.stl"] = metres, ["b.stl"] = bone(90)})
  local ds = assert(dataset.load(dir, {quiet = true}))
  local w = has(ds, "sample 'a' is ")
  assert(w:find("implausible for a bone in millimetres", 1, true) and w:find("likely in metres: load them with {units = \"m\"}", 1, true), w)
  assert(#ds.warnings == 1, table.concat(ds.warnings, " | "))
  -- in centimetres: 8 mm long, plausible; 0.8 mm: centimetres would make it 8 mm, metres 800 mm
  local cm = bone(80):transform({{0.1, 0, 0, 0}, {0, 0.1, 0, 0}, {0, 0, 0.1, 0}, {0, 0, 0, 1}})
  assert(#assert(dataset.load(folder({["c.stl"] = cm}), {quiet = true})).warnings == 0)
  local huge = bone(80):transform({{1000, 0, 0, 0}, {0, 1000, 0, 0}, {0, 0, 1000, 0}, {0, 0, 0, 1}})
  has(assert(dataset.load(folder({["d.stl"] = huge}), {quiet = true})), "likely in micrometres")
  -- the right unit: no warning
  local right = assert(dataset.load(folder({["a.stl"] = metres}), {units = "m", quiet = true}))
  assert(#right.warnings == 0, table.concat(right.warnings, " | "))
end

local function inside_out_scans()
  local dir = folder({["left.stl"] = inside_out(bone(80)), ["right.stl"] = bone(80)})
  local ds = assert(dataset.load(dir, {quiet = true}))
  local w = has(ds, "sample 'left' is inside out")
  assert(w:find("load with {repair = true}", 1, true) and #ds.warnings == 1, w)
  assert(not ds[1].mesh:check().outward)
  local fixed = assert(dataset.load(dir, {quiet = true, repair = true}))
  has(fixed, "sample 'left' was inside out")
  assert(fixed[1].mesh:check().outward and fixed[2].mesh:check().outward)
  helper.checkerr("bad argument #2 to 'load' (option 'repair': a boolean expected, got string)", dataset.load, dir,
                  {repair = "yes"})
end

local function params_rows()
  local dir = folder({["a.stl"] = bone(80), ["b.stl"] = bone(90)}, "name,length\na.stl,80\nc,70\n\nb,90\n")
  local ds = assert(dataset.load(dir, {quiet = true}))
  local w = has(ds, "params.csv:3: row 'c' names no scan")
  assert(#ds.warnings == 1 and ds[1].params.length == 80 and ds[2].params.length == 90, w)
end

local function kinds()
  local dir = folder({["FemurL.stl"] = bone(80), ["FemurR.stl"] = bone(81), ["TibiaL.stl"] = bone(70),
                      ["FirstMetatarsalL.stl"] = bone(30), ["SecondMetatarsalL.stl"] = bone(28),
                      ["ThirdMetatarsalL.stl"] = bone(27), ["FourthMetatarsalL.stl"] = bone(26)})
  local ds = assert(dataset.load(dir, {quiet = true}))
  local groups, text = ds:kinds()
  assert(#groups == 3 and groups[1].kind == "femur" and groups[2].kind == "metatarsal" and groups[3].kind == "tibia")
  assert(table.concat(groups[1].samples, ",") == "1,2" and #groups[2].samples == 4, table.concat(groups[1].samples, ","))
  assert(text == "femur (FemurL, FemurR), metatarsal (4), tibia (TibiaL)", text)
  has(ds, "the samples are of 3 kinds of bone: femur (FemurL, FemurR), metatarsal (4), tibia (TibiaL); a model is of one kind")
  -- names that say no kind: one group, no warning
  local plain = assert(dataset.load(folder({["2008_1489_l.stl"] = bone(80), ["x.stl"] = bone(82)}), {quiet = true}))
  local g = plain:kinds()
  assert(#g == 1 and g[1].kind == "unknown" and #plain.warnings == 0)
end

-- without quiet, the warnings go to stderr
local function on_stderr()
  local dir = folder({["a.stl"] = inside_out(bone(80))})
  local exe = arg[-1]
  local p = io.popen(string.format("%s -e 'require(\"bonelab\").dataset.load(%q)' 2>&1", exe, dir))
  local out = p:read("a")
  p:close()
  assert(out:find("dataset.load: warning: sample 'a' is inside out", 1, true), out)
end

units()
inside_out_scans()
params_rows()
kinds()
on_stderr()
print("ok")
