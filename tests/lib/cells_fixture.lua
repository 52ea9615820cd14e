-- cells_fixture: the cell function of cells_spec (a fixture, not a spec), loaded by the workers through
-- compute = <this file>. Phase 1 squares numbers ("square"), phase 2 sums results of phase 1 ("sum"); a
-- "fail" cell raises, a "missing" cell fails as the outside world does (nil, message). Every computation
-- appends its key to task.log, so a spec can count how often each cell was computed, in any process.
local cells = require "bonelab.cells"
local core = require "bonelab.experiment_core"

local fixture = {file = debug.getinfo(1, "S").source:sub(2)}

function fixture.setup(task)
  local function compute(cell)
    local f = assert(io.open(task.log, "a"))
    f:write(cell.key, "\n")
    f:close()
    core.sleep(task.pause or 0)
    if cell.kind == "square" then return {x = cell.x, y = cell.x * cell.x * task.scale} end
    if cell.kind == "sum" then
      local s = 0
      for _, key in ipairs(cell.of) do s = s + assert(cells.read(task.dir, key)).y end
      return s
    end
    if cell.kind == "missing" then return nil, "cannot read 'nothing.blm': no such file or directory" end
    error("cell " .. cell.key .. " failed on purpose")
  end
  return compute
end

-- The job of n squares and their sums by threes, in dir; extra cells (fail, missing) go into phase 1.
function fixture.job(dir, jobs, n, extra)
  local squares, sums = {}, {}
  for i = 1, n do squares[i] = {key = string.format("sq%02d", i), kind = "square", x = i} end
  for i = 1, n, 3 do
    local of = {}
    for k = i, math.min(i + 2, n) do of[#of + 1] = squares[k].key end
    sums[#sums + 1] = {key = string.format("sum%02d", i), kind = "sum", of = of}
  end
  for _, c in ipairs(extra or {}) do squares[#squares + 1] = c end
  return {dir = dir, compute = fixture.file, jobs = jobs, quiet = true,
          task = {scale = 3, dir = dir, log = dir .. "/computed.log", pause = 0.01},
          phases = {{label = "squares", cells = squares}, {label = "sums", cells = sums}}}
end

-- How many times each key was computed in dir (by the log).
function fixture.computed(dir)
  local counts = {}
  local f = io.open(dir .. "/computed.log")
  if not f then return counts end
  for key in f:lines() do counts[key] = (counts[key] or 0) + 1 end
  f:close()
  return counts
end

return fixture
