-- mesh_io_spec: mesh.load and m:save from Lua: every format both ways, units, fields to PLY and VTP, and the
-- outside-world failures (nil, message) with their exact wording.
local t = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local checkerr, checkfail, near = t.checkerr, t.checkfail, t.near
local bonelab = require "bonelab"
local mesh = bonelab.mesh

local dir = t.tmpdir()
local function at(name) return dir .. "/" .. name end
local function write(name, bytes)
  local f = assert(io.open(at(name), "wb"))
  f:write(bytes)
  f:close()
  return at(name)
end
local function read(path)
  local f = assert(io.open(path, "rb"))
  local s = f:read("a")
  f:close()
  return s
end

-- round trips: same counts, same corners to float precision (OpenMesh's readers hand over floats)
local sphere = mesh.icosphere(10, 2)
for _, case in ipairs {
  {"a.stl"}, {"b.stl", {binary = false}}, {"a.ply"}, {"b.ply", {binary = false}}, {"a.obj"}, {"a.off"},
} do
  local name, opts = case[1], case[2]
  assert(sphere:save(at(name), opts) == true)
  local back = assert(mesh.load(at(name)))
  assert(back:nvertices() == sphere:nvertices() and back:nfaces() == sphere:nfaces(), name)
  local fa, fb = sphere:faces(), back:faces()
  for i = 1, #fa, 97 do
    for k = 1, 3 do
      local p, q = { sphere:vertex(fa[i][k]) }, { back:vertex(fb[i][k]) }
      for c = 1, 3 do near(p[c], q[c], 1e-5) end
    end
  end
end

-- .blm, bonelab's own format (the meshes of every results folder): exact, the same bytes as the
-- experiment's cache writes, and readable by mesh.load
local core = require "bonelab.experiment_core"
local odd = mesh.icosphere(1.2345678901234567, 2):translate(1 / 3, -0.0, 1e-300)
assert(odd:save(at("exact.blm")))
local exact = assert(mesh.load(at("exact.blm")))
assert(core.hash_mesh(exact) == core.hash_mesh(odd) and bonelab.model.hash(exact) == core.hash_mesh(odd))
for i = 1, #odd, 17 do
  local p, q = {odd:vertex(i)}, {exact:vertex(i)}
  assert(p[1] == q[1] and p[2] == q[2] and p[3] == q[3])
end
assert(core.save_mesh(at("cache.blm"), odd))
assert(read(at("cache.blm")) == read(at("exact.blm")))
assert(core.hash_mesh(assert(core.load_mesh(at("exact.blm")))) == core.hash_mesh(odd))
checkfail("': not a bonelab cache mesh (it does not start with 'BLMESH1')", mesh.load(write("junk.blm", "junk")))
checkfail("': truncated bonelab cache mesh (", mesh.load(write("cut.blm", read(at("exact.blm")):sub(1, 100))))

-- units: a file in metres comes back in millimetres
assert(sphere:save(at("metres.stl")))
local mm = assert(mesh.load(at("metres.stl"), { units = "m" }))
local lo, hi = mm:bbox()
near(hi[1] - lo[1], 20000, 1e-2)
local cm = assert(mesh.load(at("metres.stl"), { units = "cm" }))
lo, hi = cm:bbox()
near(hi[1] - lo[1], 200, 1e-4)

-- fields: PLY gets a scalar property and colours, VTP a named point-data array
local values = {}
for i = 1, #sphere do values[i] = (i % 7) - 3 end
sphere:set_field("deviation", values)
assert(sphere:save(at("dev.ply"), { field = "deviation", binary = false }))
local ply = read(at("dev.ply"))
assert(ply:find("property float deviation", 1, true))
assert(ply:find("property uchar red", 1, true))
assert(sphere:save(at("dev.vtp"), { field = "deviation" }))
local vtp = read(at("dev.vtp"))
assert(vtp:find('<PointData Scalars="deviation">', 1, true))
assert(vtp:find('Name="deviation"', 1, true))
assert(vtp:find('NumberOfPoints="' .. #sphere .. '"', 1, true))

-- label sets: PLY gets int properties, the names in a header comment and, on request, colours; mesh.load
-- reads them back; VTP gets Int32 point-data arrays, the one shown being the active scalars
local lm = mesh.icosphere(10, 1)
local regions, side = {}, {}
for i = 1, #lm do regions[i], side[i] = i % 3, i % 2 end
lm:set_labels("regions", regions, {[0] = "shaft", [1] = "head", [2] = "left neck"})
lm:set_labels("side", side)
for _, case in ipairs {{"labels.ply", {labels = "regions", colors = true}}, {"labels-text.ply", {binary = false}}} do
  assert(lm:save(at(case[1]), case[2]))
  local text = read(at(case[1]))
  assert(text:find("comment bonelab labels regions 0 shaft 1 head 2 left%20neck\n", 1, true), case[1])
  assert(text:find("property int regions\nproperty int side\n", 1, true), case[1])
  assert((text:find("property uchar red", 1, true) ~= nil) == (case[2].colors == true), case[1])
  local back = assert(mesh.load(at(case[1])))
  local sets = back:label_sets()
  assert(#sets == 2 and sets[1] == "regions" and sets[2] == "side", case[1])
  local v, names = back:labels("regions")
  for i = 1, #lm do assert(v[i] == regions[i] and back:labels("side")[i] == side[i]) end
  assert(names[0] == "shaft" and names[1] == "head" and names[2] == "left neck", case[1])
  assert(next(select(2, back:labels("side"))) == nil)
end
assert(lm:save(at("labels.vtp"), {labels = "side", binary = false}))
vtp = read(at("labels.vtp"))
assert(vtp:find('<PointData Scalars="side">', 1, true))
assert(vtp:find('<DataArray type="Int32" Name="regions" format="ascii">\n1 2 0 1 2 0', 1, true))
assert(vtp:find('<DataArray type="Int32" Name="side" format="ascii">\n1 0 1 0', 1, true))
assert(lm:save(at("first.vtp")))
assert(read(at("first.vtp")):find('<PointData Scalars="regions">', 1, true), "the first set is shown by default")
checkerr("option 'labels': the mesh has no label set 'nothing'", lm.save, lm, at("x.ply"), {labels = "nothing"})
checkerr("option 'colors' needs option 'labels'", lm.save, lm, at("x.ply"), {colors = true})
checkerr("option 'labels': string expected, got number", lm.save, lm, at("x.ply"), {labels = 1})
checkfail("': labels can only be saved to PLY or VTP, not obj", lm:save(at("x.obj"), {labels = "side"}))
lm:set_field("deviation", regions)
checkerr("options 'field' and 'labels' exclude each other", lm.save, lm, at("x.ply"),
         {field = "deviation", labels = "side"})
local red = mesh.box(1):set_labels("red", {1, 1, 1, 1, 1, 1, 1, 1})
checkfail("': label set 'red' cannot be a PLY vertex property", red:save(at("red.ply")))
-- another program's integer vertex property is a label set too
local foreign = assert(mesh.load(write("foreign.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" ..
  "property float x\nproperty float y\nproperty float z\nproperty uchar segment\nelement face 1\n" ..
  "property list uchar int vertex_indices\nend_header\n0 0 0 4\n1 0 0 4\n0 1 0 9\n3 0 1 2\n")))
assert(foreign:label_sets()[1] == "segment" and foreign:labels("segment")[3] == 9)
checkfail("': PLY comment 'bonelab labels segment 4' is not understood",
          mesh.load(write("comment.ply", "ply\nformat ascii 1.0\ncomment bonelab labels segment 4\n" ..
  "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar segment\n" ..
  "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 4\n1 0 0 4\n0 1 0 9\n3 0 1 2\n")))

-- the outside world: nil, message
checkfail("cannot load mesh '" .. at("none.stl") .. "': no such file", mesh.load(at("none.stl")))
checkfail("cannot load mesh '" .. dir .. "': is a directory", mesh.load(dir))
checkfail("': unknown extension '.xyz' (known: stl, ply, obj, off)", mesh.load(write("m.xyz", "x")))
checkfail("': empty file", mesh.load(write("empty.off", "")))
local header = ("\0"):rep(80) .. string.pack("<I4", 12)
checkfail("': truncated binary STL (684 bytes expected, 300 found)",
          mesh.load(write("cut.stl", header .. ("\1"):rep(300 - 84))))
local solid = "solid binary" .. ("\0"):rep(68) .. string.pack("<I4", 1)
local tri = string.pack("<ffffffffffff", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0) .. "\0\0"
local m = assert(mesh.load(write("solid.stl", solid .. tri)))
assert(m:nfaces() == 1 and m:nvertices() == 3)
checkfail("': not a PLY file (it does not start with 'ply')", mesh.load(write("junk.ply", "\1\2\3 garbage")))
checkfail("': face 1 refers to vertex 9, but there are 3 vertices",
          mesh.load(write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")))
checkfail("': vertex 2 has a non-finite coordinate (nan)",
          mesh.load(write("nan.stl", header:sub(1, 80) .. string.pack("<I4", 1) ..
                          string.pack("<ffffffffffff", 0, 0, 1, 0, 0, 0, 0 / 0, 0, 0, 0, 1, 0) .. "\0\0")))
checkfail("': no faces", mesh.load(write("nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n")))
checkfail("': OFF header declares 2000000000 vertices, more than",
          mesh.load(write("huge.off", "OFF\n2000000000 1 0\n0 0 0\n")))
checkfail("cannot save mesh '/nonexistent-dir/m.stl': no such file or directory",
          sphere:save("/nonexistent-dir/m.stl"))

-- a failed save leaves an existing file as it was
write("keep.off", "precious")
checkfail("cannot save mesh", sphere:save(at("keep.off"), { field = "deviation" }))
assert(read(at("keep.off")) == "precious")

-- a destination that is not a regular file (a FIFO here, a device such as /dev/null alike) is refused, not
-- replaced by the rename
assert(os.execute("mkfifo '" .. at("fifo.stl") .. "'"))
checkfail("cannot save mesh '" .. at("fifo.stl") .. "': not a regular file", sphere:save(at("fifo.stl")))
assert(os.execute("test -p '" .. at("fifo.stl") .. "'"), "the FIFO is still there")
checkfail("cannot save mesh '" .. dir .. ".stl': is a directory", (function()
  assert(os.execute("mkdir -p '" .. dir .. ".stl'"))
  return sphere:save(dir .. ".stl")
end)())

-- misuse raises
checkerr("(string expected, got nil)", mesh.load, nil)
checkerr("units", mesh.load, at("a.stl"), { units = "furlong" })

os.execute("rm -rf '" .. dir .. "'")
print("mesh_io_spec: ok")
