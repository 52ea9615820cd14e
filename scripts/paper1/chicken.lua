-- scripts/paper1/chicken.lua [RESULTS]: reproduces Section 4.1 of the first paper ("parametric FFD skeletal
-- models") on the synthetic chicken population: Table 1 (maximum deviation) and Table 2 (95% deviation) of the
-- 13 models of its Table 1 (9, 17 and 53 control vertices; parameter sets 3, 4a, 4b, 5a, 5b; 6 to 13 training
-- samples; bone 7 the template), each bone's fit error (the floor a prediction can reach), Figure 6 (95% deviation by number of control vertices), Figure 7 (by set of
-- parameters) and Figure 4 (the deviation map of bone 10); then the same grid evaluated leave-one-out, which
-- the paper does not report. Results, tables and figures go to RESULTS/paper1-chicken (default: results/);
-- a second run reads them from there.
local bl = require "bonelab"
local args = dofile(arg[0]:match("^(.*/)") .. "args.lua")

local root = args.parse("chicken.lua [RESULTS]", "Section 4.1 of the first paper (Tables 1 and 2, Figures 4, 6 and 7) on " ..
                        "the synthetic chicken metatarsi, into RESULTS/paper1-chicken (default: results/).", 0, 1)
local dir = args.folder("chicken.lua", (root or "results") .. "/paper1-chicken")

local ds = bl.synth.population("chicken-metatarsus", {n = 13, seed = 1})

local models = {
  {vertices = 9, params = "3", samples = 6},   {vertices = 9, params = "3", samples = 13},
  {vertices = 9, params = "5a", samples = 13}, {vertices = 17, params = "3", samples = 6},
  {vertices = 17, params = "3", samples = 8},  {vertices = 17, params = "3", samples = 10},
  {vertices = 17, params = "3", samples = 12}, {vertices = 17, params = "3", samples = 13},
  {vertices = 17, params = "4a", samples = 13}, {vertices = 17, params = "4b", samples = 13},
  {vertices = 17, params = "5a", samples = 13}, {vertices = 17, params = "5b", samples = 13},
  {vertices = 53, params = "3", samples = 13},
}

local ex = bl.experiment.new{data = ds, template = 7, models = models, evaluate = {"all", "loo"}, dir = dir}
local ran, why = ex:run{jobs = 2}
if not ran then args.fail("chicken.lua", why) end

local files = {}
local function save(tbl, name)
  for _, ext in ipairs({"md", "csv", "tex", "html"}) do
    local path = string.format("%s/tables/%s.%s", dir, name, ext)
    if args.check("chicken.lua", tbl:save(path)) then files[#files + 1] = path end
  end
end

local function section(title) print(("\n## %s\n"):format(title)) end

section("Table 1: maximum deviation (all samples)")
local t1 = ex:table{metric = "max", title = "Tab. 1: Maximum deviation between the predicted and the actual bone (mm)"}
print(t1)
save(t1, "table1-max")
section("Table 2: 95% deviation (all samples)")
local t2 = ex:table{metric = "p95", title = "Tab. 2: 95% deviation between the predicted and the actual bone (mm)"}
print(t2)
save(t2, "table2-p95")
section("Fit error: the floor of a prediction")
-- one model per size: 2, 8 and 13 are trained on every bone, so each column has every bone's fit
local fe = ex:table{metrics = {"max", "p95"}, fits = true, models = {2, 8, 13},
                    title = "Maximum and 95% deviation between each bone and the template fitted to it (mm): no prediction can do better"}
print(fe)
save(fe, "fit-error")

local figs = {}
local function keep(f, err)
  if args.check("chicken.lua", f, err) then for _, p in ipairs(f) do figs[#figs + 1] = p end end
end
local function plot(name, opts) keep(ex:plot(opts)) end
plot("fig6", {metric = "p95", models = {2, 8, 13}, path = dir .. "/figures/fig6-control-vertices",
              title = "Fig. 6: 95% deviation between models with different numbers of control vertices"})
plot("fig7", {metric = "p95", models = {8, 9, 10, 11, 12}, path = dir .. "/figures/fig7-parameter-sets",
              title = "Fig. 7: 95% deviation between models with different sets of parameters"})
keep(ex:deviation_map{model = 8, bone = 10, path = dir .. "/figures/fig4-bone10"})

section("Table 1, leave-one-out: maximum deviation")
local l1 = ex:table{metric = "max", evaluate = "loo",
                    title = "Maximum deviation (mm), leave-one-out: a training sample is predicted by the model trained without it"}
print(l1)
save(l1, "table1-max-loo")
section("Table 2, leave-one-out: 95% deviation")
local l2 = ex:table{metric = "p95", evaluate = "loo",
                    title = "95% deviation (mm), leave-one-out: a training sample is predicted by the model trained without it"}
print(l2)
save(l2, "table2-p95-loo")
plot("fig6-loo", {metric = "p95", evaluate = "loo", models = {2, 8, 13}, path = dir .. "/figures/fig6-control-vertices-loo",
                  title = "95% deviation by number of control vertices, leave-one-out"})
plot("fig7-loo", {metric = "p95", evaluate = "loo", models = {8, 9, 10, 11, 12}, path = dir .. "/figures/fig7-parameter-sets-loo",
                  title = "95% deviation by set of parameters, leave-one-out"})

local s = ex.stats
print(string.format("\n%d cells (%d computed, %d from the results folder) in %.1f s", s.cells, s.computed, s.cached, s.time))
print("tables:  " .. dir .. "/tables/ (" .. #files .. " files: Markdown, CSV, LaTeX, HTML)")
print("figures: " .. dir .. "/figures/ (" .. #figs .. " files: PNG, SVG, gnuplot data and scripts, PLY, VTP)")
args.finish("chicken.lua")
