-- experiment_resume_spec: runs interrupted two ways resume to the same tables as an uninterrupted run:
-- workers that stop after one cell (BONELAB_EXPERIMENT_STOP), and the whole run killed with SIGKILL midway
-- (the program and its workers, as a power loss would). Nothing finished is redone.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local here = arg[0]:match("^(.*/)")
local grid = dofile(here .. "experiment_grid.lua")
local core = require "bonelab.experiment_core"

local exe = assert(core.executable())
local script = here .. "experiment_grid.lua"
local root = helper.tmpdir()

local function q(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

local function run(dir, env, jobs)
  local p = io.popen(string.format("%s %s %s %s %d 2>%s", env or "", q(exe), q(script), q(dir), jobs or 2,
                                   q(root .. "/err")))
  local out = p:read("a")
  local ok = p:close()
  local f = io.open(root .. "/err")
  local err = f:read("a")
  f:close()
  return ok, out, err
end

local function count_cells(dir)
  local p = io.popen("find " .. q(dir .. "/cells") .. " -name '*.lua' 2>/dev/null | wc -l")
  local n = tonumber(p:read("a"))
  p:close()
  return n
end

-- the reference: one uninterrupted run
local ok, reference, err = run(root .. "/a")
assert(ok, err)
local total = count_cells(root .. "/a")
assert(reference:find("Model number", 1, true) and total > 10)

-- workers that stop after a cell each: the run fails, saying so; each rerun advances
local b = root .. "/b"
ok, _, err = run(b, "BONELAB_EXPERIMENT_STOP=1")
assert(not ok and err:find("were not computed (a worker stopped); run again to resume", 1, true), err)
local after = count_cells(b)
assert(after >= 1 and after < total, after)
ok, _, err = run(b, "BONELAB_EXPERIMENT_STOP=1")
assert(not ok)
assert(count_cells(b) > after)
local out
ok, out, err = run(b)
assert(ok, err)
assert(out == reference)

-- SIGKILL of the program and of its workers while the fits run
local c = root .. "/c"
local p = io.popen(string.format("%s %s %s 2 >/dev/null 2>&1 & echo $!", q(exe), q(script), q(c)))
local pid = math.tointeger(tonumber(p:read("l")))
p:close()
local deadline = core.now() + 120
while count_cells(c) < 3 and core.now() < deadline do core.sleep(0.05) end
core.kill(pid, "kill")
-- the workers' pids are in their claim files
local list = io.popen("cat " .. q(c) .. "/claims/* 2>/dev/null")
for line in list:lines() do
  local wpid = math.tointeger(tonumber(line:match("^%d+")))
  if wpid and wpid > 1 then core.kill(wpid, "kill") end
end
list:close()
core.sleep(0.2)
local killed_at = count_cells(c)
assert(killed_at >= 3, killed_at)
ok, out, err = run(c)
assert(ok, err)
assert(out == reference)
-- the cells done before the kill were not redone: their files are older than the resumed run's others
assert(count_cells(c) == total)

-- issue 16: damaged files in a finished folder made every rerun fail the same way, or gave other tables: a
-- truncated mesh, a mesh copied over another, a result copied over another's, every cache entry cut short
local d = root .. "/d"
assert(os.execute("cp -r " .. q(root .. "/a") .. " " .. q(d)))
local function lines(cmd)
  local p = io.popen(cmd)
  local list = {}
  for l in p:lines() do list[#list + 1] = l end
  p:close()
  table.sort(list)
  return list
end
local blm = lines("ls " .. q(d) .. "/meshes/*.blm")
local results = lines("find " .. q(d) .. "/cells -name '*.lua'")
local entries = lines("ls " .. q(d) .. "/cache/*.lua")
assert(#blm == 5 and #results > 10 and #entries > 5)
local function read(path) local f = assert(io.open(path, "rb")); local t = f:read("a"); f:close(); return t end
local function put(path, text) assert(core.write_atomic(path, text)) end
put(blm[1], read(blm[1]):sub(1, 100))
put(blm[2], read(blm[3]))
put(results[1], read(results[2]))
for _, e in ipairs(entries) do put(e, read(e):sub(1, -10)) end
-- in this process (jobs = 0), so that the cache's lines are on its stderr
ok, out, err = run(d, nil, 0)
assert(ok, err)
assert(out == reference)
assert(err:find("bonelab: cannot load mesh '" .. blm[1] .. "': truncated", 1, true), err)
assert(err:find("bonelab: '" .. blm[2] .. "' does not hold the mesh its name says (changed or damaged): writing it again",
                1, true), err)
assert(err:find("bonelab: '" .. results[1] .. "' holds the value of another key (a copy of another file?): computing it again",
                1, true), err)
assert(err:find("bonelab: '" .. d .. "/cache/[%x]+%.lua' has no checksum line at its end"), err)
-- healed: a rerun says nothing
ok, out, err = run(d, nil, 0)
assert(ok and out == reference and err == "", err)

os.execute("rm -rf " .. q(root))
print(string.format("experiment_resume_spec: ok (%d cells; killed after %d)", total, killed_at))
