-- hausdorff_spec: hausdorff(a, b [, opts]) from Lua: results, sides, statistics, regions, misuse.
local t = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local checkerr, near = t.checkerr, t.near
local bonelab = require "bonelab"
local mesh, hausdorff = bonelab.mesh, bonelab.hausdorff

-- two boxes, one inside the other: a's corners are 1 from b's faces, b's corners sqrt(3) from a's
local a, b = mesh.box(2), mesh.box(4)
local r = hausdorff(a, b)
assert(getmetatable(r).__name == "bonelab.hausdorff.result")
near(r.max, math.sqrt(3))
near(r.forward.max, 1)
near(r.backward.max, math.sqrt(3))
near(r.mean, (8 + 8 * math.sqrt(3)) / 16)
near(r.rms, math.sqrt((8 + 8 * 3) / 16))
assert(r.n == 16 and r.forward.n == 8 and r.backward.n == 8)
near(r.p95, math.sqrt(3))
near(r:percentile(50), 1)      -- 8 of 16 samples are 1: the nearest rank
near(r:percentile(0), 1)
near(r:percentile(100), r.max)
assert(r.forward.side == "forward" and r.side == "symmetric")
assert(r.forward.forward == nil, "a side has no sides")
assert(type(r.seconds) == "number" and r.seconds >= 0)
assert(hausdorff.compute(a, b).max == r.max)
assert(tostring(r):find("^hausdorff %(symmetric, 16 samples%): max 1.732"))

-- argmax: on both surfaces, with the side it is on
local am = r.argmax
assert(am.side == "backward")
near(math.abs(am.b[1]), 2)
near(math.abs(am.a[1]), 1)
near(am.distance, math.sqrt(3))
assert(math.type(am.vertex) == "integer" and am.vertex >= 1 and am.vertex <= 8)
assert(math.type(am.face) == "integer")

-- per-sample values, in the vertex order of the sampled mesh
local v = r:values("forward")
assert(#v == #a)
for i = 1, #v do near(v[i], 1) end
assert(#r.backward:values() == #b)
assert(#r.forward:values("forward") == #a)

-- histogram: counts per bin and the bin edges, default range [0, max]
local counts, edges = r:histogram(2)
assert(#counts == 2 and #edges == 3)
assert(counts[1] == 0 and counts[2] == 16)
near(edges[3], r.max)
local c2 = r.forward:histogram(4, 0, 2)
assert(c2[3] == 8)

-- one-sided
local f = hausdorff(a, b, {symmetric = false})
near(f.max, 1)
assert(f.backward == nil)
-- it says so (it said "symmetric")
assert(f.side == "forward" and tostring(f):find("^hausdorff %(forward, "), tostring(f))

-- the first paper's definition: nearest vertices only
near(hausdorff(a, b, {mode = "vertex"}).forward.max, math.sqrt(3))

-- signed: negative inside b, positive outside
local s = hausdorff(a, b, {signed = true})
near(s.forward.max_inside, 1)
near(s.forward.max_outside, 0)
near(s.backward.max_outside, math.sqrt(3))
near(s.max, math.sqrt(3))         -- statistics are of absolute values
assert(s.forward:values()[1] < 0)
assert(r.max_inside == nil, "signed fields only with signed = true")

-- a mesh against itself and against a translated copy
local m = mesh.icosphere(10, 3)
assert(hausdorff(m, m).max == 0)
local moved = m:copy():translate(0, 0, 0.25)
local rt = hausdorff(m, moved)
assert(rt.max <= 0.25 + 1e-12 and rt.max > 0.2)

-- surface sampling: reproducible by seed, counts by samples or density
local sa = hausdorff(m, moved, {sampling = "surface", samples = 2000, seed = 5})
local sb = hausdorff(m, moved, {sampling = "surface", samples = 2000, seed = 5})
local sc = hausdorff(m, moved, {sampling = "surface", samples = 2000, seed = 6})
assert(sa.forward.n == 2000 and sa.max == sb.max and sa.mean == sb.mean and sa.mean ~= sc.mean)
local sd = hausdorff(m, moved, {sampling = "surface", density = 2})
assert(sd.forward.n == math.ceil(2 * m:area()))

-- weighted vertex samples: the symmetric mean is an area average over both surfaces
local w = hausdorff(m, moved, {weighted = true})
near(w.weight, m:area() + moved:area(), 1e-9)

-- regions: per-label results and the second paper's weighted total
local function labels_by_sign(x)
  local l = {}
  for i, p in ipairs(x:vertices()) do l[i] = p[1] > 0 and 1 or 2 end
  return l
end
local bb = mesh.box(4, 2, 2)
local rr = hausdorff(a, bb, {regions = {labels_by_sign(a), labels_by_sign(bb)}, weights = {[1] = 0.25, [2] = 0.5}})
assert(rr.regions[1] and rr.regions[2] and rr.regions[3] == nil)
near(rr.regions[1].forward.max, 0)
near(rr.regions[1].backward.max, 1)
near(rr.regions[1].max, 1)
near(rr.total, 0.25 * rr.regions[1].max + 0.5 * rr.regions[2].max)
assert(rr.regions[1].argmax.vertex == nil, "region argmax has no indices")
assert(rr.regions[1].regions == nil)
assert(r.total == nil and r.regions == nil)

-- regions from a label set of both meshes: the same results; a label the set names is keyed by its name
local la, lbb = a:copy(), bb:copy()
la:set_labels("side", labels_by_sign(a), {[1] = "right"})
lbb:set_labels("side", labels_by_sign(bb), {[2] = "left"})
local rs = hausdorff(la, lbb, {regions = "side", weights = {right = 0.25, [2] = 0.5}})
assert(rs.regions.right and rs.regions.left and rs.regions[1] == nil and rs.regions[2] == nil)
assert(rs.regions.right.label == 1 and rs.regions.right.name == "right" and rs.regions.left.label == 2)
near(rs.regions.right.max, rr.regions[1].max)
near(rs.regions.left.forward.max, rr.regions[2].forward.max)
near(rs.total, rr.total)
assert(rr.regions[1].name == nil and rr.regions[1].label == 1, "array labels have no names")
local unnamed = a:copy():set_labels("side", labels_by_sign(a))
local ru = hausdorff(unnamed, bb:copy():set_labels("side", labels_by_sign(bb)), {regions = "side"})
assert(ru.regions[1] and ru.regions[2] and ru.regions[1].name == nil)
near(ru.regions[2].max, rr.regions[2].max)
checkerr("option 'regions': mesh a has no label set 'sides'", hausdorff, la, lbb, {regions = "sides"})
checkerr("option 'regions': mesh b has no label set 'side'", hausdorff, la, bb, {regions = "side"})
checkerr("option 'regions': {labels_a, labels_b} or a label set name expected, got number", hausdorff, la, lbb,
         {regions = 1})
checkerr("option 'weights': no label of label set 'side' is named 'middle'", hausdorff, la, lbb,
         {regions = "side", weights = {middle = 1}})
checkerr("option 'weights': label 1 has two weights", hausdorff, la, lbb,
         {regions = "side", weights = {right = 1, [1] = 2}})
checkerr("option 'weights': keys must be integer labels, got string", hausdorff, a, bb,
         {regions = {labels_by_sign(a), labels_by_sign(bb)}, weights = {right = 1}})
lbb:set_labels("side", labels_by_sign(bb), {[1] = "east"})
checkerr("label 1 is 'right' in mesh a but 'east' in mesh b", hausdorff, la, lbb, {regions = "side"})

-- misuse raises, naming the option
checkerr("bonelab.mesh expected", hausdorff, a, nil)
checkerr("unknown option 'sampels'", hausdorff, a, b, {sampels = 3})
checkerr("option 'sampling'", hausdorff, a, b, {sampling = "random"})
checkerr("option 'mode'", hausdorff, a, b, {mode = "faces"})
checkerr("option 'samples': positive integer expected, got -3", hausdorff, a, b, {sampling = "surface", samples = -3})
checkerr("option 'samples' needs sampling = 'surface'", hausdorff, a, b, {samples = 10})
checkerr("option 'density': positive number expected", hausdorff, a, b, {sampling = "surface", density = 0})
checkerr("options 'samples' and 'density' exclude each other", hausdorff, a, b,
         {sampling = "surface", samples = 10, density = 1})
checkerr("option 'weighted' applies to sampling = 'vertices'", hausdorff, a, b, {sampling = "surface", weighted = true})
checkerr("option 'signed' needs mode = 'surface'", hausdorff, a, b, {signed = true, mode = "vertex"})
checkerr("option 'symmetric'", hausdorff, a, b, {symmetric = "yes"})
checkerr("option 'regions': labels_a has 3 labels, mesh a has 8 vertices", hausdorff, a, b,
         {regions = {{1, 2, 3}, labels_by_sign(b)}})
checkerr("option 'regions': {labels_a, labels_b} expected, labels_b is nil", hausdorff, a, b,
         {regions = {labels_by_sign(a)}})
checkerr("option 'regions': label 2 of labels_a is not an integer", hausdorff, a, b,
         {regions = {{1, 1.5, 1, 1, 1, 1, 1, 1}, labels_by_sign(b)}})
checkerr("option 'weights' needs option 'regions'", hausdorff, a, b, {weights = {[1] = 1}})
checkerr("option 'weights': weight for label 9, which is not a region", hausdorff, a, bb,
         {regions = {labels_by_sign(a), labels_by_sign(bb)}, weights = {[9] = 1}})
-- a negative weight gave a negative total
checkerr("option 'weights': weight of label 1 must not be negative (got -0.5)", hausdorff, a, bb,
         {regions = {labels_by_sign(a), labels_by_sign(bb)}, weights = {[1] = -0.5}})
checkerr("region 1 has samples in mesh b but no faces in mesh a", hausdorff, a, bb,
         {regions = {{7, 7, 7, 7, 7, 7, 7, 7}, labels_by_sign(bb)}})
checkerr("percentile in [0, 100] expected, got 150", r.percentile, r, 150)
checkerr("side expected", r.values, r)
checkerr("invalid option 'sideways'", r.values, r, "sideways")
checkerr("this result is the forward side", r.forward.values, r.forward, "backward")
checkerr("no backward side", f.values, f, "backward")
checkerr("number of bins in [1, 1e8] expected, got 0", r.histogram, r, 0)

-- empty and non-finite meshes
local empty = mesh.from({}, {})
checkerr("mesh a has no vertices", hausdorff, empty, b)
local cloud = mesh.from({{0, 0, 0}, {1, 0, 0}}, {})
checkerr("mesh b has no faces", hausdorff, a, cloud)
near(hausdorff(cloud, b, {symmetric = false}).max, 2 - 0)   -- (0,0,0) is 2 from b's faces, (1,0,0) is 1
local nan = mesh.box(1)
checkerr("finite", function() nan:set_vertex(2, 0 / 0, 0, 0); return hausdorff(a, nan) end)

-- a closed mesh raises
local gone = mesh.box(1)
gone:close()
checkerr("attempt to use a closed mesh", hausdorff, gone, b)

-- real femurs: the result is symmetric in its arguments and its sides agree with the one-sided calls
local p0 = t.shared_data("femur-pca/femur_train_00.off")
local p1 = t.shared_data("femur-pca/femur_train_01.off")
if not (p0 and p1) then
  t.skip_rest("femur-pca not found in BONELAB_SHARED_DATA")
  print("hausdorff_spec: ok")
  return
end
local fa, fb = assert(mesh.load(p0)), assert(mesh.load(p1))
local rf = hausdorff(fa, fb)
local rb = hausdorff(fb, fa)
assert(rf.max == rb.max and rf.forward.max == rb.backward.max)
near(rf.mean, rb.mean, 1e-12)
assert(hausdorff(fa, fb, {symmetric = false}).max == rf.forward.max)
assert(rf.max > 1 and rf.max < 100 and rf.p95 < rf.max and rf.mean < rf.p95)
print("hausdorff_spec: ok")
