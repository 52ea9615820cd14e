-- scripts/paper1/scans.lua [--units mm|cm|m] [--kind KIND] DIR [RESULTS]: the first paper's experiment
-- (Section 4) on a folder of real scans, e.g. ../shared/data/femur-ct: the samples are aligned onto the
-- template (PCA, then ICP), their parameters are measured automatically (measure.params, unless
-- DIR/params.csv gives them), and a grid like that of Table 1 (9, 17 and 53 control vertices; parameter sets
-- 1, 3, 5a and 5b; the first half or all of the samples) is evaluated on every sample and leave-one-out.
-- Prints the maximum and 95% deviation tables and writes them, with Figures 6 and 7, a deviation map, the
-- aligned meshes (PLY) and the parameters (CSV), to RESULTS/paper1-scans-NAME (default: results/). --units:
-- the scans' unit (default mm); inside-out scans are turned; a folder of several kinds of bone (by their
-- names: femur, tibia, ...) is refused before anything is computed, unless --kind chooses one.
local bl = require "bonelab"
local args = dofile(arg[0]:match("^(.*/)") .. "args.lua")

local src, root, opts = args.parse("scans.lua [--units mm|cm|m] [--kind KIND] DIR [RESULTS]",
                                   "The first paper's experiment (Section 4) on the folder of scans DIR, into " ..
                                   "RESULTS/paper1-scans-NAME (default: results/). --units: the scans' unit " ..
                                   "(default mm); --kind: the kind of bone to take from a folder of several.", 1, 2,
                                   {units = {"mm", "cm", "m"}, kind = true})
local name = src:gsub("/+$", ""):match("([^/]+)$")
if not name then args.fail("scans.lua", string.format("'%s' is not a folder name", src)) end

-- warnings (units, inside-out scans turned, params.csv rows without a scan) go to stderr
local ds, err = bl.dataset.load(src, {units = opts.units, repair = true})
if not ds then args.fail("scans.lua", err) end
local groups, kinds = ds:kinds()
local known = {}
for _, g in ipairs(groups) do if g.kind ~= "unknown" then known[#known + 1] = g.kind end end
if opts.kind then
  local chosen
  for _, g in ipairs(groups) do if g.kind == opts.kind then chosen = g end end
  if not chosen then
    args.fail("scans.lua", string.format("no sample of kind '%s' in '%s' (its kinds: %s)", opts.kind, src, kinds))
  end
  local list = {}
  for r, i in ipairs(chosen.samples) do list[r] = ds[i] end
  ds = bl.dataset.new(list)
  name = name .. "-" .. opts.kind
elseif #known > 1 then
  args.fail("scans.lua", string.format("'%s' mixes kinds of bone: %s; a model is of one kind, and ICP does not align " ..
                                       "one kind onto another: choose one with --kind %s, or put each kind in a " ..
                                       "folder of its own", src, kinds, table.concat(known, "|")))
end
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
local saved, serr = ex:save_samples()
args.check("scans.lua", saved, serr)
local s = ex.stats
print(string.format("\n%d samples of '%s', template %d (%s); %d cells (%d computed) in %.1f s", n, src, template,
                    tostring(ds[template].name), s.cells, s.computed, s.time))
print("tables and figures: " .. dir)
if saved then
  print(string.format("aligned meshes: %s/aligned/ (%d PLY files, by sample name)", dir, #saved - 1))
  print("parameters: " .. saved[#saved])
end
args.finish("scans.lua")
