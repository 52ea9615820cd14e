-- experiment_grid: the small grid that experiment_e2e_spec and experiment_resume_spec run (a fixture, not a
-- spec). As a script: bonelab experiment_grid.lua DIR [JOBS] runs it in DIR and prints its tables.
local bl = require "bonelab"

local grid = {}

grid.fit = {rounds = 2, samples = 800}

function grid.data()
  return bl.synth.population("chicken-metatarsus", {n = 5, seed = 3, vertices = 1200})
end

grid.models = {{vertices = 6, params = "1", samples = 3}, {vertices = 6, params = "3", samples = 5},
               {vertices = 8, params = "3", samples = 4}}

function grid.experiment(dir, ds)
  return bl.experiment.new{data = ds or grid.data(), template = 2, dir = dir, models = grid.models,
                           evaluate = {"all", "loo"}, fit = grid.fit, quiet = true}
end

function grid.tables(ex)
  local out = {}
  for _, e in ipairs({"all", "loo"}) do
    out[#out + 1] = tostring(ex:table{metrics = {"max", "p95", "mean"}, evaluate = e, digits = 6})
  end
  return table.concat(out, "\n")
end

if arg and arg[0] and arg[0]:match("experiment_grid%.lua$") and arg[1] then
  local ex = grid.experiment(arg[1])
  ex:run{jobs = tonumber(arg[2]) or 2}
  io.write(grid.tables(ex))
end

return grid
