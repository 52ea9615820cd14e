-- measure_spec: measure.long_bone and measure.params against the synthetic ground truth, after alignment.
local h = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local bonelab = require "bonelab"
local align, synth, measure, mesh = bonelab.align, bonelab.synth, bonelab.measure, bonelab.mesh
local synth_core = require "bonelab.synth_core"

-- the error of a measured value against the truth: percent for sizes, degrees for angles
local function err(k, v, t)
  if k:find("angle") then return math.abs(v - t) end
  return 100 * math.abs(v - t) / t
end
local tol = {length = 1}
local function tolerance(k) return tol[k] or (k:find("angle") and 2 or 3) end

-- The inverse of a rigid 4x4 pose (rows), so that a scan can be put back in its canonical frame.
local function inverse_pose(P)
  local R = {{P[1][1], P[2][1], P[3][1]}, {P[1][2], P[2][2], P[3][2]}, {P[1][3], P[2][3], P[3][3]}}
  local inv = {}
  for i = 1, 3 do
    inv[i] = {R[i][1], R[i][2], R[i][3], -(R[i][1] * P[1][4] + R[i][2] * P[2][4] + R[i][3] * P[3][4])}
  end
  inv[4] = {0, 0, 0, 1}
  return inv
end

-- Two checks on posed, noisy populations, every sample and every parameter, against the truth:
-- 1. measurement: each scan in its canonical frame (its true pose undone) is measured within 1% (length),
--    3% (widths, heights) and 2 degrees (angles) of the truth: noise and resolution are the measurement's
--    to handle;
-- 2. end to end: each scan aligned onto a bone of its style (align.dataset), then measured, to the same
--    limits: the alignment leaves a turn about the long axis and a tilt of a degree or two, which the
--    measurement undoes by finding the bone's own canonical frame from its shape.
-- And the clean bones measure as their truth: the generator fits every parameter, the twist too.
for _, case in ipairs {{"chicken-metatarsus", "metatarsus"}, {"pig-femur", "femur"}} do
  local ds = synth.population(case[1], {n = 5, seed = 9, pose = true, noise = 0.03, vertices = {8000, 12000}})
  local ref = synth.long_bone({}, {style = case[2], vertices = 10000})
  local al = align.dataset(ds, {reference = ref})
  local rows, names = measure.params(al)
  assert(#rows == 5 and #names == #measure.names)
  local worst, worst_e2e = {}, {}
  for i = 1, #al do
    local truth = ds[i].params
    local clean = synth_core.measure(ds[i].clean)
    local canonical = measure.long_bone(ds[i].mesh:copy():transform(inverse_pose(ds[i].pose)))
    for _, k in ipairs(names) do
      local t = truth[k]
      assert(err(k, clean[k], t) <= (k:find("angle") and 0.03 or k == "length" and 1e-9 or 0.03),
             string.format("%s %s of the clean bone: %.4f, truth %.4f", ds[i].name, k, clean[k], t))
      local e = err(k, canonical[k], t)
      assert(e <= tolerance(k), string.format("%s %s: measured %.4f, truth %.4f", ds[i].name, k, canonical[k], t))
      worst[k] = math.max(worst[k] or 0, e)
      local e2 = err(k, rows[i][k], t)
      assert(e2 <= tolerance(k), string.format("%s %s after alignment: measured %.4f, truth %.4f", ds[i].name,
                                               k, rows[i][k], t))
      worst_e2e[k] = math.max(worst_e2e[k] or 0, e2)
    end
  end
  for label, w in pairs {["in the canonical frame"] = worst, ["after align.dataset"] = worst_e2e} do
    local out = {}
    for _, k in ipairs(names) do out[#out + 1] = string.format("%s %.2f", k, w[k]) end
    io.stderr:write(case[1], " worst errors ", label, " (% or degrees): ", table.concat(out, ", "), "\n")
  end
end

-- long_bone on a canonical bone is synth's own measurement; names select
do
  local m = synth.long_bone({length = 90}, {vertices = 6000})
  local all, some = measure.long_bone(m), measure.long_bone(m, {"length", "twist_angle"})
  -- the same definitions, on a copy smoothed against scanner noise: within 0.5% and 0.3 degree on a clean bone
  local ref = synth_core.measure(m)
  for _, k in ipairs(measure.names) do assert(err(k, all[k], ref[k]) <= (k:find("angle") and 0.3 or 0.5), k) end
  h.near(all.length, 90, 1e-3 * 90) -- the smoothed copy moves the ends by hundredths of a mm
  assert(some.length == all.length and some.twist_angle == all.twist_angle and some.head_width == nil)
  assert(measure.long_bone(m, "length").length == all.length)
end

-- measure.params: given values (params.csv) mix with measured ones
do
  local ds = synth.population("chicken-metatarsus", {n = 3, seed = 1, vertices = 6000})
  local rows = measure.params(ds, {"length", "head_width"}, {given = {"head_width"}})
  for i = 1, 3 do
    assert(rows[i].head_width == ds[i].params.head_width)
    h.near(rows[i].length, ds[i].params.length, 1e-3 * ds[i].params.length)
  end
  local given = measure.params(ds, nil, {given = true})
  assert(given[2].twist_angle == ds[2].params.twist_angle)
  -- a user's own column can be given, not measured
  ds[1].params.bmi = 21; ds[2].params.bmi = 23; ds[3].params.bmi = 25
  assert(measure.params(ds, {"bmi", "length"}, {given = {"bmi"}})[3].bmi == 25)
  h.checkerr("unknown parameter 'bmi': it can be given, not measured", measure.params, ds, {"bmi"})
  ds[2].params.bmi = nil
  h.checkerr("sample 'chicken-metatarsus-2' has no given value of 'bmi'", measure.params, ds, {"bmi"}, {given = true})
  h.checkerr("given parameter 'length' is not among the names asked", measure.params, ds, {"head_width"}, {given = {"length"}})
  h.checkerr("unknown option 'gven'", measure.params, ds, nil, {gven = true})
  h.checkerr("bad argument #1 to 'params' (sample 1 is a number, not a table {name =, mesh =})", measure.params, {5})
end

-- measure.rows: the one reading of a dataset's parameters (model.train and experiment.new), name by name
do
  local ds = synth.population("chicken-metatarsus", {n = 3, seed = 2, vertices = 6000})
  local rows, source = measure.rows(ds, {"length", "head_width"})
  assert(source == "given" and rows[2].length == ds[2].params.length and rows[3].head_width == ds[3].params.head_width)
  rows, source = measure.rows(ds, {"length"}, "measured")
  assert(source == "measured" and rows[1].length ~= ds[1].params.length)
  h.near(rows[1].length, ds[1].params.length, 1e-2 * ds[1].params.length)
  ds[2].params.length = nil -- not given by every sample: measured, the others given
  rows, source = measure.rows(ds, {"length", "tail_width"})
  assert(source == "given and measured" and rows[1].tail_width == ds[1].params.tail_width)
  assert(rows[1].length ~= ds[1].params.length and rows[2].length > 0)
  h.checkerr("sample 'chicken-metatarsus-2' has no value of parameter 'length'", measure.rows, ds, {"length"}, "given")
  h.checkerr("unknown parameter 'bmi' (not given by every sample, and not measurable; measurable: length, ",
             measure.rows, ds, {"bmi"})
  ds[1].params.bmi, ds[2].params.bmi, ds[3].params.bmi = 20, "tall", 22
  h.checkerr("sample 'chicken-metatarsus-2': parameter 'bmi' must be a number, got string", measure.rows, ds, {"bmi"})
  ds[2].params.bmi = 0 / 0
  h.checkerr("sample 'chicken-metatarsus-2': parameter 'bmi' is not finite (nan)", measure.rows, ds, {"bmi"})
  h.checkerr("bad argument #3 to 'rows' (\"auto\", \"given\" or \"measured\" expected)", measure.rows, ds, {"bmi"}, "guess")
  h.checkerr("bad argument #1 to 'rows' (dataset expected, got number)", measure.rows, 5, {"bmi"})
  -- the errors name the caller's line (level 1), or its caller's (level 2: model.train's caller)
  local line = debug.getinfo(1, "l").currentline
  local ok, msg = pcall(function() local r = measure.rows(ds, {"shoe"}) return r end)
  assert(not ok and msg:find("measure_spec.lua:" .. (line + 1) .. ": unknown parameter 'shoe'", 1, true), msg)
  local function train_like() local r = measure.rows(ds, {"shoe"}, nil, 2) return r end
  ok, msg = pcall(function() local r = train_like() return r end)
  assert(not ok and msg:find("measure_spec.lua:" .. (line + 4) .. ": unknown parameter 'shoe'", 1, true), msg)
end

-- bad input: tiny, open, not in a bone frame, unknown names
do
  h.checkerr("measure.long_bone: the mesh is too small to measure (12 faces", measure.long_bone, mesh.box(1, 1, 1))
  local m = synth.long_bone({}, {vertices = 4000})
  h.checkerr("unknown parameter 'lenght' (known: length, ", measure.long_bone, m, {"lenght"})
  local tilted = m:copy():rotate("x", 90)
  h.checkerr("the mesh is not in a bone frame: its long axis is 90 degrees from z (align it first: " ..
             "m:transform(align.pca(m))", measure.long_bone, tilted)
  local ok, why = measure.check(tilted)
  assert(ok == nil and why:find("not in a bone frame", 1, true))
  assert(measure.check(m) == true)
  local open = synth_core.holes(m, {count = 2, radius = 2, seed = 1})
  h.checkerr("the mesh is open", measure.long_bone, open)
  local ds = synth.population("chicken-metatarsus", {n = 2, seed = 1, pose = true, vertices = 3000})
  h.checkerr("cannot measure sample 'chicken-metatarsus-", measure.params, ds)
end
print("ok")
