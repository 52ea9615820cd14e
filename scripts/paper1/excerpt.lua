-- scripts/paper1/excerpt.lua [RESULTS]: prints the README's excerpt of the chicken experiment's tables from
-- what scripts/paper1/chicken.lua wrote to RESULTS/paper1-chicken/tables/ (default: results/): the header
-- rows and the rows of bones 1, 7, 8, 10 and 13 of Table 1 (maximum deviation), its Average row, and the
-- Average rows of Table 2 (95% deviation) on every bone and leave-one-out; Table 1's warnings (the fits'
-- guard, the same under every table of the grid) follow its rows. The README's excerpt is this output, and tests/program/readme_excerpt_test.sh fails when
-- they differ:
--   build/src/bonelab scripts/paper1/chicken.lua && build/src/bonelab scripts/paper1/excerpt.lua
local args = dofile(arg[0]:match("^(.*/)") .. "args.lua")

local root = args.parse("excerpt.lua [RESULTS]", "The README's excerpt of Tables 1 and 2 of scripts/paper1/chicken.lua, " ..
                        "from RESULTS/paper1-chicken/tables (default: results/).", 0, 1)
local dir = (root or "results") .. "/paper1-chicken/tables/"

-- The table's rows ("| label | ... |" lines) by label, in order, and its warning lines.
local function read(name)
  local path = dir .. name
  local f, err = io.open(path, "rb")
  if not f then args.fail("excerpt.lua", string.format("cannot read '%s': %s (run scripts/paper1/chicken.lua first)", path, err)) end
  local rows, order, warnings = {}, {}, {}
  for line in f:lines() do
    local label = line:match("^| ([^|]-)%s*|")
    if label then
      rows[label] = line
      order[#order + 1] = line
    elseif line:match("^warning: ") then
      warnings[#warnings + 1] = line
    end
  end
  f:close()
  return rows, order, warnings
end

local function indented(lines) for _, l in ipairs(lines) do print("    " .. l) end end

local t1, order, w1 = read("table1-max.md")
local rows = {}
for r = 1, 6 do rows[r] = order[r] end -- the model labels, the rule and the four header rows
for _, label in ipairs {"bone1", "bone7", "bone8", "bone10", "bone13", "Average"} do
  rows[#rows + 1] = t1[label] or args.fail("excerpt.lua", "table1-max.md has no row '" .. label .. "'")
end
indented(rows)
indented(w1)
print()
local t2 = read("table2-p95.md")
local l2 = read("table2-p95-loo.md")
-- the leave-one-out Average row is labelled as such, in the same width
local loo = l2.Average:gsub("^| Average(%s*)|", function(pad) return "| Average, loo" .. pad:sub(6) .. "|" end)
indented({t2.Average, loo})
