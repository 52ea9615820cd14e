-- interrupt_run: the experiment that interrupt_test.sh stops with SIGINT: interrupt_run.lua DIR JOBS. A
-- synthetic population in poses (so it is aligned first), three lattices, 30 fits, 30 evaluations; progress
-- on stderr, "fits done" on stdout once the run ends (which the test must never see).
local bl = require "bonelab"
local dir, jobs = arg[1], math.tointeger(tonumber(arg[2]))
local ds = bl.synth.population("chicken-metatarsus", {n = 10, seed = 4, vertices = 2000})
local ex = bl.experiment.new{data = ds, template = 5, dir = dir, evaluate = "all",
                             models = {{vertices = 9, params = "3"}, {vertices = 17, params = "3"},
                                       {vertices = 53, params = "3"}}}
local ran, why = ex:run{jobs = jobs}
print(ran and "run done" or why)
print(string.format("%d cells, %d computed", ex.stats.cells, ex.stats.computed))
