-- scripts/paper1/pig.lua [RESULTS]: reproduces Section 4.2 of the first paper ("parametric FFD skeletal
-- models") on the synthetic pig femurs: Table 3 (maximum, 95% and mean deviation between actual and predicted
-- bones) with the paper's four models (17 control vertices with 1 parameter and 8 samples, 3 parameters and
-- 8 or 10 samples; 52 control vertices with 3 parameters and 8 samples), and Figure 8 (the deviation map of
-- bone 10); then the same grid evaluated leave-one-out, and each bone's fit error (the floor a prediction can
-- reach). The paper does not name its pig template: bone 1 is.
-- Results, tables and figures go to RESULTS/paper1-pig (default: results/).
local bl = require "bonelab"
local args = dofile(arg[0]:match("^(.*/)") .. "args.lua")

local root = args.parse("pig.lua [RESULTS]", "Section 4.2 of the first paper (Table 3, Figure 8) on the synthetic pig " ..
                        "femurs, into RESULTS/paper1-pig (default: results/).", 0, 1)
local dir = args.folder("pig.lua", (root or "results") .. "/paper1-pig")

local ds = bl.synth.population("pig-femur", {n = 10, seed = 1})
local models = {
  {vertices = 17, params = "1", samples = 8}, {vertices = 17, params = "3", samples = 8},
  {vertices = 17, params = "3", samples = 10}, {vertices = 52, params = "3", samples = 8},
}
local ex = bl.experiment.new{data = ds, template = 1, models = models, evaluate = {"all", "loo"}, dir = dir}
local ran, why = ex:run{jobs = 2}
if not ran then args.fail("pig.lua", why) end

local function save(tbl, name)
  for _, ext in ipairs({"md", "csv", "tex", "html"}) do
    args.check("pig.lua", tbl:save(string.format("%s/tables/%s.%s", dir, name, ext)))
  end
end

print("\n## Table 3 (all samples)\n")
local t3 = ex:table{metrics = {"max", "p95", "mean"},
                    title = "Tab. 3: Experimental results for pig bones: deviation between actual and predicted models (mm)"}
print(t3)
save(t3, "table3")
print("\n## Table 3, leave-one-out\n")
local l3 = ex:table{metrics = {"max", "p95", "mean"}, evaluate = "loo",
                    title = "Deviation between actual and predicted pig bones (mm), leave-one-out"}
print(l3)
save(l3, "table3-loo")
print("\n## Fit error: the floor of a prediction\n")
-- models 3 and 4: 17 control vertices on every bone, 52 on the first 8
local fe = ex:table{metrics = {"max", "p95", "mean"}, fits = true, models = {3, 4},
                    title = "Deviation between each pig bone and the template fitted to it (mm): no prediction can do better"}
print(fe)
save(fe, "fit-error")
args.check("pig.lua", ex:deviation_map{model = 2, bone = 10, path = dir .. "/figures/fig8-bone10"})

local s = ex.stats
print(string.format("\n%d cells (%d computed, %d from the results folder) in %.1f s", s.cells, s.computed, s.cached, s.time))
print("tables:  " .. dir .. "/tables/ (Markdown, CSV, LaTeX, HTML)")
print("figures: " .. dir .. "/figures/ (the deviation map of bone 10: PNG, PLY, VTP)")
args.finish("pig.lua")
