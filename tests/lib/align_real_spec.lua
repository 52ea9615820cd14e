-- align_real_spec: every pair of the real left femurs of ../shared/data/femur-ct aligns (skipped without them).
local h = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local bonelab = require "bonelab"
local align, mesh = bonelab.align, bonelab.mesh

local files = {"2007_5028_l", "2008_0006_l", "2008_0019_l", "2008_0051_l", "2008_0158_l", "2008_1342_l",
               "2008_1461_l", "2008_1489_l", "2008_1524_l"}
if not h.shared_data("femur-ct/" .. files[1] .. ".stl") then
  h.skip("the real femurs (BONELAB_SHARED_DATA/femur-ct) are not here")
end
local m = {}
for i, f in ipairs(files) do m[i] = assert(mesh.load(h.shared_data("femur-ct/" .. f .. ".stl"))) end

-- Every unordered pair, the second onto the first, with a uniform scale (the femurs are 408-465 mm long: a
-- rigid fit of two sizes is dominated by the size): a different person's femur fits within 5 mm RMS (the
-- shape differences), and none of these same-side bones is taken for a mirror image.
local all = {}
for i = 1, #m do
  for j = i + 1, #m do
    local _, rms, it, info = align.icp(m[j], m[i], {mirror = true, scale = true})
    assert(rms < 5, string.format("%s onto %s: rms %.2f mm", files[j], files[i], rms))
    assert(not info.mirrored, files[j] .. " onto " .. files[i] .. " was mirrored")
    all[#all + 1] = rms
  end
end
table.sort(all)
local s = 0
for _, r in ipairs(all) do s = s + r end
io.stderr:write(string.format("femur-ct, %d pairs (rigid + scale): rms min %.2f, median %.2f, mean %.2f, max %.2f mm\n", #all,
                              all[1], all[(#all + 1) // 2], s / #all, all[#all]))

-- mirror = "auto" on a mirrored copy: found, and brought back onto the original
local left = m[2]:copy():mirror("x"):rotate("z", 40)
local _, rms, _, info = align.icp(left, m[2], {mirror = true})
assert(info.mirrored and rms < 0.05, string.format("mirrored copy: rms %.3f, mirrored %s", rms, tostring(info.mirrored)))
local ds = bonelab.dataset.new({{name = "a", mesh = m[1]}, {name = "b", mesh = left}, {name = "c", mesh = m[3]}})
local _, report = align.dataset(ds, {mirror = "auto"})
assert(report[2].mirrored and not report[3].mirrored)

-- The two proximal rules on the real bones, whose files have the body's superior direction along +z: the
-- moment rule puts every femur's head up, the plateau rule the tibiae's plateau (and the moment rule would
-- not).
for i, f in ipairs(files) do
  local _, fr = align.pca(m[i])
  assert(fr.z[3] > 0.9, f .. ": the moment rule does not put the femoral head up")
end
for _, f in ipairs {"TibiaL", "TibiaR"} do
  local file = h.shared_data("vhp-female/" .. f .. ".stl")
  if not file then
    h.skip_rest("the tibiae (BONELAB_SHARED_DATA/vhp-female) are not here")
    break
  end
  local t = assert(mesh.load(file))
  local _, fp = align.pca(t, {proximal = "plateau"})
  assert(fp.z[3] > 0.9 and fp.plateau > 2, string.format("%s: plateau rule z %.2f, ratio %.2f", f, fp.z[3], fp.plateau))
  local _, fr = align.pca(t)
  assert(fr.z[3] < -0.9, f .. ": the moment rule puts the tibial plateau up")
end
print("ok")
