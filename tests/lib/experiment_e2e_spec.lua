-- experiment_e2e_spec: a small grid run on two worker processes, every table cell checked against a direct
-- computation (model.train with a fresh cache, predict, hausdorff), in both evaluations.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local grid = dofile(arg[0]:match("^(.*/)") .. "experiment_grid.lua")
local bl = require "bonelab"

local dir = helper.tmpdir()
local ds = grid.data()
local ex = grid.experiment(dir, ds)
ex:run{jobs = 2}
assert(ex.stats.computed == ex.stats.cells and ex.stats.cached == 0)

local fresh = bl.model.cache() -- in memory: the direct computation redoes every lattice and fit
local checked = 0
for _, e in ipairs({"all", "loo"}) do
  local tables = {}
  for k, metric in ipairs({"max", "p95", "mean"}) do tables[k] = ex:table{metric = metric, evaluate = e} end
  for j, m in ipairs(ex.models) do
    for i = 1, #ds do
      local train = {}
      for _, s in ipairs(m.samples) do
        if e == "all" or s ~= i then train[#train + 1] = s end
      end
      local trained, mdl = pcall(bl.model.train, {data = ds, template = 2, vertices = m.vertices, params = m.names,
                                 samples = train, align = false, measure = "given", fit = grid.fit, cache = fresh,
                                 quiet = true})
      -- model 3 left without a training sample has 3 samples for 3 parameters: no model, a "-" in the table
      local h = trained and bl.hausdorff(mdl:predict(i), ds[i].mesh)
      if not trained then
        assert(j == 3 and e == "loo" and tostring(mdl):find("at least parameters + 1", 1, true), mdl)
        assert(ex:result(j, i, e).error:find("at least parameters + 1", 1, true))
      end
      for k, metric in ipairs(trained and {"max", "p95", "mean"} or {}) do
        local v = tables[k]:value(i, j)
        local tol = 1e-9 * math.max(1, h[metric])
        assert(math.abs(v - h[metric]) <= tol,
               string.format("%s, model %d, bone %d, %s: table %.17g, direct %.17g", e, j, i, metric, v, h[metric]))
        checked = checked + 1
      end
    end
    -- the Average row is the mean of the column
    local s, complete = 0, true
    for i = 1, #ds do
      local v = tables[1]:value(i, j)
      if v then s = s + v else complete = false end
    end
    if complete then helper.near(tables[1]:value("average", j), s / #ds, 1e-12)
    else assert(tables[1]:value("average", j) == nil) end
  end
  -- the header rows: 6 and 8 control vertices give 8 and 12 facets (2N - 4)
  assert(tables[1].models[1].facets == 8 and tables[1].models[3].facets == 12)
end
assert(checked == (2 * 3 * 5 - 4) * 3) -- 4 cells of model 3 have no model

-- a second run computes nothing and reads the same numbers
local again = grid.experiment(dir, ds):run{jobs = 2}
assert(again.stats.computed == 0 and again.stats.cached == again.stats.cells)
assert(grid.tables(again) == grid.tables(ex))
os.execute("rm -rf '" .. dir .. "'")
print("experiment_e2e_spec: ok (" .. checked .. " cells checked)")
