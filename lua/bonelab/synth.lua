-- synth: synthetic long bones and populations of them with known ground truth. The generators (long bones,
-- the human femur), their measurement, the scan defects and the random generator are C
-- (bonelab.synth_core); this file draws populations: parameters from a multivariate normal, individual
-- shape variation, scan-like defects.
local core = require "bonelab.synth_core"
local dataset = require "bonelab.dataset"

local synth = {}
for k, v in pairs(core) do synth[k] = v end

local names = core.param_names
local sizes = {length = true, head_width = true, head_height = true, tail_width = true, tail_height = true,
               shaft_width = true, shaft_height = true}

-- Means and standard deviations like the first paper's bones (13 chicken metatarsi of 70-90 mm, 10 pig femurs
-- of 180-230 mm). Sizes correlate with length (0.8) and with each other (0.7): bigger bones are wider.
synth.presets = {
  ["chicken-metatarsus"] = {
    style = "metatarsus", n = 13,
    mean = {length = 80, head_width = 14, head_height = 11.5, tail_width = 15.2, tail_height = 9.2,
            head_angle = 0, tail_angle = 0, body_angle = 3, twist_angle = 5, shaft_width = 7.6,
            shaft_height = 6.4},
    sd = {length = 5, head_width = 0.8, head_height = 0.6, tail_width = 0.9, tail_height = 0.5, head_angle = 2,
          tail_angle = 2, body_angle = 1.5, twist_angle = 3, shaft_width = 0.5, shaft_height = 0.4},
  },
  ["pig-femur"] = {
    style = "femur", n = 10,
    mean = {length = 205, head_width = 61.5, head_height = 35, tail_width = 51, tail_height = 59.5,
            head_angle = -10, tail_angle = 0, body_angle = 6, twist_angle = 8, shaft_width = 22.5,
            shaft_height = 24.6},
    sd = {length = 12, head_width = 3.5, head_height = 2, tail_width = 3, tail_height = 3.2, head_angle = 2.5,
          tail_angle = 2, body_angle = 2, twist_angle = 3, shaft_width = 1.6, shaft_height = 1.7},
  },
  -- Adult left human femurs, the second paper's parameters (measure_femur.h). Means and spreads of the order
  -- that morphometric studies report (approximately: length 440 +- 25 mm as the femurs of ../shared/data,
  -- 408-465 mm; head diameter about 0.105 of the length, 46 +- 3.5 mm; neck-shaft angle 128 +- 5 and
  -- anteversion 12 +- 8 degrees (Toogood et al., Clin Orthop Relat Res 2009: 129 +- 7 and 10 +- 9 over 375
  -- femurs); offset 42 +- 5 mm (Lecerf et al., Orthop Traumatol Surg Res 2009: about 41-44); bicondylar width
  -- 80 +- 5 mm and condyle depths near 58-60 mm (Mahfouz et al., Clin Orthop Relat Res 2012); an external
  -- isthmus of 26 +- 2 mm). The neck length is this project's definition, head centre to neck base.
  -- The correlations (factors, below) follow what the paper says anatomy shows: length goes with head
  -- diameter, condyle width and neck length; offset goes with head diameter and against the neck-shaft angle.
  ["human-femur"] = {
    generator = "femur", n = 10,
    mean = {length = 440, head_diameter = 46, neck_length = 44, neck_shaft_angle = 128, anteversion = 12,
            offset = 42, condyle_width = 80, medial_condyle_ap = 58, lateral_condyle_ap = 60, isthmus_diameter = 26},
    sd = {length = 25, head_diameter = 3.5, neck_length = 4, neck_shaft_angle = 5, anteversion = 8, offset = 5,
          condyle_width = 5, medial_condyle_ap = 3.5, lateral_condyle_ap = 3.5, isthmus_diameter = 2},
    -- loadings on three independent factors: size, condyle depth, neck inclination. The correlation of two
    -- parameters is the sum over factors of the products of their loadings (a loading below 1 in all: each
    -- parameter keeps its own variance too), so the covariance is positive definite by construction:
    -- length-head 0.72, length-condyle width 0.72, length-neck 0.54, medial-lateral depth 0.85,
    -- offset-head 0.40, offset-neck-shaft angle -0.40.
    factors = {
      size = {length = 0.9, head_diameter = 0.8, neck_length = 0.6, offset = 0.5, condyle_width = 0.8,
              medial_condyle_ap = 0.75, lateral_condyle_ap = 0.75, isthmus_diameter = 0.65},
      depth = {medial_condyle_ap = 0.54, lateral_condyle_ap = 0.54},
      inclination = {offset = 0.5, neck_shaft_angle = -0.8},
    },
  },
}

local function correlation(preset, a, b)
  if a == b then return 1 end
  if preset.factors then
    local r = 0
    for _, loading in pairs(preset.factors) do r = r + (loading[a] or 0) * (loading[b] or 0) end
    return r
  end
  if not (sizes[a] and sizes[b]) then return 0 end
  if a == "length" or b == "length" then return 0.8 end
  return 0.7
end

-- Lower-triangular L with L L^T = C (C symmetric positive definite, n by n, tables of rows).
local function cholesky(C, n)
  local L = {}
  for i = 1, n do
    L[i] = {}
    for j = 1, n do L[i][j] = 0 end
  end
  for i = 1, n do
    for j = 1, i do
      local s = C[i][j]
      for k = 1, j - 1 do s = s - L[i][k] * L[j][k] end
      if i == j then
        assert(s > 0, "covariance of the preset is not positive definite")
        L[i][i] = math.sqrt(s)
      else
        L[i][j] = s / L[j][j]
      end
    end
  end
  return L
end

-- A draw of the parameters names from the normal of mean (by name) and covariance L L^T.
local function draw_params(mean, names, rng, L)
  local n = #names
  local z = {}
  for i = 1, n do z[i] = rng:normal() end
  local p = {}
  for i = 1, n do
    local s = 0
    for k = 1, i do s = s + L[i][k] * z[k] end
    p[names[i]] = mean[names[i]] + s
  end
  return p
end

-- x solving L L^T x = b, for L lower-triangular (n by n) and b a list.
local function cholesky_solve(L, b, n)
  local y, x = {}, {}
  for i = 1, n do
    local s = b[i]
    for k = 1, i - 1 do s = s - L[i][k] * y[k] end
    y[i] = s / L[i][i]
  end
  for i = n, 1, -1 do
    local s = y[i]
    for k = i + 1, n do s = s - L[k][i] * x[k] end
    x[i] = s / L[i][i]
  end
  return x
end

-- The normal of the parameters not in given (a table by name), conditional on those in it, from the normal
-- of mean preset.mean and covariance C over names: its names, mean (by name) and covariance's Cholesky
-- factor. mu_F + C_FG C_GG^-1 (x_G - mu_G) and C_FF - C_FG C_GG^-1 C_GF.
local function conditional(preset, names, C, given)
  local g, f = {}, {}
  for i, k in ipairs(names) do
    if given[k] ~= nil then g[#g + 1] = i else f[#f + 1] = i end
  end
  local CGG = {}
  for a, i in ipairs(g) do
    CGG[a] = {}
    for b, j in ipairs(g) do CGG[a][b] = C[i][j] end
  end
  local LG = cholesky(CGG, #g)
  local dx = {}
  for a, i in ipairs(g) do dx[a] = given[names[i]] - preset.mean[names[i]] end
  local w = cholesky_solve(LG, dx, #g) -- C_GG^-1 (x_G - mu_G)
  local free, mean, cov = {}, {}, {}
  for a, i in ipairs(f) do
    free[a] = names[i]
    local m = preset.mean[names[i]]
    for b, j in ipairs(g) do m = m + C[i][j] * w[b] end
    mean[names[i]] = m
    local cgf = {}
    for b, j in ipairs(g) do cgf[b] = C[j][i] end
    local x = cholesky_solve(LG, cgf, #g) -- C_GG^-1 C_Gi
    cov[a] = {}
    for c, k in ipairs(f) do
      local v = C[k][i]
      for b, j in ipairs(g) do v = v - C[k][j] * x[b] end
      cov[a][c] = v
    end
  end
  return free, mean, cholesky(cov, #f)
end

-- What a preset's generator needs: its parameter names, which draws it takes, how it makes a clean bone
-- (the bone, and for the femur its labels and landmarks), the radius of its scans' holes.
local kinds = {
  long_bone = {
    names = names,
    valid = function(p)
      return p.shaft_width < math.min(p.head_width, p.tail_width) and
             p.shaft_height < math.min(p.head_height, p.tail_height)
    end,
    make = function(preset, p, o)
      return core.long_bone(p, {style = preset.style, vertices = o.vertices, variation = o.variation, seed = o.seed})
    end,
    hole_radius = function(p) return 0.04 * p.tail_width end,
  },
  femur = {
    names = core.femur_names,
    valid = function(p)
      for k, v in pairs(p) do
        local r = core.femur_ranges[k]
        if v < r[1] or v > r[2] then return false end
      end
      return p.condyle_width >= 2.2 * p.isthmus_diameter
    end,
    make = function(_, p, o) return core.femur(p, o) end,
    hole_radius = function(p) return 0.04 * p.condyle_width end,
  },
}

-- A rotation uniform over directions (axis from a normal vector, angle uniform) and a shift of up to 50 mm.
local function random_pose(rng)
  local ax, ay, az
  repeat
    ax, ay, az = rng:normal(), rng:normal(), rng:normal()
  until ax * ax + ay * ay + az * az > 1e-12
  local len = math.sqrt(ax * ax + ay * ay + az * az)
  ax, ay, az = ax / len, ay / len, az / len
  local t = rng:uniform(0, 2 * math.pi)
  local c, s, C = math.cos(t), math.sin(t), 1 - math.cos(t)
  return {
    {c + ax * ax * C, ax * ay * C - az * s, ax * az * C + ay * s, rng:uniform(-50, 50)},
    {ay * ax * C + az * s, c + ay * ay * C, ay * az * C - ax * s, rng:uniform(-50, 50)},
    {az * ax * C - ay * s, az * ay * C + ax * s, c + az * az * C, rng:uniform(-50, 50)},
    {0, 0, 0, 1},
  }
end

local identity = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}

local known = {n = true, seed = true, vertices = true, variation = true, pose = true, noise = true, holes = true,
               params = true}

local function range_of(v, what)
  local n = math.tointeger(v)
  if n then return n, n end
  local lo, hi = type(v) == "table" and math.tointeger(v[1]), type(v) == "table" and math.tointeger(v[2])
  if lo and hi and lo <= hi then return lo, hi end
  error(string.format("bad option '%s' to 'population' (integer or {min, max} of integers expected)", what), 3)
end

local function preset_list()
  local list = {}
  for k in pairs(synth.presets) do list[#list + 1] = k end
  table.sort(list)
  return table.concat(list, ", ")
end

-- synth.population(preset [, opts]) -> dataset
function synth.population(preset_name, opts)
  local preset = synth.presets[preset_name]
  if not preset then
    error(string.format("unknown preset '%s' (known: %s)", tostring(preset_name), preset_list()), 2)
  end
  opts = opts or {}
  if type(opts) ~= "table" then error("bad argument #2 to 'population' (options table expected, got " .. type(opts) .. ")", 2) end
  for k in pairs(opts) do
    if not known[k] then error(string.format("bad option to 'population' (unknown option '%s')", tostring(k)), 2) end
  end
  local kind = kinds[preset.generator or "long_bone"]
  local names = kind.names
  -- given parameters: one table for every bone, or a list of tables, one per bone
  local given = opts.params
  if given ~= nil and type(given) ~= "table" then
    error("bad option 'params' to 'population' (a table of parameters, or a list of them, expected)", 2)
  end
  local per_bone = given ~= nil and #given > 0
  for _, t in ipairs(per_bone and given or {given}) do
    if type(t) ~= "table" then error("bad option 'params' to 'population' (a list of tables of parameters expected)", 2) end
    for k, v in pairs(t) do
      if type(k) ~= "string" or preset.mean[k] == nil then
        error(string.format("bad option 'params' to 'population' (unknown parameter '%s' (known: %s))", tostring(k),
                            table.concat(names, ", ")), 2)
      end
      if type(v) ~= "number" or v ~= v then
        error(string.format("bad option 'params' to 'population' (parameter '%s': number expected)", k), 2)
      end
    end
  end
  local n = opts.n or (per_bone and #given) or preset.n
  if math.type(n) ~= "integer" or n < 1 then error("bad option 'n' to 'population' (positive integer expected)", 2) end
  if per_bone and n ~= #given then
    error(string.format("bad option 'params' to 'population' (%d tables of parameters for %d bones)", #given, n), 2)
  end
  local seed = opts.seed or 1
  if math.type(seed) ~= "integer" then error("bad option 'seed' to 'population' (integer expected)", 2) end
  local vlo, vhi = range_of(opts.vertices or 20000, "vertices")
  local variation = opts.variation or 0.03
  if type(variation) ~= "number" then error("bad option 'variation' to 'population' (number expected)", 2) end
  local noise = opts.noise or 0
  if type(noise) ~= "number" or not (noise >= 0 and noise < math.huge) then
    error("bad option 'noise' to 'population' (sigma in mm expected)", 2)
  end
  local holes = opts.holes
  if holes == true then holes = {} end
  if type(holes) == "number" then holes = {count = holes} end
  if holes ~= nil and holes ~= false and type(holes) ~= "table" then
    error("bad option 'holes' to 'population' (true, a count or {count =, radius =} expected)", 2)
  end
  for k, v in pairs(holes or {}) do
    if (k ~= "count" and k ~= "radius") or type(v) ~= "number" then
      error(string.format("bad option 'holes' to 'population' (true, a count or {count =, radius =} expected, got key '%s')",
                          tostring(k)), 2)
    end
  end

  local C = {}
  for i = 1, #names do
    C[i] = {}
    for j = 1, #names do
      C[i][j] = correlation(preset, names[i], names[j]) * preset.sd[names[i]] * preset.sd[names[j]]
    end
  end
  local L = cholesky(C, #names)
  local rng = core.rng(seed)
  local samples = {}
  local width = #tostring(n)
  for i = 1, n do
    local p
    local fixed = per_bone and given[i] or given
    local free, mean, Lf = names, preset.mean, L
    if fixed and next(fixed) then free, mean, Lf = conditional(preset, names, C, fixed) end
    for _ = 1, 1000 do
      p = draw_params(mean, free, rng, Lf)
      for k, v in pairs(fixed or {}) do p[k] = v end
      if kind.valid(p) then break end
    end
    local nv = vlo == vhi and vlo or rng:integer(vlo, vhi)
    local clean, labels, landmarks = kind.make(preset, p, {vertices = nv, variation = variation, seed = rng:seed()})
    local m = clean:copy()
    if noise > 0 then core.noise(m, noise, rng:seed()) end
    if holes then
      local radius = holes.radius or kind.hole_radius(p)
      m = core.holes(m, {count = holes.count or 3, radius = radius, seed = rng:seed()})
    end
    local pose = identity
    if opts.pose then
      pose = random_pose(rng)
      m:transform(pose)
    end
    samples[i] = {name = string.format("%s-%0" .. width .. "d", preset_name, i), mesh = m, clean = clean,
                  pose = pose, params = p, labels = labels, landmarks = landmarks}
  end
  return dataset.new(samples)
end

return synth
