-- model_real_spec: parametric models of the real femurs of ../shared/data/femur-pca (10 left human femurs,
-- rigidly registered): leave-one-out prediction errors for 1, 3 and 5 measured parameters, reported (the
-- numbers of the first paper's Table 3 for this data). Skipped when the shared data is absent.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local bl = require "bonelab"

local dir = helper.shared_data("femur-pca/femur_train_00.off") and helper.shared_data("femur-pca")
if not dir then helper.skip("no ../shared/data/femur-pca (set BONELAB_SHARED_DATA)") end

local ds = assert(bl.dataset.load(dir))
assert(#ds == 10)
local sets = {
  {"length"},
  {"length", "head_width", "tail_width"},
  {"length", "head_width", "tail_width", "head_height", "tail_height"},
}
local cache = bl.model.cache()
local t0 = os.time()
for _, params in ipairs(sets) do
  -- registered already: no alignment; the parameters are measured (the files come without any)
  local mdl = bl.model.train{data = ds, template = 1, vertices = 17, params = params, align = false, cache = cache,
                             quiet = true}
  local l = mdl:loo()
  print(string.format("%d parameter(s) %s, 17 control vertices, 10 femurs, linear:", #params,
                      table.concat(params, ", ")))
  for _, r in ipairs(l) do
    print(string.format("  %-16s loo max %6.3f p95 %6.3f mean %6.3f | fit max %6.3f p95 %6.3f mean %6.3f", r.name,
                        r.max, r.p95, r.mean, r.fit.max, r.fit.p95, r.fit.mean))
  end
  local s, f = l.summary, l.fit_summary
  print(string.format("  %-16s loo max %6.3f p95 %6.3f mean %6.3f | fit max %6.3f p95 %6.3f mean %6.3f (mm; worst loo max %.3f)",
                      "average", s.max, s.p95, s.mean, f.max, f.p95, f.mean, s.worst))
  for _, w in ipairs(mdl.warnings) do print("  warning: " .. w) end
  assert(s.mean >= f.mean * 0.5 and s.mean < 20, "leave-one-out errors are finite and plausible")
  if #params > 1 then assert(mdl.fit_hits == 10, "the fits are shared between the parameter sets") end
end
print(string.format("model_real_spec: ok (%d s)", os.time() - t0))
