-- mesh_real_spec: the checks and repairs on the real bone meshes of ../shared/data, when they are present.
local t = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local mesh = require "bonelab".mesh

local ct = t.shared_data("femur-ct/2008_0006_l.stl")
local vhp = t.shared_data("vhp-female/FemurL.stl")
if not ct or not vhp then t.skip("../shared/data (real femurs) is not on this machine") end

-- every CT femur is a closed, outward, single-component surface
local dir = ct:match("^(.*/)")
for _, name in ipairs{"2007_5028_l", "2008_0006_l", "2008_0019_l", "2008_0051_l", "2008_0158_l",
                      "2008_1342_l", "2008_1461_l", "2008_1489_l", "2008_1524_l"} do
  local m = assert(mesh.load(dir .. name .. ".stl"))
  local r = m:check()
  assert(r.closed and r.outward and r.components == 1, name)
  assert(r.duplicate_vertices == 0, name .. ": STL corners are welded")
  local lo, hi = m:bbox()
  assert(hi[3] - lo[3] > 350 and hi[3] - lo[3] < 500 or hi[1] - lo[1] > 350, name .. ": a whole femur in mm")
end

-- the Visible Human femur is in metres and inside out: repair turns it outward, keeping its size
local m = assert(mesh.load(vhp, {units = "m"}))
local r = m:check()
assert(r.closed and r.oriented and not r.outward and m:volume() < 0)
local volume = m:volume()
local log = m:repair()
assert(log.flipped_faces == m:nfaces(), "every face flipped")
assert(m:check().outward)
t.near(m:volume(), -volume, 1e-6 * -volume)

print("mesh_real_spec: ok")
