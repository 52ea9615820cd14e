-- scripts/paper1/scans.lua DIR [RESULTS]: the first paper's experiment (Section 4) on a folder of real scans,
-- e.g. ../shared/data/femur-ct: the samples are aligned onto the template (PCA, then ICP), their parameters are
-- measured automatically (measure.params, unless DIR/params.csv gives them), and a grid like that of Table 1
-- (9, 17 and 53 control vertices; parameter sets 1, 3, 5a and 5b; the first half or all of the samples) is
-- evaluated on every sample and leave-one-out. Prints the maximum and 95% deviation tables and writes them,
-- with Figures 6 and 7 and a deviation map, to RESULTS/paper1-scans-NAME (default: results/).
local bl = require "bonelab"
local args = dofile(arg[0]:match("^(.*/)") .. "args.lua")

local src, root = args.parse("scans.lua DIR [RESULTS]", "The first paper's experiment (Section 4) on the folder of scans " ..
                             "DIR, into RESULTS/paper1-scans-NAME (default: results/).", 1, 2)
local name = src:gsub("/+$", ""):match("([^/]+)$")
if not name then args.fail("scans.lua", string.format("'%s' is not a folder name", src)) end

local ds, err = bl.dataset.load(src)
if not ds then args.fail("scans.lua", err) end
local n = #ds
if n < 7 then
  args.fail("scans.lua", string.format("%d samples in '%s': the grid needs at least 7 (5 parameters + 2)", n, src))
end
local dir = args.folder("scans.lua", (root or "results") .. "/paper1-scans-" .. name)
local half = math.max(5, n // 2 + 1)
local template = (n + 1) // 2
local models = {
  {vertices = 9, params = "3", samples = n},  {vertices = 17, params = "1", samples = n},
  {vertices = 17, params = "3", samples = half}, {vertices = 17, params = "3", samples = n},
  {vertices = 17, params = "5a", samples = n}, {vertices = 17, params = "5b", samples = n},
  {vertices = 53, params = "3", samples = n},
}
local ex = bl.experiment.new{data = ds, template = template, models = models, evaluate = {"all", "loo"}, dir = dir,
                             measure = "auto", name = "scans-" .. name}
local ran, why = ex:run{jobs = 2}
if not ran then args.fail("scans.lua", why) end

for _, e in ipairs({"all", "loo"}) do
  local loo = e == "loo" and "-loo" or ""
  for _, metric in ipairs({"max", "p95"}) do
    local t = ex:table{metric = metric, evaluate = e}
    print("\n" .. tostring(t))
    local base = string.format("%s/tables/%s%s", dir, metric, loo)
    for _, ext in ipairs({"md", "csv", "tex", "html"}) do args.check("scans.lua", t:save(base .. "." .. ext)) end
  end
  args.check("scans.lua", ex:plot{metric = "p95", evaluate = e, models = {1, 4, 7}, path = dir .. "/figures/control-vertices" .. loo,
                                  title = "95% deviation by number of control vertices (" .. e .. ")"})
  args.check("scans.lua", ex:plot{metric = "p95", evaluate = e, models = {2, 4, 5, 6}, path = dir .. "/figures/parameter-sets" .. loo,
                                  title = "95% deviation by set of parameters (" .. e .. ")"})
end
args.check("scans.lua", ex:deviation_map{model = 4, bone = n, evaluate = "loo", path = dir .. "/figures/map-bone" .. n})
local s = ex.stats
print(string.format("\n%d samples of '%s', template %d (%s); %d cells (%d computed) in %.1f s", n, src, template,
                    tostring(ds[template].name), s.cells, s.computed, s.time))
print("tables and figures: " .. dir)
args.finish("scans.lua")
