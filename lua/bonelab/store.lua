-- store: values kept in files, shared by the model cache and the experiment's results folder. A value is
-- written as a Lua table constructor (numbers round-trip exactly: integers as integers, floats with 17
-- digits, NaN and infinities by name) through a temporary file that is synced and renamed (the C
-- experiment_core.write_atomic), so a reader sees the old file or the new one, never half of one; it is
-- read back as a data-only chunk in an empty environment.
local core = require "bonelab.experiment_core"
local store = {}

local function serialize(v, out)
  local t = type(v)
  if t == "number" then
    if math.type(v) == "integer" then out[#out + 1] = string.format("%d", v)
    elseif v ~= v then out[#out + 1] = "(0/0)"
    elseif v == math.huge then out[#out + 1] = "(1/0)"
    elseif v == -math.huge then out[#out + 1] = "(-1/0)"
    else out[#out + 1] = string.format("%.17g", v) end
  elseif t == "string" then
    out[#out + 1] = string.format("%q", v)
  elseif t == "boolean" then
    out[#out + 1] = tostring(v)
  elseif t == "table" then
    out[#out + 1] = "{"
    local n = #v
    for i = 1, n do serialize(v[i], out); out[#out + 1] = "," end
    local keys = {}
    for k in pairs(v) do
      if not (math.type(k) == "integer" and k >= 1 and k <= n) then keys[#keys + 1] = k end
    end
    table.sort(keys, function(a, b) return tostring(a) < tostring(b) end)
    for _, k in ipairs(keys) do
      out[#out + 1] = "["
      serialize(k, out)
      out[#out + 1] = "]="
      serialize(v[k], out)
      out[#out + 1] = ","
    end
    out[#out + 1] = "}"
  else
    error("cannot store a value of type " .. t, 3)
  end
  return out
end

-- The text of a value, a Lua expression; tables with their keys in sorted order, so equal values give
-- equal texts (the texts are also content keys).
function store.to_text(v) return table.concat(serialize(v, {})) end

-- The value of a file written as "return <text>", or nil when it is missing or broken.
function store.read_value(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local text = f:read("a")
  f:close()
  local chunk = load(text, "=" .. path, "t", {})
  if not chunk then return nil end
  local ok, v = pcall(chunk)
  if ok then return v end
  return nil
end

-- Writes text to path atomically: true, or nil and a message.
store.write_atomic = core.write_atomic

-- Makes a folder and its parents (mkdir -p, without a shell): true, or nil and a message.
store.mkdir = core.mkdir

-- A path quoted for the shell.
function store.quote(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

return store
