-- mesh_spec: the bonelab.mesh object from Lua: construction, queries, changes, checks and misuse.
local t = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local checkerr, near = t.checkerr, t.near
local bonelab = require "bonelab"
local mesh = bonelab.mesh

-- the module table is the methods table, so both call styles are one function
local b = mesh.box(1, 2, 3)
assert(b.area == mesh.area)
assert(#b == 8 and b:nvertices() == 8 and b:nfaces() == 12)
near(b:area(), 22)
near(b:volume(), 6)
assert(tostring(b) == "mesh: 8 vertices, 12 faces, 1.0 x 2.0 x 3.0 mm", tostring(b))
local lo, hi = b:bbox()
near(hi[3] - lo[3], 3)
local c = b:centroid()
near(c[1], 0); near(c[2], 0); near(c[3], 0)
local emin, emean, emax = b:edge_lengths()
near(emin, 1); near(emax, math.sqrt(13))
assert(emean > emin and emean < emax)
local x, y, z = b:vertex(8)
assert(x == 0.5 and y == 1 and z == 1.5)
assert(#b:vertices() == 8 and #b:faces() == 12 and #b:normals() == 8)
local f = b:faces()[1]
assert(math.type(f[1]) == "integer" and f[1] >= 1 and f[1] <= 8)

-- check report of a closed primitive
local r = mesh.icosphere(5, 2):check()
assert(r.closed and r.oriented and r.outward and r.components == 1 and r.boundary_loops == 0)
assert(r.nonmanifold_edges == 0 and r.nonmanifold_vertices == 0 and r.degenerate_faces == 0)
assert(r.duplicate_vertices == 0 and r.nonfinite == 0 and r.vertices == 162 and r.faces == 320)
assert(mesh.cylinder(2, 5, 12):check().closed)

-- changes return the mesh, so they chain; copies are independent
local m = mesh.box(2):translate(1, 2, 3)
near(m:centroid()[1], 1)
local m2 = m:copy():translate({-1, -2, -3})
near(m:centroid()[1], 1); near(m2:centroid()[1], 0)
m2:scale(2); near(m2:volume(), 64)
m2:scale(1, 2, 0.5); near(m2:volume(), 64)
m2:rotate("z", 90); near(m2:volume(), 64)
local rl, rh = m2:rotate({0, 0, 1}, -90):bbox()
near(rh[1] - rl[1], 4); near(rh[2] - rl[2], 8)
m2:mirror("x")
assert(m2:volume() > 0 and m2:check().oriented, "mirror keeps normals outward")
m2:transform({{1, 0, 0, 10}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}})
near(m2:centroid()[1], 10)
m2:transform({1, 0, 0, -10, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1})
near(m2:centroid()[1], 0)
m2:set_vertex(1, 7, 8, 9)
assert(select(3, m2:vertex(1)) == 9)
local vs = m2:vertices(); vs[1] = {0, 0, 0}
m2:set_vertices(vs)
assert(m2:vertex(1) == 0)

-- mesh.from and repair
local sq = mesh.from({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{1, 2, 3}, {4, 5, 6}})
assert(sq:check().duplicate_vertices == 2 and sq:check().components == 2)
local log, summary = sq:repair()
assert(log.welded_vertices == 2 and #sq == 4, summary)
assert(summary:find("welded 2 vertices", 1, true))
assert(sq:check().components == 1 and sq:check().boundary_loops == 1)

-- fields
local s = mesh.icosphere(1, 0)
local vals = {}
for i = 1, #s do vals[i] = i / 10 end
s:set_field("deviation", vals)
assert(s:field("deviation")[12] == 1.2 and s:fields()[1] == "deviation")
t.checkfail("no field 'labels'", s:field("labels"))

-- fields are written to PLY (scalar + colours) and VTP (point data)
local dir = t.tmpdir()
assert(s:save(dir .. "/s.ply", {field = "deviation", colormap = "sequential", range = {0, 2}}))
assert(s:save(dir .. "/s.vtp", {field = "deviation", binary = false}))
local vtp = assert(io.open(dir .. "/s.vtp")):read("a")
assert(vtp:find('Name="deviation"', 1, true) and vtp:find("1.2", 1, true))
assert(#assert(mesh.load(dir .. "/s.ply")) == #s)
checkerr("option 'colormap': invalid value 'rainbow'", s.save, s, dir .. "/s.ply", {colormap = "rainbow"})
checkerr("the mesh has no field 'labels'", s.save, s, dir .. "/s.ply", {field = "labels"})
checkerr("option 'range': min must be below max", s.save, s, dir .. "/s.ply", {field = "deviation", range = {1, 0}})
-- an item of the range was checked as argument #-1, its place on the stack
checkerr("bad argument #2 to 'save' (option 'range': item 1 is not a finite number)",
         function() return s:save(dir .. "/s.ply", {field = "deviation", range = {"low", 1}}) end)
checkerr("bad argument #2 to 'save' (option 'range': {min, max} expected)",
         function() return s:save(dir .. "/s.ply", {field = "deviation", range = 1}) end)
os.execute("rm -rf '" .. dir .. "'")

-- label sets: integers per vertex with names of their values, kept by copy, dropped by a repair
local lb = mesh.box(1)
local regions = {1, 1, 1, 1, 2, 2, 2, 7}
assert(lb:set_labels("regions", regions, {[1] = "head", [2] = "neck"}) == lb)
regions[1] = 5 -- the mesh has its own copy
local values, names = lb:labels("regions")
assert(values[1] == 1 and values[8] == 7 and #values == 8 and math.type(values[1]) == "integer")
assert(names[1] == "head" and names[2] == "neck" and names[7] == nil)
assert(lb:set_labels("side", {0, 0, 0, 0, 1, 1, 1, 1}):label_sets()[2] == "side")
assert(next(select(2, lb:labels("side"))) == nil, "a set without names has an empty names table")
assert(#lb:fields() == 0, "label sets are not fields")
local lc = lb:copy()
assert(lc:labels("regions")[8] == 7 and select(2, lc:labels("regions"))[2] == "neck" and #lc:label_sets() == 2)
lb:set_labels("regions", {3, 3, 3, 3, 3, 3, 3, 3}) -- replaces, names and all
assert(lb:labels("regions")[1] == 3 and next(select(2, lb:labels("regions"))) == nil and #lb:label_sets() == 2)
assert(lc:labels("regions")[1] == 1, "the copy is independent")
lb:translate(1, 0, 0)
assert(lb:labels("side")[5] == 1, "moving vertices keeps the labels")
lc:repair({orient = false})
assert(#lc:label_sets() == 0, "a repair may renumber vertices: it drops the label sets")
t.checkfail("the mesh has no label set 'regions'", lc:labels("regions"))
checkerr("8 labels expected (one per vertex), got 2", lb.set_labels, lb, "r", {1, 2})
checkerr("bad argument #3 to 'bonelab.mesh.set_labels' (table expected, got number)", lb.set_labels, lb, "r", 1)
checkerr("label 8 is not an integer (1.5)", lb.set_labels, lb, "r", {1, 1, 1, 1, 1, 1, 1, 1.5})
checkerr("label 2 is not an integer (nan)", lb.set_labels, lb, "r", {1, 0 / 0, 1, 1, 1, 1, 1, 1})
checkerr("label 1 is not an integer (string)", lb.set_labels, lb, "r", {"1", 1, 1, 1, 1, 1, 1, 1})
checkerr("label 3 (4294967296) is outside -2147483648..2147483647", lb.set_labels, lb, "r",
         {1, 1, 2 ^ 32 // 1, 1, 1, 1, 1, 1})
checkerr("label set name must be a non-empty string", lb.set_labels, lb, "", {1, 1, 1, 1, 1, 1, 1, 1})
checkerr("label set name 'my regions' is not one word", lb.set_labels, lb, "my regions", {1, 1, 1, 1, 1, 1, 1, 1})
checkerr("names: key 'head' is not an integer label", lb.set_labels, lb, "r", {1, 1, 1, 1, 1, 1, 1, 1}, {head = 1})
checkerr("names: the name of label 1 must be a string, got number", lb.set_labels, lb, "r",
         {1, 1, 1, 1, 1, 1, 1, 1}, {[1] = 3})
checkerr("names: the name of label 2 must not be empty", lb.set_labels, lb, "r", {1, 1, 1, 1, 1, 1, 1, 1}, {[2] = ""})
checkerr("label set 'r': the name 'a' is given to labels 1 and 2", lb.set_labels, lb, "r",
         {1, 1, 1, 1, 1, 1, 1, 1}, {[1] = "a", [2] = "a"})
assert(#lb:label_sets() == 2, "a failed set_labels adds nothing")

-- misuse raises, naming the argument
checkerr("bonelab.mesh expected, got nil", mesh.area, nil)
checkerr("vertex 9 out of range 1..8", b.vertex, b, 9)
checkerr("finite number expected", b.set_vertex, b, 1, 0 / 0, 0, 0)
checkerr("4x4 matrix expected", b.transform, b, {1, 2, 3})
checkerr("last row must be 0 0 0 1", b.transform, b, {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 1, 1}})
-- matrices are read by one helper, also align.icp's option 'init'
checkerr("bad argument #1 to 'transform' (4x4 matrix expected (4 rows of 4, or 16 numbers), got number)",
         function() return b:transform(5) end)
checkerr("bad argument #1 to 'transform' (row 2: 4 numbers expected)",
         function() return b:transform({{1, 0, 0, 0}, {0, 1, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}) end)
checkerr("bad argument #1 to 'transform' (entry (1, 4) is not a finite number)",
         function() return b:transform({1, 0, 0, 0 / 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}) end)
checkerr("invalid option 'w'", b.mirror, b, "w")
checkerr("axis must not be zero", b.rotate, b, {0, 0, 0}, 10)
checkerr("scale factors must not be zero", b.scale, b, 0)
checkerr("8 vertices expected, got 2", b.set_vertices, b, {{0, 0, 0}, {1, 1, 1}})
checkerr("vertex 2: item 3 is not a finite number", b.set_vertices, b,
         {{0, 0, 0}, {1, 1, 0 / 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}})
near(b:volume(), 6) -- the failed set_vertices changed nothing
checkerr("face 1: vertex index 4 out of range 1..3", mesh.from, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{1, 2, 4}})
checkerr("face 1: vertex index 1.5 out of range", mesh.from, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{1, 2, 1.5}})
checkerr("vertex 1: item 2 is not a finite number", mesh.from, {{0, 1 / 0, 0}}, {})
checkerr("bad argument #2 to 'bonelab.mesh.from' (face 1: item 3 is not a finite number)", mesh.from,
         {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{1, 2}})
checkerr("bad argument #1 to 'set_vertices' (vertex 1: table of 3 numbers expected, got number)",
         function() return b:set_vertices({1, 2, 3, 4, 5, 6, 7, 8}) end)
-- points given as tables are read by one helper, which names them
checkerr("bad argument #1 to 'translate' (point: item 3 is not a finite number)",
         function() return b:translate({1, 2}) end)
checkerr("bad argument #1 to 'scale' (point: item 1 is not a finite number)", function() return b:scale({"x", 1, 1}) end)
checkerr("bad argument #1 to 'rotate' (axis: item 2 is not a finite number)",
         function() return b:rotate({1, 0 / 0, 0}, 5) end)
checkerr("bad argument #3 to 'rotate' (centre: table of 3 numbers expected, got number)",
         function() return b:rotate("x", 5, 1) end)
checkerr("level must be in 0..9", mesh.icosphere, 1, 12)
checkerr("radius must be positive", mesh.cylinder, -1, 2)
checkerr("unknown option 'welding'", b.repair, b, {welding = true})
checkerr("option 'weld': boolean expected, got string", b.repair, b, {weld = "yes"})
-- a non-finite number option names its value, not its type ("got number")
checkerr("option 'tolerance': finite number expected, got inf", b.repair, b, {tolerance = math.huge})
checkerr("12 values expected (one per vertex), got 1", s.set_field, s, "x", {1})
checkerr("bad argument #2 to 'set_field' (value 2 is not a number)",
         function() return s:set_field("x", {1, {}, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}) end)
checkerr("invalid value 'inch'", mesh.load, "x.stl", {units = "inch"})

-- close: idempotent, and use after close is an error
local closed = mesh.box(1)
closed:close(); closed:close()
assert(tostring(closed) == "mesh (closed)")
checkerr("attempt to use a closed mesh", closed.area, closed)
do local scoped <close> = mesh.box(1) end

print("mesh_spec: ok")
