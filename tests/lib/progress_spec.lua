-- progress_spec: the progress lines of long steps (lua/bonelab/progress.lua): plain lines when stderr is not
-- a terminal (the first at once, then every 5 seconds, and the last), done of total, elapsed and remaining
-- time; quiet writes nothing; Ctrl-C's error becomes the step's "interrupted: ... kept" message, an error
-- object printed without a traceback; other errors pass as they are.
local h = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local progress = require "bonelab.progress"
local dir = h.tmpdir()

local function lines(path)
  local out = {}
  for l in io.lines(path) do out[#out + 1] = l end
  return out
end

local function plain_lines()
  local path = dir .. "/plain.txt"
  local f = assert(io.open(path, "w"))
  local p = progress.new("aligning", 4, {unit = "samples", out = f})
  for i = 1, 4 do p:update(i) end
  p:finish()
  p:finish() -- once
  -- a step that ends just after its last line does not repeat it
  local q = progress.new("fits", 1, {out = f})
  q:update(1)
  q:finish()
  f:close()
  local l = lines(path)
  assert(#l == 3, table.concat(l, "\n"))
  assert(l[1] == "aligning     1 of 4 samples  elapsed 0:00  remaining 0:00", l[1])
  assert(l[2] == "aligning     4 of 4 samples  elapsed 0:00  remaining 0:00", l[2])
  assert(l[3] == "fits         1 of 1 cells  elapsed 0:00  remaining 0:00", l[3])
end

local function nothing_when_quiet()
  local path = dir .. "/quiet.txt"
  local f = assert(io.open(path, "w"))
  local p = progress.new("fits", 3, {out = f, quiet = true})
  p:update(1)
  p:finish(3)
  f:close()
  assert(h.read(path) == "")
end

local function remaining_time()
  local p = progress.new("fits", 10, {out = io.stdout})
  assert(p:line(0, p.start + 5) == "fits         0 of 10 cells  elapsed 0:05  remaining ?")
  assert(p:line(4, p.start + 40) == "fits         4 of 10 cells  elapsed 0:40  remaining 1:00")
  assert(progress.clock(3725) == "1:02:05" and progress.clock(59.6) == "1:00")
end

local function interruption()
  local p = progress.new("fits", 39, {out = io.stdout, quiet = true})
  p:update(3)
  local e = p:stopped("lua/bonelab/model.lua:119: interrupted!")
  assert(tostring(e) == "interrupted: fits: 3 of 39 cells done and kept; run again to resume", tostring(e))
  assert(progress.interrupted(e) and type(e) == "table")
  assert(p:stopped(e) == e)
  assert(tostring(progress.new("aligning", 9, {unit = "samples", quiet = true}):stopped("interrupted!", 4))
         == "interrupted: aligning: 4 of 9 samples done and kept; run again to resume")
  assert(p:stopped("cannot write 'x'") == "cannot write 'x'")
  assert(not progress.interrupted("cannot write 'x'"))
  -- the program prints an error object by its __tostring, without a traceback
  local ok, err = pcall(error, e)
  assert(not ok and err == e)
end

-- every long step of model.train and ex:run says where it is on stderr: aligning, the fits, the lattices,
-- the evaluations (plain lines: stderr is a file here)
local function every_step()
  local script = dir .. "/steps.lua"
  local f = assert(io.open(script, "w"))
  f:write([[
local bl = require "bonelab"
local ds = bl.synth.population("chicken-metatarsus", {n = 3, seed = 1, vertices = 800, pose = true})
bl.model.train{data = ds, params = {"length"}, vertices = 9, fit = {rounds = 1, samples = 200}, template = 2}
io.stderr:write("-- experiment\n")
local ex = bl.experiment.new{data = ds, template = 2, dir = ..., fit = {rounds = 1, samples = 200},
                             models = {{vertices = 9, params = "1"}}}
assert(ex:run{jobs = 0})
]])
  f:close()
  local p = io.popen(string.format("%s %s %s 2>&1 >/dev/null", arg[-1], script, dir .. "/ex"))
  local out = p:read("a")
  p:close()
  local train, run = out:match("^(.*)%-%- experiment\n(.*)$")
  assert(train, out)
  for _, want in ipairs({"aligning     3 of 3 samples  elapsed ", "fits         3 of 3 samples  elapsed "}) do
    assert(train:find(want, 1, true), "model.train: no '" .. want .. "' in:\n" .. out)
  end
  for _, want in ipairs({"aligning     3 of 3 samples", "lattices     1 of 1 cells", "fits         3 of 3 cells",
                         "evaluate     3 of 3 cells"}) do
    assert(run:find(want, 1, true), "ex:run: no '" .. want .. "' in:\n" .. out)
  end
end

plain_lines()
nothing_when_quiet()
remaining_time()
interruption()
every_step()
print("ok")
