-- help_spec: what help() and help(x) print, for the program's document, for a module document made for
-- the test (so it does not depend on the documents being written), and for the mesh when it is there.
local help = require "bonelab.help"

local function has(text, s)
  assert(text:find(s, 1, true), "expected '" .. s .. "' in:\n" .. text)
end

-- A module with a function, a method and objects whose metatable is named "bonelab.fake", as bound
-- types are; and its document, in the list of documents.
local fake = {}
function fake.make() return setmetatable({}, debug.getregistry()["bonelab.fake"]) end
function fake.size() return 3 end
debug.getregistry()["bonelab.fake"] = {__name = "bonelab.fake", __index = fake}
require("bonelab").fake = fake
package.loaded["bonelab.doc.fake"] = {
  name = "fake", summary = "a module made by the test",
  text = [[The first paragraph
goes on here.

  verbatim line
    indented more

The last paragraph.]],
  entries = {
    {name = "fake.make", usage = "fake.make() -> f", text = [[Makes one.]]},
    {name = "f:size", usage = "f:size() -> n", text = [[How big it is.]]},
    {name = "f.width", usage = "f.width, f.height -> number", text = [[Also f.depth; not g.other.]]},
    {name = "g.alone", usage = "g.alone", text = [[A field of an object with no methods: not f's.]]},
  },
}
table.insert(require "bonelab.doc", "fake")

-- help(): the modules with their summaries
local index = help.text()
has(index, "fake         a module made by the test")
has(index, "help         this help")
has(index, 'help("program")')

-- a module, by value and by name
local t = help.text(fake)
assert(t:match("^fake: a module made by the test\n"), t)
has(t, "  The first paragraph\n  goes on here.\n\n    verbatim line\n      indented more\n\n  The last paragraph.")
has(t, "  fake.make() -> f\n  f:size() -> n\n")
assert(help.text("fake") == t)

-- a function, a method, an object and the method through the object
assert(help.text(fake.make) == "fake.make() -> f\n\n  Makes one.\n", help.text(fake.make))
local f = fake.make()
assert(help.text(f) == t, "an object documents its module")
assert(help.text(f.size):match("^f:size%(%) %-> n\n"), help.text(f.size))
for _, name in ipairs {"f:size", "fake.size", "fake:size"} do
  assert(help.text(name) == help.text(fake.size), name)
end

-- the program, help itself, and what has no documentation
local p = help.text("program")
has(p, "program: the program")
has(p, "OPTIONS\n  -e stat")
has(p, "THE REPL")
has(p, "EXIT STATUS")
assert(help.text(help):match("^help%(%[x%]%)\n"), help.text(help))
assert(help.text(help.text):match("^help.text%(%[x%]%) %-> string"))
assert(help.text(nil) == "no documentation for nil\n")
assert(help.text("nothing.here") == "no documentation for 'nothing.here'\n")
has(help.text(string.format), "no documentation for string.format")
has(help.text(io.stdout), "no documentation for file (")

-- help(x) writes help.text(x)
local path = os.tmpname()
local out = io.output()
io.output(path)
help(fake.make)
help()
io.output():close()
io.output(out)
local file = assert(io.open(path))
assert(file:read("a") == help.text(fake.make) .. help.text())
file:close()
os.remove(path)

-- what the document says an object has, for Tab completion: methods, module functions, fields
local function names(set)
  local list = {}
  for k, v in pairs(set) do
    assert(v == true)
    list[#list + 1] = k
  end
  table.sort(list)
  return table.concat(list, " ")
end
local members = help.members(f)
assert(names(members.methods) == "size", names(members.methods))
assert(names(members.functions) == "make", names(members.functions))
assert(names(members.fields) == "depth height width", names(members.fields))
assert(help.members({}) == nil and help.members(nil) == nil and help.members(42) == nil)
assert(help.members(io.stdout) == nil, "a named type without a document")
assert(help.members(fake) == nil, "a module table is no object of its module")

-- the usage of bonelab -h
local usage = help.usage("bonelab")
assert(usage:match("^usage: bonelab %[options%] %[script %[args%]%]\n"), usage)
has(usage, "  -e stat      run the Lua statement stat\n")

-- paragraphs: blank lines separate, further indentation is verbatim, the common indentation goes
local ps = help.paragraphs("  a\n  b\n\n    c\n      d\n\n\n  e")
assert(#ps == 3)
assert(not ps[1].verbatim and ps[1].lines[1] == "a" and ps[1].lines[2] == "b")
assert(ps[2].verbatim and ps[2].lines[1] == "c" and ps[2].lines[2] == "  d")
assert(not ps[3].verbatim and ps[3].lines[1] == "e")

-- the mesh, when its binding and document are there
if mesh and mesh.box and package.searchpath then
  local ok = pcall(require, "bonelab.doc.mesh")
  if ok then
    local m = mesh.box(1, 2, 3)
    assert(help.text(m):match("^mesh: "), help.text(m))
    assert(help.text(m.area):match("^m:area%(%)"), help.text(m.area))
    assert(help.text(mesh.load):match("^mesh.load%("), help.text(mesh.load))
    assert(help.text("mesh.load") == help.text(mesh.load))
    assert(help.text("mesh.area") == help.text(m.area))
    local mm = help.members(m)
    assert(mm.methods.area and mm.functions.box and mm.functions.load and not mm.methods.box, "mesh members")
  end
end
print("help: all checks passed")
