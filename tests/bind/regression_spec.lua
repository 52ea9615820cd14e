-- regression_spec: regression.fit, predict by position and by name, coefficients, leave-one-out, warnings,
-- state and restore, and every misuse.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local bl = require "bonelab"
local regression = bl.regression
local checkerr, near = helper.checkerr, helper.near

-- A linear map of three named parameters to four outputs, with an intercept.
local names = {"length", "head_width", "tail_width"}
local function truth(p)
  local l, h, t = p[1], p[2], p[3]
  return {1 + 2 * l - h, 0.5 * h + t, -3 + 0.1 * l, l + h + t}
end

local P, Y, rows = {}, {}, {}
local seed = 7
local function u() seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648 - 0.5 end
for i = 1, 12 do
  P[i] = {80 + 10 * u(), 14 + 2 * u(), 15 + 2 * u()}
  Y[i] = truth(P[i])
  rows[i] = {length = P[i][1], head_width = P[i][2], tail_width = P[i][3], twist_angle = 3} -- extra keys ignored
end

do -- exact recovery, by position
  local reg = regression.fit(P, Y, {quiet = true})
  assert(tostring(reg):find("regression (linear, 3 parameters -> 4 outputs, 12 samples", 1, true))
  local y = reg:predict({85, 13, 16})
  local e = truth({85, 13, 16})
  for c = 1, 4 do near(y[c], e[c], 1e-8) end
  local co = reg:coefficients()
  assert(not co.standardised and #co.values == 4 and co.terms[1] == "1" and co.terms[2] == "p1")
  near(co.values[1][1], 1, 1e-8); near(co.values[2][1], 2, 1e-9); near(co.values[3][1], -1, 1e-8)
  local loo = reg:loo()
  assert(#loo.predictions == 12 and #loo.errors == 12 and #loo.hat == 12 and loo.refits == 0)
  assert(loo.mse < 1e-16)
  assert(#reg.warnings == 0)
  local info = reg:info()
  assert(info.kind == "linear" and info.samples == 12 and info.parameters == 3 and info.outputs == 4 and info.rank == 3)
end

do -- by name, and the errors of predicting with the wrong names
  local reg = regression.fit(rows, Y, {names = names, quiet = true})
  assert(reg.names[2] == "head_width")
  local y = reg:predict({length = 85, head_width = 13, tail_width = 16})
  local e = truth({85, 13, 16})
  for c = 1, 4 do near(y[c], e[c], 1e-8) end
  local y2 = reg:predict({85, 13, 16}) -- by position as well
  near(y2[1], y[1], 1e-12)
  assert(reg:coefficients().terms[3] == "head_width")
  checkerr("unknown parameter 'twist_angle' (the regression was fitted on length, head_width, tail_width)",
           reg.predict, reg, {length = 85, head_width = 13, tail_width = 16, twist_angle = 2})
  checkerr("parameter 'tail_width' is missing", reg.predict, reg, {length = 85, head_width = 13})
  checkerr("parameter 'length' is not finite", reg.predict, reg, {length = 0 / 0, head_width = 13, tail_width = 1})
  checkerr("3 parameters expected, got 2", reg.predict, reg, {85, 13})
end

do -- outputs as lists of points are flattened
  local Yp = {}
  for i = 1, 12 do Yp[i] = {{Y[i][1], Y[i][2], Y[i][3]}, {Y[i][4], 0, 1}} end
  local reg = regression.fit(P, Yp, {quiet = true})
  assert(reg:info().outputs == 6)
end

do -- poly and ridge
  local Yq = {}
  for i = 1, 12 do Yq[i] = {P[i][1] ^ 2 / 100 + P[i][2]} end
  local reg = regression.fit(P, Yq, {kind = "poly", degree = 2, quiet = true})
  near(reg:predict({82, 14, 15})[1], 82 ^ 2 / 100 + 14, 1e-7)
  local co = reg:coefficients()
  assert(co.standardised and #co.terms == 10 and co.terms[5] == "p1^2" and co.terms[6] == "p1*p2")
  local r1 = regression.fit(P, Y, {kind = "ridge", lambda = 10, quiet = true})
  assert(r1:info().lambda == 10)
  local r2 = regression.fit(P, Y, {kind = "ridge", lambda = "loo", quiet = true})
  assert(r2:info().lambda > 0)
  assert(tostring(r2):find("ridge, degree 1, lambda", 1, true))
end

do -- leave-one-out equals refits on the other samples
  local Yn = {}
  for i = 1, 12 do Yn[i] = {Y[i][1] + u(), Y[i][2] + 0.1 * u()} end
  local reg = regression.fit(P, Yn, {quiet = true})
  local loo = reg:loo()
  for i = 1, 12 do
    local P1, Y1 = {}, {}
    for j = 1, 12 do if j ~= i then P1[#P1 + 1] = P[j]; Y1[#Y1 + 1] = Yn[j] end end
    local y = regression.fit(P1, Y1, {quiet = true}):predict(P[i])
    for c = 1, 2 do
      near(loo.predictions[i][c], y[c], 1e-8)
      near(loo.errors[i][c], y[c] - Yn[i][c], 1e-8)
    end
  end
  assert(loo.mse > loo.fit_mse)
end

do -- warnings: the table, and stderr unless quiet
  local P4, Y4 = {}, {}
  for i = 1, 4 do P4[i] = P[i]; Y4[i] = Y[i] end
  local reg = regression.fit(P4, Y4, {quiet = true})
  assert(#reg.warnings >= 1 and reg.warnings[1]:find("passes through every sample", 1, true))
  assert(reg:loo().refits == 4)
  local Ps = {}
  for i = 1, 12 do Ps[i] = {P[i][1], 2 * P[i][1], P[i][3]} end
  reg = regression.fit(Ps, Y, {quiet = true})
  local found = false
  for _, w in ipairs(reg.warnings) do found = found or w:find("singular", 1, true) ~= nil end
  assert(found, "a singular design is reported")
end

do -- state and restore
  local reg = regression.fit(rows, Y, {names = names, kind = "poly", degree = 2, quiet = true})
  local st = reg:state()
  assert(st.version == 1 and st.kind == "poly" and #st.polynomial == 10)
  local r2 = regression.restore(st)
  local a = reg:predict({length = 81, head_width = 15, tail_width = 14})
  local b = r2:predict({length = 81, head_width = 15, tail_width = 14})
  for c = 1, 4 do near(a[c], b[c], 1e-9) end
  local v, msg = r2:loo()
  helper.checkfail("no leave-one-out for a restored regression", v, msg)
  assert(tostring(r2):find("restored", 1, true))
  -- a corrupt coefficient was "sample 1: output 1 must be a finite number", the words of regression.fit
  local good = st.polynomial[1][1]
  st.polynomial[1][1] = 0 / 0
  checkerr("(field 'polynomial': row 1, item 1 must be a finite number, got nan)", regression.restore, st)
  st.polynomial[1][1] = good
  st.polynomial[3][2] = -math.huge
  checkerr("(field 'polynomial': row 3, item 2 must be a finite number, got -inf)", regression.restore, st)
  st.polynomial[3][2] = "x"
  checkerr("(field 'polynomial': row 3, item 2 must be a finite number, got string)", regression.restore, st)
  st.polynomial[3][2] = good
  st.polynomial[3][4] = nil
  checkerr("(field 'polynomial': row 3 must have 4 numbers)", regression.restore, st)
  st.version = 2
  checkerr("state version 2 is not 1", regression.restore, st)
end

do -- misuse
  checkerr("(sample 2: parameter 'head_width' is missing)", regression.fit,
           {rows[1], {length = 80, tail_width = 1}}, {Y[1], Y[2]}, {names = names})
  checkerr("sample 1: parameter 'length' is not finite", regression.fit,
           {{length = 0 / 0, head_width = 1, tail_width = 2}, rows[2]}, {Y[1], Y[2]}, {names = names})
  checkerr("sample 2: parameter 2 must be a number, got string", regression.fit, {{1, 2}, {3, "x"}, {4, 5}},
           {{1}, {2}, {3}})
  checkerr("3 samples for 3 parameters: a regression needs at least parameters + 1 = 4 samples", regression.fit,
           {P[1], P[2], P[3]}, {Y[1], Y[2], Y[3]})
  checkerr("2 rows of outputs for 3 samples", regression.fit, {P[1], P[2], P[3]}, {Y[1], Y[2]})
  checkerr("sample 2 has 2 outputs, sample 1 has 4", regression.fit, {P[1], P[2]}, {Y[1], {1, 2}})
  checkerr("sample 2: output 1 must be a finite number", regression.fit, {{1}, {2}, {3}}, {{1}, {0 / 0}, {3}})
  checkerr("bad argument #2 to 'bonelab.regression.fit' (sample 2: output point 1: item 3 is not a finite number)",
           regression.fit, {{1}, {2}, {3}}, {{{1, 2, 3}}, {{1, 2, 0 / 0}}, {{1, 2, 3}}})
  checkerr("unknown option 'lamda'", regression.fit, P, Y, {lamda = 1})
  checkerr("option 'lambda' is for kind = \"ridge\"", regression.fit, P, Y, {lambda = 1})
  checkerr("option 'kind': invalid value 'cubic'", regression.fit, P, Y, {kind = "cubic"})
  checkerr("a linear regression has degree 1", regression.fit, P, Y, {degree = 2})
  -- a degree beyond a C int is reported as given, not as its truncation (2^32 + 2 would have been 2)
  checkerr("option 'degree': 4294967298 is out of range", regression.fit, P, Y, {kind = "poly", degree = 2^32 + 2})
  checkerr("option 'names': 'length' appears twice", regression.fit, rows, Y, {names = {"length", "length"}})
  checkerr("rows keyed by name need opts.names", regression.fit, rows, Y)
  -- was "bad argument #4 to 'fit' (table expected, got string)": a stack slot, not the user's argument
  checkerr("bad argument #3 to 'bonelab.regression.fit' (option 'names': a list of parameter names expected, got string)",
           regression.fit, rows, Y, {names = "length"})
  -- the regression keeps its own copy of the names: changing the caller's table later renames nothing
  local nm = {"length", "head_width", "tail_width"}
  local named = regression.fit(rows, Y, {names = nm, quiet = true})
  nm[1] = "width"
  assert(named.names[1] == "length" and named:info().names[1] == "length")
  assert(#named:predict({length = 81, head_width = 15, tail_width = 14}) == 4)
  local reg = regression.fit(P, Y, {quiet = true})
  reg:close()
  checkerr("attempt to use a closed regression", reg.predict, reg, {1, 2, 3})
  assert(tostring(reg) == "regression (closed)")
end

print("regression_spec: ok")
