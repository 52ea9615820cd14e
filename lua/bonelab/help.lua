-- help: bonelab's documentation in the REPL. help() lists the modules; help(x) documents a module, a
-- function, an object or a name. The text is that of lua/bonelab/doc/*.lua, the files scripts/gen-man
-- makes the man page of, so the REPL and the man page cannot tell different stories.
local debug, error, ipairs, pairs, pcall, rawget, require, select, setmetatable, tostring, type =
      debug, error, ipairs, pairs, pcall, rawget, require, select, setmetatable, tostring, type
local concat, sort = table.concat, table.sort
local format, rep = string.format, string.rep
local math_huge = math.huge
local write = io.write
local _G = _G
_ENV = nil

local help = {}

-- Paragraphs ----------------------------------------------------------------------------------------------

local function indent_of(line) return #line:match("^ *") end

local function lines_of(text)
  local lines = {}
  for line in (text .. "\n"):gmatch("(.-)\r?\n") do lines[#lines + 1] = line:gsub("\t", "    ") end
  return lines
end

-- One paragraph of the lines first..last: verbatim when indented further than the text (base).
local function paragraph(lines, first, last, base)
  local least = math_huge
  for i = first, last do least = indent_of(lines[i]) < least and indent_of(lines[i]) or least end
  local p = {verbatim = least > base, lines = {}}
  for i = first, last do
    local line = lines[i]:sub((p.verbatim and least or base) + 1)
    p.lines[#p.lines + 1] = p.verbatim and line or line:match("^%s*(.-)%s*$")
  end
  return p
end

function help.paragraphs(text)
  local lines, base = lines_of(text or ""), math_huge
  for _, line in ipairs(lines) do
    if line:find("%S") and indent_of(line) < base then base = indent_of(line) end
  end
  local result, first = {}, nil
  for i = 1, #lines + 1 do
    local blank = i > #lines or not lines[i]:find("%S")
    if blank and first then
      result[#result + 1] = paragraph(lines, first, i - 1, base)
      first = nil
    elseif not blank and not first then
      first = i
    end
  end
  return result
end

-- Documents -----------------------------------------------------------------------------------------------

-- A missing document is skipped (its module is still being written); a broken one raises, so that a
-- mistake in a document cannot hide it.
local function load_document(name)
  local modname = "bonelab.doc." .. name
  local ok, doc = pcall(require, modname)
  if ok then return doc end
  if tostring(doc):find("module '" .. modname .. "' not found", 1, true) then return nil end
  error(doc, 0)
end

function help.documents()
  local docs = {}
  for _, name in ipairs(require "bonelab.doc") do docs[#docs + 1] = load_document(name) end
  return docs
end

-- The value an entry names. "mesh.load" is a path from the module table; "m:area", a method of the
-- objects of the document's module, is looked up in the module table (which is also the metatable's
-- __index, so mesh.area is m:area), then in the __index of the metatable named "bonelab.<module>".
local function resolve(doc, name)
  local method = name:match("^[%w_]+:([%w_]+)$")
  if method then
    local module = rawget(require "bonelab", doc.name)
    local f = type(module) == "table" and rawget(module, method) or nil
    local mt = debug.getregistry()["bonelab." .. doc.name]
    local index = type(mt) == "table" and rawget(mt, "__index")
    return f or (type(index) == "table" and rawget(index, method) or nil)
  end
  local v = require "bonelab"
  for part in name:gmatch("[^.]+") do
    if type(v) ~= "table" then return nil end
    v = rawget(v, part)
  end
  return v
end

-- The entry of doc that the name s stands for: its own name, or "mesh.area" / "mesh:area" for "m:area".
local function entry_named(doc, s)
  local module, fname = s:match("^([%w_]+)[.:]([%w_]+)$")
  for _, e in ipairs(doc.entries or {}) do
    if e.name == s then return e end
    local method = e.name:match("^[%w_]+:([%w_]+)$")
    if method and module == doc.name and fname == method then return e end
  end
end

-- What x is about: {doc = d} for a module or the program, {entry = e, doc = d} for a function, or nil.
local function topic_by_name(docs, s)
  for _, doc in ipairs(docs) do
    if doc.name == s then return {doc = doc} end
    local e = entry_named(doc, s)
    if e then return {entry = e, doc = doc} end
  end
end

local function topic_by_value(docs, x)
  local modules = require "bonelab"
  for _, doc in ipairs(docs) do
    if rawget(modules, doc.name) == x then return {doc = doc} end
  end
  for _, doc in ipairs(docs) do
    for _, e in ipairs(doc.entries or {}) do
      if resolve(doc, e.name) == x then return {entry = e, doc = doc} end
    end
  end
end

-- An object of a bound type: its metatable's __name "bonelab.mesh" names the module "mesh"; a type of a
-- module, such as "bonelab.hausdorff.result", names its module too.
local function topic_by_type(docs, x)
  local mt = debug.getmetatable(x)
  local tname = mt and rawget(mt, "__name")
  local module = type(tname) == "string" and tname:match("^bonelab%.([%w_]+)")
  for _, doc in ipairs(docs) do
    if doc.name == module then return {doc = doc} end
  end
end

local function topic_of(x)
  local docs = help.documents()
  if type(x) == "string" then return topic_by_name(docs, x) end
  if x == nil then return nil end
  return topic_by_value(docs, x) or topic_by_type(docs, x)
end

-- Text ----------------------------------------------------------------------------------------------------

local function add_paragraphs(out, text, indent)
  for _, p in ipairs(help.paragraphs(text)) do
    local pad = p.verbatim and indent .. "  " or indent
    for _, line in ipairs(p.lines) do out[#out + 1] = pad .. line end
    out[#out + 1] = ""
  end
end

local function add_items(out, items)
  for _, item in ipairs(items or {}) do
    out[#out + 1] = "  " .. item.term
    add_paragraphs(out, item.text or item.brief, "      ")
  end
end

local function entry_text(e)
  local out = {e.usage or e.name, ""}
  add_paragraphs(out, e.text, "  ")
  return concat(out, "\n")
end

local function document_text(doc)
  local out = {doc.name .. ": " .. doc.summary, ""}
  add_paragraphs(out, doc.text, "  ")
  if doc.options then
    out[#out + 1] = "OPTIONS"
    add_items(out, doc.options)
  end
  for _, sections in ipairs {doc.before or {}, doc.after or {}} do
    for _, section in ipairs(sections) do
      out[#out + 1] = section.title
      add_paragraphs(out, section.text, "  ")
      add_items(out, section.items)
    end
  end
  if doc.entries and #doc.entries > 0 then
    out[#out + 1] = "Functions (help(\"name\") for one of them):"
    for _, e in ipairs(doc.entries) do out[#out + 1] = "  " .. (e.usage or e.name) end
    out[#out + 1] = ""
  end
  return concat(out, "\n")
end

-- The modules of require "bonelab", documented ones first in the order of the man page.
local function index_text()
  local modules, rows, seen = require "bonelab", {}, {}
  for _, doc in ipairs(help.documents()) do
    if doc.name ~= "program" then
      rows[#rows + 1] = {doc.name, doc.summary}
      seen[doc.name] = true
    end
  end
  local rest = {}
  for name in pairs(modules) do
    if type(name) == "string" and not seen[name] then rest[#rest + 1] = name end
  end
  sort(rest)
  for _, name in ipairs(rest) do
    local t = topic_of(name)
    local e = t and t.entry
    rows[#rows + 1] = {name, e and (e.summary or e.usage) or "(not documented yet)"}
  end
  local out = {"bonelab's modules (help(mesh) for one of them, help(\"program\") for the program):"}
  for _, row in ipairs(rows) do out[#out + 1] = format("  %-12s %s", row[1], row[2]) end
  out[#out + 1] = "The whole manual: man bonelab"
  return concat(out, "\n") .. "\n"
end

-- The dotted name under which a function is reachable from the globals, for "no documentation" messages.
local function name_of(f)
  for gname, g in pairs(_G) do
    if g == f then return gname end
    if type(g) == "table" and type(gname) == "string" then
      for k, v in pairs(g) do
        if v == f and type(k) == "string" then return gname .. "." .. k end
      end
    end
  end
end

local function undocumented(x)
  if type(x) == "string" then return format("no documentation for '%s'\n", x) end
  local name = type(x) == "function" and name_of(x)
  if name then return format("no documentation for %s (the Lua 5.4 manual has Lua's own functions)\n", name) end
  return format("no documentation for %s\n", tostring(x))
end

function help.text(...)
  if select("#", ...) == 0 then return index_text() end
  local x = ...
  local t = topic_of(x)
  if not t then return undocumented(x) end
  return t.entry and entry_text(t.entry) or document_text(t.doc)
end

-- Completion ---------------------------------------------------------------------------------------------

-- What the document of x's type says its objects have, for the REPL's Tab completion: methods, the names
-- of its entries "m:area"; functions, the module's own entries ("mesh.box": constructors and other
-- functions that do not take the object first); fields, the names "r.max" of its entries for an object
-- name that also has methods ("r:percentile"), with the others their usage and text give ("r.max, r.mean,
-- ..."). Each is a set {name = true}. nil when the type has no document.
function help.members(x)
  local topic = topic_by_type(help.documents(), x)
  if not topic then return nil end
  local doc, objects = topic.doc, {}
  local members = {methods = {}, functions = {}, fields = {}}
  for _, e in ipairs(doc.entries or {}) do
    local object, method = e.name:match("^([%w_]+):([%w_]+)$")
    if object then
      objects[object] = true
      members.methods[method] = true
    end
  end
  for _, e in ipairs(doc.entries or {}) do
    local prefix, name = e.name:match("^([%w_]+)%.([%w_]+)$")
    if prefix == doc.name then
      members.functions[name] = true
    elseif prefix and objects[prefix] then
      for _, s in ipairs {e.name, e.usage or "", e.text or ""} do
        for field in s:gmatch("%f[%w_.]" .. prefix .. "%.([%a_][%w_]*)") do members.fields[field] = true end
      end
    end
  end
  return members
end

function help.usage(progname)
  local doc = require "bonelab.doc.program"
  local out = {format("usage: %s %s", progname, doc.synopsis:match("^%S+%s+(.*)$")), "Available options are:"}
  for _, o in ipairs(doc.options) do out[#out + 1] = format("  %-12s %s", o.term, o.brief) end
  out[#out + 1] = "In the REPL, help() lists the modules. The manual: man bonelab"
  return concat(out, "\n") .. "\n"
end

return setmetatable(help, {
  __call = function(_, ...) write(help.text(...)) end,
})
