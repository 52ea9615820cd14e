#!/bin/sh
# file_size_limit_test: under a file size limit (ulimit -f), a write past it fails like any other write
# error, with its reason ("file too large"), and leaves no temporary file; SIGXFSZ, which by default ends
# the process without a word (status 153), is ignored by the program and by the processes it starts (the
# experiment's workers are the same program). Issue 16, item 3.
#   usage: file_size_limit_test.sh BONELAB
BONELAB=$1
. "$(dirname "$0")/check.sh"

cat >"$tmp/save.lua" <<'LUA'
local dir = ...
local m = mesh.icosphere(5) -- 10242 vertices: far more than the limit below as STL, VTP or PNG
for _, name in ipairs{"x.stl", "x.ply", "x.vtp", "x.blm"} do
  local ok, err = m:save(dir .. "/" .. name)
  print(name, ok, err)
end
local f = assert(io.open(dir .. "/plain.txt", "w"))
local ok, err = f:write(string.rep("x", 100000))
if ok then ok, err = f:flush() end
print("io", ok, err)
f:close()
print("still running")
LUA
mkdir "$tmp/out1"
# 10 blocks of 512 bytes (of 1024 in some shells): 5 or 10 kB either way
( ulimit -f 10 && "$BONELAB" "$tmp/save.lua" "$tmp/out1" ) >"$tmp/out" 2>"$tmp/err"
status=$?
[ "$status" -eq 0 ] || fail "saves under ulimit -f 10: exit status $status, expected 0; stderr: $(cat "$tmp/err")"
for name in x.stl x.ply x.vtp x.blm; do
  grep -qF "$name	nil	cannot save mesh '$tmp/out1/$name': file too large" "$tmp/out" ||
    fail "$name: no 'file too large' in: $(cat "$tmp/out")"
  [ ! -e "$tmp/out1/$name" ] || fail "$name was written"
done
grep -q "^io	nil	.*[Ff]ile too large" "$tmp/out" || fail "io.write: no 'file too large' in: $(cat "$tmp/out")"
grep -q "^still running$" "$tmp/out" || fail "the script did not run to its end: $(cat "$tmp/out")"
left=$(ls -A "$tmp/out1" | grep '^\.' || true)
[ -z "$left" ] || fail "temporary files left behind: $left"

# A process the program starts has SIGXFSZ ignored too (an ignored signal stays ignored across exec):
# bit 25 of /proc/PID/status's SigIgn, 0x1000000.
if [ -r /proc/self/status ]; then
  expect "children inherit" 0 "ignored" -- "$BONELAB" -e '
    local p = io.popen("grep ^SigIgn: /proc/self/status")
    local mask = tonumber(p:read("l"):match("%x+$"), 16)
    p:close()
    print(mask & 0x1000000 ~= 0 and "ignored" or "not ignored")'
fi
checks_done
