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

return argcheck
