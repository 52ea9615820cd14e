-- args: the command line of the scripts of scripts/paper1, checked before anything is computed: -h or
-- --help prints the usage; an unknown option or a wrong number of arguments prints it on stderr and exits
-- 2; a results folder that cannot be made, or a file that cannot be written, exits 1 with the reason.
--   local args = dofile(arg[0]:match("^(.*/)") .. "args.lua")
--   local dir = args.parse("pig.lua [RESULTS]", "what it reproduces", 0, 1)
local store = require "bonelab.store"

local args = {}

local function usage_line(usage) return "usage: bonelab scripts/paper1/" .. usage .. "\n" end

-- Ends the script: "NAME: message" on stderr, exit status 1.
function args.fail(name, message)
  io.stderr:write(name, ": ", tostring(message), "\n")
  os.exit(1)
end

-- The script's arguments (from min to max of them), after "--" anything goes.
function args.parse(usage, about, min, max)
  local name = usage:match("^(%S+)")
  local list, options = {}, true
  for i = 1, #arg do
    local a = arg[i]
    if options and a == "--" then
      options = false
    elseif options and (a == "-h" or a == "--help") then
      io.stdout:write(usage_line(usage), about, "\n")
      os.exit(0)
    elseif options and a:sub(1, 1) == "-" then
      io.stderr:write(name, ": unknown option '", a, "'\n", usage_line(usage))
      os.exit(2)
    else
      list[#list + 1] = a
    end
  end
  if #list < min or #list > max then
    io.stderr:write(name, ": ", #list < min and "too few" or "too many", " arguments\n", usage_line(usage))
    os.exit(2)
  end
  return table.unpack(list, 1, max)
end

-- Makes the results folder (and its parents) before the experiment runs, or fails naming it.
function args.folder(name, dir)
  local ok, err = store.mkdir(dir)
  if not ok then args.fail(name, err) end
  return dir
end

-- ok or args.fail: for the results of tbl:save and the like (true | nil, message).
function args.check(name, ok, err)
  if not ok then args.fail(name, err) end
  return ok
end

return args
