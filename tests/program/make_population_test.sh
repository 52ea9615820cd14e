#!/bin/sh
# make_population_test: scripts/make-population writes a folder that dataset.load reads back with its ground
# truth, and refuses bad arguments with a message and exit status 2.
#   usage: make_population_test.sh BONELAB SOURCE_DIR
set -u
BONELAB=$1
SRC=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "make_population_test: $*" >&2; exit 1; }
export BONELAB
# make PRESET FOLDER SEED FILE...: two bones written, as the script says, with each FILE in FOLDER
make() {
  preset=$1 to=$2 seed=$3
  shift 3
  "$SRC/scripts/make-population" "$preset" "$to" 2 "$seed" > "$dir/out" 2>&1 || fail "exit $?: $(cat "$dir/out")"
  grep -q "2 $preset bones written to $to" "$dir/out" || fail "unexpected output: $(cat "$dir/out")"
  for f in "$@"; do
    [ -s "$to/$f" ] || fail "missing $f in $to"
  done
}
make pig-femur "$dir/pig" 7 pig-femur-1.stl pig-femur-2.stl clean/pig-femur-1.stl params.csv manifest.csv
"$BONELAB" - "$dir/pig" <<'LUA' || fail "the folder does not load back"
local ds = assert(dataset.load(...))
assert(#ds == 2 and ds[1].name == "pig-femur-1", "two samples by name")
local L = ds[1].params.length
assert(L > 150 and L < 260, "a pig femur length: " .. tostring(L))
local r = ds[1].clean:check()
assert(r.closed and r.outward, "the clean bone is closed and outward")
LUA
# the human femur: its anatomy (landmarks.csv, and the labels of the clean bones) beside params.csv
make human-femur "$dir/femur" 3 landmarks.csv clean/human-femur-1.ply human-femur-1.stl params.csv
"$BONELAB" - "$dir/femur" <<'LUA' || fail "the femur folder does not load back"
local ds = assert(dataset.load(...))
assert(#ds == 2 and ds[2].name == "human-femur-2", "two femurs by name")
local L = ds[1].params.length
assert(L > 330 and L < 550, "a human femur length: " .. tostring(L))
local v = ds[1].landmarks.head_top
assert(v and v >= 1 and v <= #ds[1].clean, "the head top is a vertex of the clean femur")
assert(ds[1].labels and #ds[1].labels == #ds[1].clean and ds[1].labels[v] == 1, "the regions, the head top's the head")
LUA
"$SRC/scripts/make-population" dog "$dir/x" > "$dir/out" 2>&1
[ $? -eq 2 ] || fail "an unknown preset should exit 2"
grep -q "unknown preset dog (known: chicken-metatarsus, human-femur, pig-femur)" "$dir/out" || fail "message: $(cat "$dir/out")"
"$SRC/scripts/make-population" pig-femur "$dir/y" -3 > "$dir/out" 2>&1
[ $? -eq 2 ] || fail "a negative count should exit 2"
grep -q "n must be a positive integer, got -3" "$dir/out" || fail "message: $(cat "$dir/out")"
# counts are decimal: Lua's tonumber would read 0x10 as 16, 1e1 as 10
for c in 0x10 1e1 2.0 " 3" +3 0; do
  "$SRC/scripts/make-population" pig-femur "$dir/y" "$c" > "$dir/out" 2>&1
  [ $? -eq 2 ] || fail "the count '$c' should exit 2: $(cat "$dir/out")"
  grep -qF "n must be a positive integer, got $c" "$dir/out" && grep -q "^usage: scripts/make-population" "$dir/out" ||
    fail "the count '$c': $(cat "$dir/out")"
done
"$SRC/scripts/make-population" pig-femur "$dir/y" 2 0x1 > "$dir/out" 2>&1
[ $? -eq 2 ] && grep -qF "seed must be a positive integer, got 0x1" "$dir/out" || fail "the seed 0x1: $(cat "$dir/out")"
"$SRC/scripts/make-population" > "$dir/out" 2>&1
[ $? -eq 2 ] && grep -q usage "$dir/out" || fail "no arguments should print the usage and exit 2"
"$SRC/scripts/make-population" --help > "$dir/out" 2>&1 || fail "--help should exit 0"
grep -q "^usage: scripts/make-population PRESET DIR" "$dir/out" || fail "--help: $(cat "$dir/out")"
[ ! -e "$dir/x" ] && [ ! -e "$dir/y" ] || fail "a refused command line made a folder"
echo "make_population_test: ok"
