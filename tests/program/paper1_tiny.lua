-- paper1_tiny: BONELAB_INIT for paper1_scripts_test.sh, so that a script of scripts/paper1 runs its whole
-- grid in seconds: the synthetic bones have 500 vertices instead of 20000, and a fit has one round on 300
-- points. The scripts' own code, the experiment, the tables and the figures are the real ones.
local bl = require "bonelab"
local population, new = bl.synth.population, bl.experiment.new
bl.synth.population = function(preset, opts)
  opts = opts or {}
  opts.vertices = 500
  return population(preset, opts)
end
bl.experiment.new = function(opts)
  opts.fit, opts.quiet = {rounds = 1, samples = 300}, true
  return new(opts)
end
