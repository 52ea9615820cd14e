-- measure_spec: measure.long_bone and measure.params against the synthetic ground truth, after alignment.
local h = dofile(arg[0]:match("^(.*/)") .. "helper.lua")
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

-- Posed populations, aligned onto a bone of the style in the canonical frame, measured: every sample within
-- 1% (length), 3% (widths, heights), 2 degrees (angles). The truth of twist_angle is what synth.measure
-- finds on the clean bone (see the note in the report of this spec's commit).
for _, case in ipairs {{"chicken-metatarsus", "metatarsus"}, {"pig-femur", "femur"}} do
  local ds = synth.population(case[1], {n = 5, seed = 9, pose = true, noise = 0.03, vertices = {8000, 12000}})
  local ref = synth.long_bone({}, {style = case[2], vertices = 10000})
  local al = align.dataset(ds, {reference = ref})
  local rows, names = measure.params(al)
  assert(#rows == 5 and #names == #measure.names)
  local worst = {}
  for i = 1, #al do
    local truth = ds[i].params
    local clean = synth_core.measure(ds[i].clean)
    for _, k in ipairs(names) do
      local t = k == "twist_angle" and clean[k] or truth[k]
      local e = err(k, rows[i][k], t)
      assert(e <= tolerance(k), string.format("%s %s: measured %.4f, truth %.4f", ds[i].name, k, rows[i][k], t))
      worst[k] = math.max(worst[k] or 0, e)
    end
  end
  local out = {}
  for _, k in ipairs(names) do out[#out + 1] = string.format("%s %.2f", k, worst[k]) end
  io.stderr:write(case[1], " worst errors (% or degrees): ", table.concat(out, ", "), "\n")
end

-- long_bone on a canonical bone is synth's own measurement; names select
do
  local m = synth.long_bone({length = 90}, {vertices = 6000})
  local all, some = measure.long_bone(m), measure.long_bone(m, {"length", "twist_angle"})
  local ref = synth_core.measure(m)
  for _, k in ipairs(measure.names) do assert(all[k] == ref[k], k) end
  h.near(all.length, 90, 1e-6)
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
