-- render_spec: the bonelab.render module (experiment.render): a PNG of a mesh, axis ticks, and misuse.
local helper = dofile(arg[0]:match("^(.*/)") .. "../helper.lua")
local render = require "bonelab.render"
local mesh = require "bonelab".mesh
local checkerr = helper.checkerr

local m = mesh.box(1, 2, 3)
local dir = helper.tmpdir()
local path = dir .. "/box.png"

-- a picture, in two views with a colour bar over per-vertex values
assert(render.png(m, path, {width = 320, height = 200, values = {1, 2, 3, 4, 5, 6, 7, 8},
                           views = {{right = {1, 0, 0}, up = {0, 0, 1}, label = "front"},
                                    {right = {0, 1, 0}, up = {0, 0, 1}, label = "side"}}}))
assert(helper.read(path):sub(1, 8) == "\137PNG\r\n\26\n")
local ticks, decimals = render.ticks(0, 1)
assert(#ticks >= 2 and ticks[1] == 0 and ticks[#ticks] == 1 and decimals >= 0)

-- misuse: a view's axis was checked as argument #7 or #8, its place on the stack
checkerr("bad argument #3 to 'png' (option 'views': view 1: up: item 3 is not a finite number)",
         function() return render.png(m, path, {views = {{right = {1, 0, 0}, up = {0, 1}}}}) end)
checkerr("bad argument #3 to 'png' (option 'views': view 2: right: table of 3 numbers expected, got nil)",
         function() return render.png(m, path, {views = {{right = {1, 0, 0}, up = {0, 0, 1}}, {up = {0, 0, 1}}}}) end)
-- the range is read as mesh:save reads it
checkerr("bad argument #3 to 'png' (option 'range': min must be below max)",
         function() return render.png(m, path, {range = {1, 1}}) end)
checkerr("bad argument #3 to 'png' (option 'range': item 2 is not a finite number)",
         function() return render.png(m, path, {range = {0, 1 / 0}}) end)
checkerr("option 'values': 2 values for a mesh of 8 vertices", render.png, m, path, {values = {1, 2}})
checkerr("bad argument #3 to 'png' (option 'values': item 3 is not a number)",
         function() return render.png(m, path, {values = {1, 2, "x", 4, 5, 6, 7, 8}}) end)
checkerr("unknown option 'colour'", render.png, m, path, {colour = true})

os.execute("rm -rf '" .. dir .. "'")
