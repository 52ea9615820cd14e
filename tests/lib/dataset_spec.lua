-- dataset_spec: datasets in memory, saved to a folder and loaded back; a folder of plain scans.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local bonelab = require "bonelab"
local synth, dataset = bonelab.synth, bonelab.dataset

local ds = synth.population("chicken-metatarsus", {n = 3, seed = 2, vertices = 5000, pose = true})
assert(#ds == 3 and tostring(ds) == "dataset: 3 samples")
local dir = helper.tmpdir()
assert(ds:save(dir))
-- a folder that cannot be made: nil and a message naming it, nothing raised
helper.checkfail("cannot save dataset to '/proc/bonelab-no/x': cannot make folder '/proc/bonelab-no': no such file or directory",
                 ds:save("/proc/bonelab-no/x"))
-- a folder that is missing or is a file: nil and a message that says so
helper.checkfail("cannot load dataset '" .. dir .. "/none': no such file or directory", dataset.load(dir .. "/none"))
helper.checkfail("cannot load dataset '" .. dir .. "/params.csv': not a folder", dataset.load(dir .. "/params.csv"))
-- a save that fails half-way (a mesh that cannot be written) leaves the folder's tables as they were
local read = helper.read
local before = {params = read(dir .. "/params.csv"), manifest = read(dir .. "/manifest.csv")}
local broken = dataset.new({ds.samples[1], {name = "missing/folder", mesh = ds[2].mesh, params = {length = 1}}})
helper.checkfail("cannot save mesh '" .. dir .. "/missing/folder.stl': no such file or directory", broken:save(dir))
assert(read(dir .. "/params.csv") == before.params, "params.csv is as it was")
assert(read(dir .. "/manifest.csv") == before.manifest, "manifest.csv is as it was")
local back = assert(dataset.load(dir))
assert(#back == 3)
for i = 1, 3 do
  assert(back[i].name == ds[i].name)
  assert(back[i].mesh:nvertices() == ds[i].mesh:nvertices())
  assert(back[i].clean:nvertices() == ds[i].clean:nvertices())
  for _, k in ipairs(synth.param_names) do helper.near(back[i].params[k], ds[i].params[k], 1e-12) end
  for r = 1, 4 do for c = 1, 4 do helper.near(back[i].pose[r][c], ds[i].pose[r][c], 1e-15) end end
  -- STL stores single precision
  local x1, y1, z1 = back[i].mesh:vertex(10)
  local x2, y2, z2 = ds[i].mesh:vertex(10)
  helper.near(x1, x2, 1e-4); helper.near(y1, y2, 1e-4); helper.near(z1, z2, 1e-4)
end
assert(#back:column("length") == 3)

-- a folder of scans with a params.csv of the user's own measurements (some missing)
local scans = helper.tmpdir()
assert(ds[1].clean:save(scans .. "/b.stl"))
assert(ds[2].clean:save(scans .. "/a.stl"))
local f = assert(io.open(scans .. "/params.csv", "w"))
f:write("file,length,head_width\n", "a.stl,81.5,14.2\n", "b,79,\n")
f:close()
local user = assert(dataset.load(scans))
assert(#user == 2 and user[1].name == "a" and user[2].name == "b")
assert(user[1].params.length == 81.5 and user[1].params.head_width == 14.2)
assert(user[2].params.length == 79 and user[2].params.head_width == nil)
assert(user[1].clean == nil and user[1].pose == nil)

-- a folder of scans without params.csv
os.remove(scans .. "/params.csv")
local bare = assert(dataset.load(scans))
assert(#bare == 2 and next(bare[1].params) == nil)

-- failures of the outside world: nil and a message
local empty = helper.tmpdir()
helper.checkfail("no scans", dataset.load(empty))
local bad = io.open(empty .. "/params.csv", "w")
bad:write("name,length\n", "x,long\n")
bad:close()
helper.checkfail("column 'length' is not a number ('long')", dataset.load(empty))
-- issue 16: 1e999 was read as inf
bad = io.open(empty .. "/params.csv", "w")
bad:write("name,length,width\n", "x,1e999,2\n")
bad:close()
helper.checkfail(empty .. "/params.csv:2: column 'length' is not a finite number ('1e999')", dataset.load(empty))
helper.checkerr("directory name expected", dataset.load, 42)
-- options are checked before any file is read: a folder without scans returned "no scans" for them
helper.checkerr("bad argument #2 to 'load' (unknown option 'bogus' (known: units))", dataset.load, empty, {bogus = 1})
helper.checkerr("bad argument #2 to 'load' (option 'units': invalid value 'furlong'", dataset.load, empty,
                {units = "furlong"})
helper.checkerr("bad argument #2 to 'load' (table expected, got number)", dataset.load, empty, 5)
helper.checkerr("bad argument #2 to 'load' (unknown option 'bogus'", dataset.load, dir, {bogus = 1})
assert(#assert(dataset.load(dir, {units = "mm"})) == 3)
helper.checkerr("sample 1 needs a name and a mesh", dataset.new, {{name = "x"}})
-- a sample that is not a table, or whose mesh is not a mesh (was an "attempt to index" error, or accepted)
helper.checkerr("bad argument #1 to 'new' (sample 1 is a number, not a table {name =, mesh =})", dataset.new, {5})
helper.checkerr("bad argument #1 to 'new' (sample 1: mesh expected, got number)", dataset.new, {{name = "x", mesh = 5}})
assert(dataset.invalid({{name = "x", mesh = bonelab.mesh.box()}}) == nil)
assert(dataset.invalid(7) == "dataset expected, got number")
-- methods called without their object (ds.save(dir) for ds:save(dir)): were "directory name expected" and
-- "attempt to index a nil value"
helper.checkerr("bad argument #1 to 'save' (bonelab.dataset expected, got string)", ds.save, dir)
helper.checkerr("bad argument #1 to 'column' (bonelab.dataset expected, got string)", ds.column, "length")
print("ok")
