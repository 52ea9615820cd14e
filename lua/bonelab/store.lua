-- store: values kept in files, shared by the model cache and the experiment's results folder. A value is
-- written as a Lua table constructor (numbers round-trip exactly: integers as integers, floats with 17
-- digits, NaN and infinities by name) through a temporary file that is synced and renamed (the C
-- experiment_core.write_atomic), so a reader sees the old file or the new one, never half of one; it is
-- read back as a data-only chunk in an empty environment.
--
-- A record is a value with its key, sealed: the file ends in a line "-- sha256 <hex>", the SHA-256 of every
-- byte before it, so a reader tells a file that is whole and holds the value of its key from one that was
-- truncated, edited, filled with garbage or copied over from another key, and computes it again.
local core = require "bonelab.experiment_core"
local sha256 = require("bonelab.model_core").hash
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

-- store.seal(text [, prefix]) -> text followed by the line prefix .. "<sha256 of text>" (prefix "-- sha256 ")
function store.seal(text, prefix) return text .. (prefix or "-- sha256 ") .. sha256(text) .. "\n" end

-- store.unseal(text [, prefix]) -> the text that store.seal sealed | nil, what is wrong with it
function store.unseal(text, prefix)
  prefix = prefix or "-- sha256 "
  local at = #text - #prefix - 64
  local body, line = text:sub(1, at - 1), text:sub(at)
  if at < 1 or text:sub(at - 1, at - 1) ~= "\n" or line:sub(1, #prefix) ~= prefix
     or not line:match("^%x+\n$", #prefix + 1) then
    return nil, "has no checksum line at its end (truncated, or not written by this version of bonelab)"
  end
  if sha256(body) ~= line:sub(#prefix + 1, -2) then return nil, "does not match its checksum (changed or damaged)" end
  return body
end

-- store.write_record(path, title, key, value) -> true | nil, message: value as the record of key, sealed,
-- written atomically; title goes into its first line (a comment)
function store.write_record(path, title, key, value)
  local text = "-- bonelab " .. title .. "\nreturn " .. store.to_text({key = key, value = value}) .. "\n"
  return core.write_atomic(path, store.seal(text))
end

-- store.read_record(path, key) -> value | nil, problem: the value of a record of key; problem is nil when
-- the file does not exist, and otherwise says what is wrong with it ("does not match its checksum", ...)
function store.read_record(path, key)
  local f = io.open(path, "rb")
  if not f then
    if not core.exists(path) then return nil end
    return nil, "cannot be read"
  end
  local text = f:read("a")
  f:close()
  if not text then return nil, "cannot be read" end
  local body, why = store.unseal(text)
  if not body then return nil, why end
  local chunk = load(body, "=" .. path, "t", {})
  local ok, rec = pcall(chunk or error)
  if not ok or type(rec) ~= "table" or rec.value == nil or type(rec.key) ~= "string" then
    return nil, "is not a bonelab record"
  end
  if rec.key ~= key then return nil, "holds the value of another key (a copy of another file?)" end
  return rec.value
end

-- Writes text to path atomically: true, or nil and a message.
store.write_atomic = core.write_atomic

-- Makes a folder and its parents (mkdir -p, without a shell): true, or nil and a message.
store.mkdir = core.mkdir

-- A path quoted for the shell.
function store.quote(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

return store
