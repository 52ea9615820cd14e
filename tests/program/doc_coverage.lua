-- doc_coverage: every function of every bonelab module has an entry in lua/bonelab/doc/, and every entry
-- names a function that exists. It reports the names, so a new function is documented, and a renamed one
-- is not left behind. (It fails while a module is being written ahead of its document.)
local help = require "bonelab.help"
local modules = require "bonelab"

-- The value an entry names, as help finds it: "mesh.load" from the module table, "m:area" from the
-- module table or the __index of the metatable "bonelab.<module>".
local function resolve(doc, name)
  local method = name:match("^[%w_]+:([%w_]+)$")
  if method then
    local module = rawget(modules, doc.name)
    local mt = debug.getregistry()["bonelab." .. doc.name]
    local index = type(mt) == "table" and rawget(mt, "__index")
    return type(module) == "table" and rawget(module, method)
        or type(index) == "table" and rawget(index, method) or nil
  end
  local v = modules
  for part in name:gmatch("[^.]+") do
    v = type(v) == "table" and rawget(v, part) or nil
  end
  return v
end

-- Whether an entry's name can be checked: a path from the module ("mesh.load", "hausdorff"), or a method
-- of a type whose metatable has an __index table. Fields and methods of other objects ("r.max", a method
-- behind an __index function) can be documented, but nothing can look them up without an object.
local function checkable(doc, name)
  if name:match("^[%w_]+:") then
    local mt = debug.getregistry()["bonelab." .. doc.name]
    return type(mt) == "table" and type(rawget(mt, "__index")) == "table"
  end
  return name == doc.name or name:sub(1, #doc.name + 1) == doc.name .. "."
end

local documented, stale = {}, {}
for _, doc in ipairs(help.documents()) do
  for _, e in ipairs(doc.entries or {}) do
    local v = resolve(doc, e.name)
    if v ~= nil then documented[v] = true
    elseif checkable(doc, e.name) then stale[#stale + 1] = doc.name .. ": " .. e.name end
  end
end

local function callable(v)
  local mt = debug.getmetatable(v)
  return type(v) == "function" or (mt and rawget(mt, "__call") ~= nil)
end

-- Every function reachable from the module (its fields, nested tables, its objects' methods), by name.
local missing, seen = {}, {}
local function walk(name, v, depth)
  if seen[v] then return end
  seen[v] = true
  if callable(v) and not documented[v] then missing[#missing + 1] = name end
  if type(v) ~= "table" or depth > 3 then return end
  for k, field in pairs(v) do
    if type(k) == "string" and not k:match("^__") and (type(field) == "table" or callable(field)) then
      walk(name .. "." .. k, field, depth + 1)
    end
  end
end

for name, module in pairs(modules) do
  walk(name, module, 1)
  local mt = debug.getregistry()["bonelab." .. name]
  local index = type(mt) == "table" and rawget(mt, "__index")
  if type(index) == "table" then
    for k, f in pairs(index) do
      if type(k) == "string" and callable(f) and not documented[f] and not seen[f] then
        seen[f] = true
        missing[#missing + 1] = "m:" .. k .. " (" .. name .. ")"
      end
    end
  end
end

-- Every document file of the source tree (arg[1]: lua/bonelab/doc) is in the list of doc/init.lua: the
-- embedded library cannot be listed, so a file left out of it would silently vanish from help and man.
local unlisted = {}
if arg[1] then
  local listed = {init = true}
  for _, name in ipairs(require "bonelab.doc") do listed[name] = true end
  local files = assert(io.popen("ls '" .. arg[1] .. "'"))
  for file in files:lines() do
    local name = file:match("^(.*)%.lua$")
    if name and not listed[name] then unlisted[#unlisted + 1] = file end
  end
  files:close()
end

table.sort(missing)
table.sort(stale)
if #missing > 0 then print("undocumented (add an entry to lua/bonelab/doc/<module>.lua):\n  " .. table.concat(missing, "\n  ")) end
if #stale > 0 then print("documented but not found:\n  " .. table.concat(stale, "\n  ")) end
if #unlisted > 0 then print("not listed in lua/bonelab/doc/init.lua:\n  " .. table.concat(unlisted, "\n  ")) end
if #missing > 0 or #stale > 0 or #unlisted > 0 then os.exit(1) end
print("every function of every module is documented")
