-- geodesic_spec: geodesic.distance against great circles on a sphere, several sources, limits, another
-- component, and the errors.
local h = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local bonelab = require "bonelab"
local geodesic, mesh = bonelab.geodesic, bonelab.mesh

-- The largest error from vertex s against the great-circle distance, as a fraction of the half circumference.
local function sphere_error(m, s, d, r)
  local px, py, pz = m:vertex(s)
  local worst = 0
  for v = 1, #m do
    local x, y, z = m:vertex(v)
    local c = math.max(-1, math.min(1, (px * x + py * y + pz * z) / (r * r)))
    worst = math.max(worst, math.abs(d[v] - r * math.acos(c)) / (math.pi * r))
  end
  return worst
end

local m = mesh.icosphere(30, 5) -- 10242 vertices
local fmm = geodesic.distance(m, 1)
local dij = geodesic.distance(m, 1, {method = "dijkstra"})
assert(#fmm == #m and fmm[1] == 0 and dij[1] == 0)
local heat = geodesic.distance(m, 1, {method = "heat"})
local eh = sphere_error(m, 1, heat, 30)
assert(eh < 0.01, string.format("heat %.3f%%", 100 * eh))
local ef, ed = sphere_error(m, 1, fmm, 30), sphere_error(m, 1, dij, 30)
io.stderr:write(string.format("sphere 10242 vertices: fmm %.3f%%, dijkstra %.3f%% of the half circumference\n",
                              100 * ef, 100 * ed))
assert(ef < 0.01 and ed > 3 * ef)
assert(#geodesic.distance(m, {1}) == #m)

-- several sources: the nearest; a limit leaves far vertices at math.huge
local both = geodesic.distance(m, {1, 2})
local two = geodesic.distance(m, 2)
for v = 1, #m, 97 do h.near(both[v], math.min(fmm[v], two[v]), 0.05 * 30) end
local near = geodesic.distance(m, 1, {limit = 10})
local reached = 0
for v = 1, #m do
  assert(near[v] == math.huge or near[v] <= 10)
  if near[v] < math.huge then reached = reached + 1 end
end
assert(reached > 100 and reached < #m / 4)

-- another component is unreached
local a, b = mesh.icosphere(1, 1), mesh.icosphere(1, 1)
local V, F = a:vertices(), a:faces()
for _, p in ipairs(b:vertices()) do V[#V + 1] = {p[1] + 5, p[2], p[3]} end
for _, f in ipairs(b:faces()) do F[#F + 1] = {f[1] + #a, f[2] + #a, f[3] + #a} end
local d = geodesic.distance(mesh.from(V, F), 1)
assert(d[#a] < math.huge and d[#a + 1] == math.huge)

h.checkerr("source vertex 10243 out of range 1..10242", geodesic.distance, m, 10243)
h.checkerr("source vertex 0 out of range 1..10242", geodesic.distance, m, {1, 0})
h.checkerr("source vertex: an empty list", geodesic.distance, m, {})
h.checkerr("source vertex 2: integer expected, got string", geodesic.distance, m, {1, "x"})
h.checkerr("source vertex: integer or list of integers expected, got number", geodesic.distance, m, 1.5)
h.checkerr("option 'method': invalid value 'exact'", geodesic.distance, m, 1, {method = "exact"})
h.checkerr("the heat method takes no slowness nor labels", bonelab.segmentation.watershed, m, {a = 1, b = 2},
           {method = "heat"})
h.checkerr("option 'limit' must not be negative", geodesic.distance, m, 1, {limit = -1})
h.checkerr("unknown option", geodesic.distance, m, 1, {methd = "fmm"})
h.checkerr("geodesic distances need a mesh with faces", geodesic.distance, mesh.from({{0, 0, 0}}, {}), 1)
print("geodesic_spec: ok")
