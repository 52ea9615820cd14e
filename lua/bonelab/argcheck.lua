-- argcheck: argument checks shared by the Lua modules (as src/bind/bind_util.c is for the bindings), with
-- the messages of lauxlib: "bad argument #1 to 'predict' (bonelab.model expected, got table)".
local argcheck = {}

-- The name of v's type: its metatable's __name (bonelab.mesh, bonelab.model, ...), else type(v).
function argcheck.typename(v)
  local mt = getmetatable(v)
  return type(mt) == "table" and type(mt.__name) == "string" and mt.__name or type(v)
end

-- For a method's first argument: raises, at the method's caller, unless x has the metatable mt (a method
-- called without its object, mdl.predict(p) for mdl:predict(p), gets this instead of an error of its body).
function argcheck.self(x, mt, name)
  if getmetatable(x) ~= mt then
    error(string.format("bad argument #1 to '%s' (%s expected, got %s)", name, mt.__name, argcheck.typename(x)), 3)
  end
end

local articles = {integer = "an integer", table = "a table", string = "a string", number = "a number",
                  boolean = "a boolean", ["function"] = "a function"}

local function has_type(v, t)
  if t == "integer" then return math.type(v) == "integer" end
  return type(v) == t
end

-- argcheck.options(opts, known, fname [, prefix [, level]]) -> opts: the check of an entry point's table
-- of options (its argument #1), before any work. known is a list of {name, check}, checked in its order;
-- check is true (any value), a type ("table", "string", "number", "integer", "boolean", "function"), or
-- {what, test} where test(v) is true for a good value. Options that are absent (nil) are not checked: their
-- defaults are the caller's. Raises, the prefix (e.g. "model 2: ") before the message:
--   bad argument #1 to 'train' (table of options expected)
--   bad argument #1 to 'train' (unknown option 'vertex')
--   bad argument #1 to 'train' (option 'fit': a table expected, got number)
--   bad argument #1 to 'train' (option 'beta': a positive number expected)
-- at level (as error's, counted from argcheck.options: 1 is options, 2 the entry point, and the default 3
-- the entry point's caller; a helper of the entry point that checks a table inside its options passes 4).
function argcheck.options(opts, known, fname, prefix, level)
  level = level or 3
  local function bad(msg)
    error(string.format("bad argument #1 to '%s' (%s%s)", fname, prefix or "", msg), level + 1)
  end
  if type(opts) ~= "table" then bad("table of options expected") end
  local checks = {}
  for _, o in ipairs(known) do checks[o[1]] = o[2] end
  for k in pairs(opts) do
    if checks[k] == nil then bad(string.format("unknown option '%s'", tostring(k))) end
  end
  for _, o in ipairs(known) do
    local name, check, v = o[1], o[2], opts[o[1]]
    if v == nil or check == true then -- nothing to check
    elseif type(check) == "string" then
      if not has_type(v, check) then
        bad(string.format("option '%s': %s expected, got %s", name, articles[check], type(v)))
      end
    elseif not check[2](v) then
      bad(string.format("option '%s': %s expected", name, check[1]))
    end
  end
  return opts
end

-- Tests for {what, test} checks that several entry points share.
argcheck.test = {}

-- A number > 0 and finite.
function argcheck.test.positive(v) return math.type(v) ~= nil and v > 0 and v < math.huge end

-- One of the given strings: argcheck.test.one_of("auto", "given").
function argcheck.test.one_of(...)
  local set = {}
  for _, s in ipairs({...}) do set[s] = true end
  return function(v) return set[v] == true end
end

-- true, false or a table (the align option).
function argcheck.test.boolean_or_table(v) return type(v) == "boolean" or type(v) == "table" end

-- A string or a table (a regression kind or its options).
function argcheck.test.string_or_table(v) return type(v) == "string" or type(v) == "table" end

return argcheck
