-- align_spec: align.pca, align.icp and align.dataset on synthetic populations with random poses.
local h = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local bonelab = require "bonelab"
local align, synth, mesh = bonelab.align, bonelab.synth, bonelab.mesh

-- rotation angle (degrees) between two poses and the largest displacement (mm) they give a mesh's vertices
local function pose_error(A, B, m)
  local tr = 0
  for r = 1, 3 do for c = 1, 3 do tr = tr + A[r][c] * B[r][c] end end -- trace(A^T B) for rotations
  local deg = math.deg(math.acos(math.min(1, (tr - 1) / 2)))
  local mm = 0
  local V = m:vertices()
  for i = 1, #V, 5 do
    local p = V[i]
    local d2 = 0
    for r = 1, 3 do
      local a = A[r][1] * p[1] + A[r][2] * p[2] + A[r][3] * p[3] + A[r][4]
      local b = B[r][1] * p[1] + B[r][2] * p[2] + B[r][3] * p[3] + B[r][4]
      d2 = d2 + (a - b) ^ 2
    end
    mm = math.max(mm, math.sqrt(d2))
  end
  return deg, mm
end

-- align.pca: 4 rows of 4, a proper rotation, the centroid to the origin
do
  local m = synth.long_bone({}, {style = "femur", vertices = 6000})
  local M, frame = align.pca(m)
  assert(#M == 4 and #M[1] == 4 and M[4][4] == 1)
  local det = M[1][1] * (M[2][2] * M[3][3] - M[2][3] * M[3][2]) - M[1][2] * (M[2][1] * M[3][3] - M[2][3] * M[3][1]) +
              M[1][3] * (M[2][1] * M[3][2] - M[2][2] * M[3][1])
  h.near(det, 1, 1e-12)
  assert(frame.z[3] > 0.99, "the femur's proximal end goes to +z")
  assert(frame.variance[3] > frame.variance[1] and frame.variance[1] > frame.variance[2])
  local c = m:copy():transform(M)
  local M2, f2 = align.pca(c)
  for k = 1, 3 do h.near(f2.centroid[k], 0, 1e-9) end
  h.near(M2[3][3], 1, 1e-9)
end

-- every recovered pose within 0.5 degree and 0.2 mm of the truth: clean bone onto its posed, noisy scan
local worst_deg, worst_mm = 0, 0
for _, preset in ipairs {"chicken-metatarsus", "pig-femur"} do
  local ds = synth.population(preset, {n = 4, seed = 7, pose = true, noise = 0.05, holes = 2, vertices = {6000, 12000}})
  for i = 1, #ds do
    local M, rms, it, info = align.icp(ds[i].clean, ds[i].mesh)
    local deg, mm = pose_error(ds[i].pose, M, ds[i].clean)
    assert(deg < 0.5 and mm < 0.2, string.format("%s: pose error %.3f degree, %.3f mm", ds[i].name, deg, mm))
    assert(not info.mirrored and rms < 0.2 and it >= 1)
    worst_deg, worst_mm = math.max(worst_deg, deg), math.max(worst_mm, mm)
  end
end
io.stderr:write(string.format("icp pose error, worst of 8: %.4f degree, %.4f mm\n", worst_deg, worst_mm))

-- align.dataset: onto a bone in the canonical frame, every sample comes back close to its canonical pose
-- (not exactly: the samples differ in shape from the reference)
do
  local ds = synth.population("chicken-metatarsus", {n = 4, seed = 2, pose = true, vertices = 8000})
  local ref = synth.long_bone({}, {vertices = 8000})
  local al, report = align.dataset(ds, {reference = ref})
  assert(#al == 4 and #report == 4)
  for i = 1, 4 do
    assert(report[i].rms < 1, string.format("sample %d rms %.3f", i, report[i].rms))
    assert(al[i].name == ds[i].name and al[i].params == ds[i].params)
    local deg = pose_error(al[i].pose, {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}, al[i].clean)
    assert(deg < 3, string.format("sample %d is %.2f degrees from its canonical frame", i, deg))
  end
  -- reference by index: that sample is in its PCA frame, with rms 0
  local al1, rep1 = align.dataset(ds, {reference = 3})
  assert(rep1[3].rms == 0 and rep1[1].rms < 1)
  local M = align.pca(al1[3].mesh)
  h.near(M[3][3], 1, 1e-9)
end

-- proximal = "plateau": with a reference by index, every metatarsus lands with its proximal end up (the
-- moment rule puts the reference, and so every sample, upside down about half the time)
do
  local ds = synth.population("chicken-metatarsus", {n = 6, seed = 3, pose = true, vertices = 6000})
  local _, frame = align.pca(ds[1].mesh, {proximal = "plateau"})
  assert(frame.plateau > 1.5 and not frame.ambiguous.z, "plateau ratio " .. tostring(frame.plateau))
  for r = 1, 3 do
    local al = align.dataset(ds, {reference = r, proximal = "plateau"})
    for i = 1, #ds do
      local up = al[i].pose[3][3] -- canonical +z in the aligned frame
      assert(up > 0.98, string.format("reference %d: sample %d has its proximal end at %.2f of up", r, i, up))
    end
  end
end

-- mirror = "auto": a left femur among right ones is found and mirrored; the others are not
do
  local ds = synth.population("pig-femur", {n = 3, seed = 4, pose = true, vertices = 8000})
  ds[2].mesh:mirror("x")
  local al, report = align.dataset(ds, {mirror = "auto"})
  for i = 1, 3 do
    assert(report[i].mirrored == (i == 2), "sample " .. i .. " mirrored: " .. tostring(report[i].mirrored))
  end
  local _, plain = align.dataset(ds, {mirror = false})
  assert(not plain[2].mirrored and plain[2].rms > 1.2 * report[2].rms,
         string.format("mirrored fit %.3f, plain %.3f", report[2].rms, plain[2].rms))
  io.stderr:write(string.format("mirrored femur: rms %.3f mm mirrored, %.3f mm not\n", report[2].rms, plain[2].rms))
  assert(al[2].mesh:volume() > 0, "a mirrored mesh stays outward")
end

-- misuse
do
  local m = synth.long_bone({}, {vertices = 3000})
  h.checkerr("bonelab.mesh expected", align.pca, 42)
  h.checkerr("unknown option 'bogus'", align.icp, m, m, {bogus = 1})
  h.checkerr("option 'trim' must be between 0 and 0.9", align.icp, m, m, {trim = 1})
  h.checkerr("option 'init': 4x4 matrix expected", align.icp, m, m, {init = {1, 2}})
  h.checkerr("bad argument #3 to 'icp' (option 'init': 4x4 matrix expected (4 rows of 4, or 16 numbers), got string)",
             function() return align.icp(m, m, {init = "identity"}) end)
  h.checkerr("bad argument #3 to 'icp' (option 'init': last row must be 0 0 0 1 (affine transforms only))",
             function() return align.icp(m, m, {init = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 1, 1}}}) end)
  h.checkerr("align.pca: the mesh's principal axes are not defined", align.pca, mesh.icosphere(5, 2))
  h.checkerr("moving mesh: the mesh has no area", align.icp, mesh.from({{0, 0, 0}}, {}), m)
  -- issue 16: three fins on one edge diverged for 81 s against a femur, to an RMS of 3e18 mm, without an error
  local fins = mesh.from({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}}, {{1, 2, 3}, {1, 2, 4}, {1, 2, 5}})
  h.checkerr("align.icp: icp diverges from every start: the RMS distance of its kept correspondences grew from",
             align.icp, fins, mesh.box(200, 50, 40))
  local ds = synth.population("chicken-metatarsus", {n = 2, vertices = 3000})
  h.checkerr("reference 5 is not a sample", align.dataset, ds, {reference = 5})
  h.checkerr("option 'mirror' must be \"auto\" or false", align.dataset, ds, {mirror = "yes"})
  h.checkerr("unknown option 'refrence'", align.dataset, ds, {refrence = 1})
  -- was "attempt to index a nil value (local 'A')" from align.lua
  h.checkerr("bad argument #2 to 'compose' (4x4 matrix expected: 4 rows of 4 numbers)", align.compose,
             {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}, {{1, 0, 0}})
  h.checkerr("bad argument #1 to 'dataset' (sample 2: mesh expected, got nil)", align.dataset, {ds[1], {name = "x"}})
  h.checkerr("option 'reference' must be a sample index or a mesh", align.dataset, ds, {reference = "first"})
  h.checkerr("option 'proximal': invalid value 'top' (expected one of \"moment\", \"plateau\")", align.pca, m,
             {proximal = "top"})
  h.checkerr("unknown option 'proximl'", align.pca, m, {proximl = "plateau"})
  h.checkerr("option 'proximal': invalid value 'up'", align.icp, m, m, {proximal = "up"})
  h.checkerr("bad argument #2 to 'dataset' (option 'proximal': invalid value 'top'", align.dataset, ds,
             {proximal = "top"})
  -- an identity init is kept when it is right
  local M, rms = align.icp(m, m, {init = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}})
  assert(rms < 1e-6 and math.abs(M[1][1] - 1) < 1e-9)
end

-- option cache: each sample's transform is kept by content, so a second alignment of the same data aligns
-- nothing and gives the same meshes; a changed sample is aligned again; progress goes to stderr unless quiet
do
  local ds = synth.population("chicken-metatarsus", {n = 3, seed = 5, pose = true, vertices = 3000})
  local cache = bonelab.model.cache()
  local calls = 0
  local core = require "bonelab.align_core"
  local real = core.icp
  core.icp = function(...) calls = calls + 1; return real(...) end
  local a = align.dataset(ds, {reference = 2, cache = cache, quiet = true})
  assert(calls == 2, calls)
  local b, report = align.dataset(ds, {reference = 2, cache = cache, quiet = true})
  assert(calls == 2, "aligned again: " .. calls)
  for i = 1, 3 do
    assert(bonelab.model.hash(a[i].mesh) == bonelab.model.hash(b[i].mesh))
    assert(report[i].rms == a[i].alignment.rms and report[i].mirrored == a[i].alignment.mirrored)
  end
  -- other options are other entries
  align.dataset(ds, {reference = 2, cache = cache, quiet = true, trim = 0.2})
  assert(calls == 4, calls)
  core.icp = real
  h.checkerr("option 'cache': an object with get and put expected", align.dataset, ds, {cache = {}})
end
print("ok")
