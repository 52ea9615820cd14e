-- synth_spec: synth.long_bone, synth.measure, the scan defects, bonelab.rng and populations.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local synth = require("bonelab").synth

-- a bone: closed, manifold, outward, and it hits its parameters by the definitions of synth.measure
local p = {length = 85, head_width = 15, tail_width = 16, head_angle = 3, body_angle = 4}
local m = synth.long_bone(p, {vertices = 8000, variation = 0.03, seed = 2})
local r = m:check()
assert(r.closed and r.oriented and r.nonmanifold_edges == 0 and r.components == 1)
assert(m:volume() > 0)
local q = synth.measure(m)
helper.near(q.length, 85, 1e-9)
helper.near(q.head_width, 15, 15 * 3e-4)
helper.near(q.tail_width, 16, 16 * 3e-4)
helper.near(q.head_angle, 3, 0.03)
helper.near(q.body_angle, 4, 0.03)
assert(math.abs(m:nvertices() - 8000) <= 80)

-- defaults fill what is not given; the femur style
local d = synth.defaults("femur", 200)
assert(d.length == 200 and d.head_width > d.shaft_width)
local f = synth.long_bone({length = 210}, {style = "femur", vertices = 5000})
helper.near(synth.measure(f).length, 210, 1e-9)

-- bit for bit
local a = synth.long_bone(p, {vertices = 6000, variation = 0.03, seed = 5})
local b = synth.long_bone(p, {vertices = 6000, variation = 0.03, seed = 5})
for i = 1, a:nvertices(), 97 do
  local x1, y1, z1 = a:vertex(i)
  local x2, y2, z2 = b:vertex(i)
  assert(x1 == x2 and y1 == y2 and z1 == z2)
end

-- errors name the parameter
helper.checkerr("unknown parameter 'lenght'", synth.long_bone, {lenght = 80})
helper.checkerr("parameter 'length': number expected, got string", synth.long_bone, {length = "80"})
helper.checkerr("parameter 'head_width' must be a finite number", synth.long_bone, {head_width = 0 / 0})
helper.checkerr("parameter 'tail_height' must be positive (got -3 mm)", synth.long_bone, {tail_height = -3})
helper.checkerr("'head_width' (90 mm) must be at most half the length (80 mm)", synth.long_bone, {head_width = 90})
helper.checkerr("unknown option 'vertex'", synth.long_bone, {}, {vertex = 100})
helper.checkerr("option 'vertices' must be between 500 and 4000000 (got 10)", synth.long_bone, {}, {vertices = 10})
helper.checkerr("option 'style'", synth.long_bone, {}, {style = "humerus"})
helper.checkerr("bonelab.mesh expected", synth.measure, 42)

-- scan defects
local n = m:copy()
synth.noise(n, 0.05, 3)
local x1 = m:vertex(100)
local x2 = n:vertex(100)
assert(x1 ~= x2)
local h = synth.holes(m, {count = 2, radius = 2, seed = 1})
local hr = h:check()
assert(not hr.closed and hr.boundary_loops >= 1)
helper.checkerr("option 'radius' must be positive", synth.holes, m, {radius = -1})
helper.checkerr("noise sigma must not be negative", synth.noise, m, -1)

-- rng: the same seed, the same numbers
local r1, r2 = synth.rng(7), synth.rng(7)
for _ = 1, 10 do assert(r1:normal() == r2:normal()) end
for _ = 1, 100 do
  local k = r1:integer(3, 5)
  assert(k >= 3 and k <= 5)
  local u = r1:uniform(2, 4)
  assert(u >= 2 and u < 4)
end
-- intervals wider than half the integers (b - a overflows): no overflow, values inside
for _ = 1, 20 do
  assert(math.type(r1:integer(math.mininteger, math.maxinteger)) == "integer")
  assert(r1:integer(-1, math.maxinteger) >= -1)
  assert(r1:integer(math.mininteger, 0) <= 0)
end
assert(r1:integer(math.maxinteger, math.maxinteger) == math.maxinteger)
-- arguments that made every draw NaN, infinite or of a negative spread were accepted (as methods, the
-- messages count the arguments after r1)
local finite = "(finite number expected, got "
helper.checkerr("bad argument #1 to 'normal' " .. finite, function() return r1:normal(0 / 0) end)
helper.checkerr("bad argument #1 to 'normal' " .. finite .. "inf)", function() return r1:normal(math.huge) end)
helper.checkerr("bad argument #2 to 'normal' " .. finite, function() return r1:normal(0, 0 / 0) end)
helper.checkerr("bad argument #2 to 'normal' " .. finite .. "inf)", function() return r1:normal(0, math.huge) end)
helper.checkerr("bad argument #2 to 'normal' (standard deviation must not be negative)",
                function() return r1:normal(0, -1) end)
helper.checkerr("bad argument #1 to 'uniform' (empty interval)", function() return r1:uniform(2, 1) end)
helper.checkerr("bad argument #2 to 'uniform' (interval too wide (b - a is not finite))",
                function() return r1:uniform(-1e308, 1e308) end)
assert(r1:normal(5, 0) == 5 and r1:uniform(3, 3) == 3)

-- populations: every preset over several seeds
for _, preset in ipairs {"chicken-metatarsus", "pig-femur"} do
  for seed = 1, 3 do
    local ds = synth.population(preset, {n = 4, seed = seed, vertices = {5000, 7000}})
    assert(#ds == 4)
    for i = 1, #ds do
      local s = ds[i]
      local rep = s.mesh:check()
      assert(rep.closed and rep.oriented and rep.nonmanifold_edges == 0, s.name)
      helper.near(synth.measure(s.clean).length, s.params.length, 1e-9)
      local lo = preset == "pig-femur" and 150 or 55
      local hi = preset == "pig-femur" and 260 or 105
      assert(s.params.length > lo and s.params.length < hi, s.params.length)
      assert(s.mesh:nvertices() >= 4900 and s.mesh:nvertices() <= 7100)
    end
  end
end
local full = synth.population("chicken-metatarsus", {seed = 1, vertices = 5000})
assert(#full == 13 and full[1].name == "chicken-metatarsus-01")
-- widths grow with length
local corr = helper.correlation
assert(corr(full, "length", "head_width") > 0.3)
-- a scan-like population: posed, noisy, holed
local scans = synth.population("pig-femur", {n = 2, seed = 4, vertices = 5000, pose = true, noise = 0.1, holes = 3})
assert(scans[1].pose[1][4] ~= 0)
assert(not scans[1].mesh:check().closed)
assert(scans[1].clean:check().closed)
-- same seed, same population
local again = synth.population("pig-femur", {n = 2, seed = 4, vertices = 5000, pose = true, noise = 0.1, holes = 3})
assert(again[2].params.length == scans[2].params.length and again[2].mesh:nvertices() == scans[2].mesh:nvertices())
helper.checkerr("unknown preset 'cow' (known: chicken-metatarsus, human-femur, pig-femur)", synth.population, "cow")
helper.checkerr("unknown option 'size'", synth.population, "pig-femur", {size = 3})
-- misuse raised library errors ("for iterator", "bad argument #1 to 'integer'"), named the internal
-- long_bone, or was accepted (noise = NaN added no noise, holes = {bogus = 1} was ignored)
helper.checkerr("bad argument #2 to 'population' (options table expected, got number)", synth.population, "pig-femur", 5)
helper.checkerr("bad option 'vertices' to 'population' (integer or {min, max} of integers expected)", synth.population,
                "pig-femur", {vertices = {5000.5, 6000}})
helper.checkerr("bad option 'noise' to 'population' (sigma in mm expected)", synth.population, "pig-femur", {noise = 0 / 0})
helper.checkerr("bad option 'variation' to 'population' (number expected)", synth.population, "pig-femur",
                {variation = "high"})
helper.checkerr("{count =, radius =} expected, got key 'bogus')", synth.population, "pig-femur", {holes = {bogus = 1}})
helper.checkerr("bad option 'n'", synth.population, "pig-femur", {n = 0})
print("ok")
