-- model_spec: model.train on synthetic metatarsi, leave-one-out against the fit error, the fit cache (shared
-- between models, kept in a folder), predict, save and load, and every misuse.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local bl = require "bonelab"
local model, synth = bl.model, bl.synth
local checkerr, near = helper.checkerr, helper.near

local NV = 2000 -- small meshes keep the 13 fits of a model to seconds
local three = {"length", "head_width", "tail_width"}

-- Bones whose shape is a function of three parameters alone: the population's draws of length, head and tail
-- widths, every other parameter at the style's default for that length, no individual variation.
local base = synth.population("chicken-metatarsus", {n = 13, seed = 1, vertices = NV, variation = 0})
local list = {}
for i = 1, #base do
  local p = base[i].params
  local q = {length = p.length, head_width = p.head_width, tail_width = p.tail_width}
  local m = synth.long_bone(q, {style = "metatarsus", vertices = NV, variation = 0})
  list[i] = {name = string.format("pure-%02d", i), mesh = m, clean = m, params = q}
end
local pure = bl.dataset.new(list)

local function report(title, l)
  print(string.format("%-44s loo max %.3f p95 %.3f mean %.3f | fit max %.3f p95 %.3f mean %.3f (mm)", title,
                      l.summary.max, l.summary.p95, l.summary.mean, l.fit_summary.max, l.fit_summary.p95,
                      l.fit_summary.mean))
end

local cache = model.cache()
local mdl = model.train{data = pure, template = 7, vertices = 17, params = three, align = false, cache = cache}
assert(tostring(mdl):find("model (linear in length, head_width, tail_width; 17 control vertices; trained on 13 " ..
                          "samples of pure, template pure-07; parameters given)", 1, true), tostring(mdl))
assert(mdl.fit_hits == 0 and #mdl.warnings == 0)

do -- leave-one-out predictions reach the fit error when the parameters determine the shape
  local l = mdl:loo()
  report("3 parameters, no variation, linear", l)
  assert(#l == 13 and l[7].name == "pure-07" and l[7].fit.max < 1e-9) -- the template fits itself
  assert(l.summary.mean < 2.5 * l.fit_summary.mean + 0.01, "loo mean reaches the fit error")
  assert(l.summary.p95 < 2.5 * l.fit_summary.p95 + 0.02, "loo p95 reaches the fit error")
  assert(l.summary.mean < 0.1)
end

do -- predict: by name, by sample, the frame of the template
  local p = pure[3].params
  local m = mdl:predict({length = p.length, head_width = p.head_width, tail_width = p.tail_width})
  assert(m:nvertices() == mdl.template:nvertices() and m:nfaces() == mdl.template:nfaces())
  local h = bl.hausdorff(m, pure[3].mesh)
  assert(h.mean < 0.1, "a training sample is predicted close to itself: " .. h.mean)
  local m3 = mdl:predict(3)
  near((m3:vertex(10)), (m:vertex(10)), 1e-9)
  assert(#mdl:control(3) == 17)
  local lo, hi = mdl:predict({length = 95, head_width = 14, tail_width = 15}):bbox()
  local tlo, thi = mdl.template:bbox()
  assert(hi[3] - lo[3] > thi[3] - tlo[3] + 5, "a longer bone is predicted longer")
end

do -- a second model with other parameters and another regression reuses every fit
  local m2 = model.train{data = pure, template = 7, vertices = 17, params = {"length"}, regression = "ridge",
                         align = false, cache = cache}
  assert(m2.fit_hits == 13, "fits reused: " .. m2.fit_hits)
  report("1 parameter (length), no variation, ridge", m2:loo())
  local m3 = model.train{data = pure, template = 7, vertices = 17, params = three, align = false, cache = cache,
                         regression = {kind = "poly", degree = 2, interactions = false}, samples = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}}
  assert(m3.fit_hits == 10 and #m3.samples == 10)
  report("3 parameters, poly 2, 10 samples", m3:loo())
  assert(tostring(m3):find("poly of degree 2", 1, true))
  -- a squared term overflows the regression itself (the control points were infinite)
  checkerr("prediction is not finite for length = 1e+200, head_width = 14, tail_width = 15", m3.control, m3,
           {length = 1e200, head_width = 14, tail_width = 15})
  local fresh = model.train{data = pure, template = 7, vertices = 17, params = {"length"}, align = false,
                            cache = false, samples = {1, 2, 3}}
  assert(fresh.fit_hits == 0)
end

do -- issue 16: a sample that cannot be aligned was reported from inside model.lua
  local list = {}
  for i = 1, 3 do list[i] = {name = "s" .. i, mesh = base[i].mesh, params = base[i].params} end
  list[2].mesh = bl.mesh.from({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{1, 2, 3}})
  local ok, err = pcall(function()
    local m = model.train{data = bl.dataset.new(list), vertices = 6, params = {"length"}, quiet = true}
    return m
  end)
  assert(not ok and err:find("^[^:]*model_spec%.lua:%d+: cannot align sample 's2': "), err)
end

do -- save and load: the same predictions without the training data
  local dir = helper.tmpdir()
  local path = dir .. "/metatarsus.model"
  assert(mdl:save(path))
  local f = assert(io.open(path))
  assert(f:read("l") == "bonelab-model 2")
  f:close()
  local m2 = assert(model.load(path))
  assert(tostring(m2):find("loaded from '" .. path .. "'", 1, true))
  local p = {length = 83, head_width = 14.5, tail_width = 15.5}
  local a, b = mdl:predict(p), m2:predict(p)
  for i = 1, a:nvertices(), 97 do
    local u, v = {a:vertex(i)}, {b:vertex(i)}
    for k = 1, 3 do near(u[k], v[k], 1e-9) end
  end
  assert(m2.units.length == "mm" and m2.params[3] == "tail_width")
  helper.checkfail("a loaded model has no training samples", m2:loo())
  checkerr("a loaded model has no samples: give the parameters", m2.predict, m2, 3)
  helper.checkfail("cannot load model '" .. dir .. "/none'", model.load(dir .. "/none"))
  local g = assert(io.open(dir .. "/bad.model", "w"))
  g:write("bonelab-model 7\n")
  g:close()
  helper.checkfail("line 1: format version 7, this program reads versions 1 to 2", model.load(dir .. "/bad.model"))
  g = assert(io.open(dir .. "/bad.model", "w"))
  g:write("solid x\n")
  g:close()
  helper.checkfail("not a bonelab model", model.load(dir .. "/bad.model"))
  -- issue 16: a model converted to CR LF line ends was "not a bonelab model"
  g = assert(io.open(dir .. "/crlf.model", "wb"))
  g:write((assert(io.open(path, "rb")):read("a"):gsub("\n", "\r\n")))
  g:close()
  helper.checkfail("cannot load model '" .. dir .. "/crlf.model': line 1: ends in CR LF, a Windows line end: "
                   .. "the file was converted as text on its way (a bonelab model's lines end in LF; "
                   .. "dos2unix converts it back)", model.load(dir .. "/crlf.model"))
  -- a truncated file
  local whole = assert(io.open(path)):read("a")
  g = assert(io.open(dir .. "/cut.model", "w"))
  g:write(whole:sub(1, #whole // 2))
  g:close()
  local v, msg = model.load(dir .. "/cut.model")
  assert(v == nil and msg:find("cannot load model", 1, true), msg)
  -- impossible values in a whole file were accepted (vertices 0, a degree of 1.5, a width of 51.5)
  local function corrupt(from, to)
    local text, n = whole:gsub(from, to, 1)
    assert(n == 1, from)
    g = assert(io.open(dir .. "/corrupt.model", "w"))
    g:write(text)
    g:close()
    return model.load(dir .. "/corrupt.model")
  end
  local bad = "cannot load model '" .. dir .. "/corrupt.model': "
  helper.checkfail(bad .. "line 8: the control vertex count must be an integer >= 4, found '0'",
                   corrupt("\nvertices 17\n", "\nvertices 0\n"))
  helper.checkfail("the control mesh has 17 vertices, the file announces 16",
                   corrupt("\nvertices 17\n", "\nvertices 16\n"))
  helper.checkfail(bad .. "line 10: the degree must be an integer >= 1, found '1.5'",
                   corrupt("\nregression linear 1 ", "\nregression linear 1.5 "))
  helper.checkfail(bad .. "line 10: interactions must be 0 or 1, found 'yes'",
                   corrupt("\nregression linear 1 %d ", "\nregression linear 1 yes "))
  helper.checkfail(bad .. "line 13: the polynomial's width must be an integer >= 1, found '51.5'",
                   corrupt("\npolynomial 4 51\n", "\npolynomial 4 51.5\n"))
  helper.checkfail(bad .. "line 13: the polynomial's row count must be an integer >= 1, found '0'",
                   corrupt("\npolynomial 4 51\n", "\npolynomial 0 51\n"))
  helper.checkfail(bad .. "line 6: 14 samples announced, 13 named", corrupt("\nsamples 13 ", "\nsamples 14 "))
  -- issue 16: the messages quoted the library's functions ("bad argument #2 to 'bonelab.mesh.from' (...)")
  do
    local nv = tonumber(whole:match("\ncontrol (%d+) "))
    local face = whole:find("\ncontrol ", 1, true) + 1
    for _ = 0, nv do face = whole:find("\n", face, true) + 1 end
    local stop = whole:find("\n", face, true)
    g = assert(io.open(dir .. "/corrupt.model", "w"))
    g:write(whole:sub(1, face - 1), "1 2 999", whole:sub(stop))
    g:close()
    v, msg = model.load(dir .. "/corrupt.model")
    assert(v == nil and msg:find(bad .. "line %d+: the control mesh: face 1: vertex index 999 out of range 1%.%." .. nv .. "$"), msg)
    v, msg = corrupt("\nregression linear ", "\nregression cubic ")
    assert(v == nil and msg:find(bad .. "line %d+: the regression: option 'kind': invalid value 'cubic'"), msg)
  end
  -- issue 16: 30 of 60 one-byte edits loaded and predicted (one an area of 2.7e21 mm^2); the last line is
  -- the SHA-256 of the bytes before it (sha256sum's), so none loads now
  local lines = select(2, whole:gsub("\n", "")) -- the checksum's line
  helper.checkfail(bad .. "line " .. lines .. ": the file does not match its checksum (changed or damaged)",
                   corrupt("\nbeta 2\n", "\nbeta 3\n"))
  local seed = 16
  local function random(n) seed = (seed * 1103515245 + 12345) % 2147483648; return seed % n + 1 end
  for _ = 1, 60 do
    local at = random(#whole)
    local byte = whole:byte(at)
    local new = string.char((byte + random(255)) % 256)
    g = assert(io.open(dir .. "/edited.model", "wb"))
    g:write(whole:sub(1, at - 1), new, whole:sub(at + 1))
    g:close()
    v, msg = model.load(dir .. "/edited.model")
    assert(v == nil and msg:find("cannot load model '" .. dir .. "/edited.model': line %d+: "), msg)
  end
  helper.checkfail(bad .. "line " .. lines .. ": the file has no checksum line at its end (truncated, or not written by "
                   .. "this version of bonelab)", corrupt("\nsha256 %x+\n$", "\n"))
  -- a file of version 1 (no checksum) still loads
  local v1 = whole:gsub("^bonelab%-model 2\n", "bonelab-model 1\n"):gsub("sha256 %x+\n$", "")
  g = assert(io.open(dir .. "/v1.model", "wb"))
  g:write(v1)
  g:close()
  assert(model.load(dir .. "/v1.model"))
  os.execute("rm -rf '" .. dir .. "'")
end

do -- a cache kept in a folder serves a new session (a new cache object on the same folder)
  local dir = helper.tmpdir()
  local c1 = model.cache(dir)
  model.train{data = pure, template = 7, vertices = 9, params = {"length"}, align = false, cache = c1,
              samples = {1, 2, 3, 4}}
  assert(c1.stats.stored == 5, tostring(c1)) -- the control mesh and four fits
  local c2 = model.cache(dir)
  local m = model.train{data = pure, template = 7, vertices = 9, params = {"length"}, align = false, cache = c2,
                        samples = {1, 2, 3, 4}}
  assert(m.fit_hits == 4 and c2.stats.loaded == 5 and c2.stats.stored == 0, tostring(c2))
  assert(tostring(c2):find("folder '" .. dir .. "'", 1, true))
  c2:put("cell|x", {1.5, "a", {b = true}})
  assert(model.cache(dir):get("cell|x")[3].b == true)
  assert(c2:get("nothing") == nil)
  os.execute("rm -rf '" .. dir .. "'")
end

do -- with individual variation the errors are reported, not asserted
  local ds = synth.population("chicken-metatarsus", {n = 13, seed = 2, vertices = NV})
  local m = model.train{data = ds, template = 7, vertices = 17, params = three, align = false}
  report("3 parameters, variation 0.03 (default), linear", m:loo())
  local m5 = model.train{data = ds, template = 7, vertices = 17, align = false,
                         params = {"length", "head_width", "tail_width", "head_angle", "tail_angle"}}
  report("5 parameters (5a), variation 0.03, linear", m5:loo())
end

do -- scans in random poses are aligned onto the template first (align.dataset), and the parameters measured
  local ds = synth.population("chicken-metatarsus", {n = 6, seed = 3, vertices = NV, pose = true})
  local m = model.train{data = ds, template = 2, vertices = 9, params = {"length"}, measure = "measured"}
  assert(m.source == "measured")
  near(m.rows[4].length, ds[4].params.length, 0.5)
  local lo, hi = m.template:bbox()
  assert(hi[3] - lo[3] > 0.9 * ds[2].params.length, "the template is in its principal-axes frame, long axis z")
  local l = m:loo()
  report("1 parameter (length, measured), 6 posed scans", l)
  assert(l.summary.mean < 2)
end

do -- misuse
  local function train(extra)
    local o = {data = pure, template = 7, vertices = 17, params = three, align = false, cache = cache}
    for k, v in pairs(extra) do o[k] = v end
    return model.train(o)
  end
  checkerr("unknown parameter 'shoe_size'", train, {params = {"length", "shoe_size"}})
  checkerr("option 'params': 'length' appears twice", train, {params = {"length", "length"}})
  checkerr("3 training samples for 3 parameters: a model needs at least parameters + 1 = 4", train,
           {samples = {1, 2, 3}})
  checkerr("option 'samples': 14 is not a sample index (1..13)", train, {samples = {1, 2, 3, 14}})
  checkerr("unknown option 'vertex'", train, {vertex = 3})
  -- a closed mesh was "mesh or string expected, got bonelab.mesh"
  local shut = bl.mesh.box()
  shut:close()
  checkerr("attempt to use a closed mesh", model.hash, shut)
  -- a method called without its object was "attempt to index a nil value (field 'lattice')"
  checkerr("bad argument #1 to 'predict' (bonelab.model expected, got table)", mdl.predict, {length = 80})
  -- and a cache's (were "string key expected", "attempt to index a nil value (local 'c')" and errors of hash)
  checkerr("bad argument #1 to 'get' (bonelab.model.cache expected, got string)", cache.get, "k")
  checkerr("bad argument #1 to 'put' (bonelab.model.cache expected, got string)", cache.put, "k", 1)
  checkerr("bad argument #1 to 'clear' (bonelab.model.cache expected, got nil)", cache.clear)
  checkerr("bad argument #1 to 'lattice' (bonelab.model.cache expected, got bonelab.mesh)", cache.lattice,
           mdl.template, 9)
  checkerr("bad argument #1 to 'fit' (bonelab.model.cache expected, got bonelab.lattice)", cache.fit, mdl.lattice,
           "key", mdl.template)
  -- option types, before any work (were "bad argument #1 to 'for iterator'" and "attempt to index a number value")
  checkerr("bad argument #1 to 'train' (option 'fit': a table expected, got number)", train, {fit = 5})
  checkerr("bad argument #1 to 'train' (option 'units': a table expected, got string)", train, {units = "mm"})
  checkerr("bad argument #1 to 'train' (option 'beta': a positive number expected)", train, {beta = "2"})
  checkerr("bad argument #1 to 'train' (option 'data': sample 2 is a number, not a table {name =, mesh =})", train,
           {data = {pure[1], 2, 3, 4, 5}})
  checkerr("option 'template': 20 is not a sample (1..13)", train, {template = 20})
  checkerr("option 'vertices': an integer >= 4 expected", train, {vertices = 2.5})
  local holey = {}
  for i = 1, #pure do
    local s = pure[i]
    holey[i] = {name = s.name, mesh = s.mesh, params = {length = s.params.length, head_width = s.params.head_width,
                                                        tail_width = s.params.tail_width}}
  end
  holey[4].params.head_width = 0 / 0
  checkerr("sample 'pure-04': parameter 'head_width' is not finite", train, {data = bl.dataset.new(holey)})
  holey[4].params.head_width = "wide"
  checkerr("sample 'pure-04': parameter 'head_width' must be a number, got string", train, {data = bl.dataset.new(holey)})
  holey[4].params.head_width = nil
  checkerr("sample 'pure-04' has no value of parameter 'head_width'", train, {data = bl.dataset.new(holey),
           measure = "given"})
  -- more parameters than the model's (a sample's whole table) are accepted, the others left out
  local exact = mdl:predict({length = 80, head_width = 14, tail_width = 15})
  local more = mdl:predict({length = 80, head_width = 14, tail_width = 15, twist_angle = 3, shoe = "x"})
  assert(bl.model.hash(exact) == bl.model.hash(more))
  assert(#mdl:control({length = 80, head_width = 14, tail_width = 15, twist_angle = 3}) == mdl.lattice:nvertices())
  checkerr("parameter 'tail_width' is missing", mdl.predict, mdl, {length = 80, head_width = 14})
  checkerr("parameter 'length' must be a finite number, got nan", mdl.predict, mdl,
           {length = 0 / 0, head_width = 14, tail_width = 15})
  checkerr("no sample 99", mdl.predict, mdl, 99)
  -- parameters far outside the training range: the deformation overflowed, a mesh of NaN and no error
  checkerr("bad argument #1 to 'predict' (prediction is not finite for length = 1e+300, head_width = 14, tail_width = 15)",
           mdl.predict, mdl, {length = 1e300, head_width = 14, tail_width = 15})
  checkerr("bad argument #1 to 'save' (file name expected)", mdl.save, mdl)
  helper.checkfail("", mdl:save("/nonexistent-folder/x.model"))
end

print("model_spec: ok")
