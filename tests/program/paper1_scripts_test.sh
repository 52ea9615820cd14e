#!/bin/sh
# paper1_scripts_test: the command line of scripts/paper1/*.lua, checked before anything is computed: -h and
# --help print the usage (exit 0); an unknown option or a wrong number of arguments prints it on stderr
# (exit 2); a results folder that cannot be made and a folder of scans that does not load say why (exit 1),
# without a Lua traceback.
#   usage: paper1_scripts_test.sh BONELAB SOURCE_DIR
set -u
BONELAB=$1
S=$2/scripts/paper1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect NAME STATUS TEXT -- command...: the exit status, and TEXT (a fixed string) in stdout or stderr;
# never a traceback
expect() {
  name=$1 status=$2 text=$3
  shift 4
  (cd "$tmp" && "$@") >"$tmp/out" 2>&1 </dev/null
  got=$?
  [ "$got" -eq "$status" ] || fail "$name: exit status $got, expected $status: $(cat "$tmp/out")"
  grep -qF -- "$text" "$tmp/out" || fail "$name: output lacks '$text': $(cat "$tmp/out")"
  if grep -q "stack traceback" "$tmp/out"; then fail "$name: a traceback: $(cat "$tmp/out")"; fi
}

: >"$tmp/file"
for s in chicken pig; do
  expect "$s --help" 0 "usage: bonelab scripts/paper1/$s.lua [RESULTS]" -- "$BONELAB" "$S/$s.lua" --help
  expect "$s -h" 0 "usage: bonelab scripts/paper1/$s.lua [RESULTS]" -- "$BONELAB" "$S/$s.lua" -h
  expect "$s unknown option" 2 "$s.lua: unknown option '--jobs'" -- "$BONELAB" "$S/$s.lua" --jobs 3
  expect "$s too many" 2 "$s.lua: too many arguments" -- "$BONELAB" "$S/$s.lua" a b
  expect "$s results in a file" 1 "$s.lua: cannot make folder '$tmp/file/paper1-$s': not a directory" -- "$BONELAB" "$S/$s.lua" "$tmp/file"
done
[ -e "$tmp/--help" ] && fail "--help made a results folder"
expect "scans --help" 0 "usage: bonelab scripts/paper1/scans.lua DIR [RESULTS]" -- "$BONELAB" "$S/scans.lua" --help
expect "scans without DIR" 2 "scans.lua: too few arguments" -- "$BONELAB" "$S/scans.lua"
expect "scans unknown option" 2 "scans.lua: unknown option '-n'" -- "$BONELAB" "$S/scans.lua" -n 3 dir
expect "scans missing folder" 1 "scans.lua: cannot load dataset '$tmp/none': no such file or directory" -- \
  "$BONELAB" "$S/scans.lua" "$tmp/none"
mkdir "$tmp/empty"
expect "scans empty folder" 1 "scans.lua: no scans (.stl, .ply, .obj, .off) in '$tmp/empty'" -- "$BONELAB" "$S/scans.lua" "$tmp/empty"
mkdir "$tmp/few" && echo 'assert(mesh.icosphere(10, 2):save(... .. "/a.stl"))' | "$BONELAB" - "$tmp/few" ||
  fail "cannot write a scan"
expect "scans too few samples" 1 "scans.lua: 1 samples in '$tmp/few': the grid needs at least 7" -- \
  "$BONELAB" "$S/scans.lua" "$tmp/few"

if [ "$failures" -ne 0 ]; then
  echo "$failures checks failed"
  exit 1
fi
echo "all checks passed"
