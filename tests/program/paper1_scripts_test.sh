#!/bin/sh
# paper1_scripts_test: the command line of scripts/paper1/*.lua, checked before anything is computed: -h and
# --help print the usage (exit 0); an unknown option or a wrong number of arguments prints it on stderr
# (exit 2); a results folder that cannot be made or written in and a folder of scans that does not load say
# why (exit 1), without a Lua traceback.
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

# a results folder that exists but cannot be written in: found by args.folder, before the experiment. Root
# is not bound by permissions, so as root the scripts run as nobody (setpriv), or the check is skipped.
mkdir "$tmp/seven" && echo 'for i = 1, 7 do assert(mesh.icosphere(10, 1):save(... .. "/s" .. i .. ".stl")) end' |
  "$BONELAB" - "$tmp/seven" || fail "cannot write the scans"
mkdir -p "$tmp/ro/paper1-chicken" "$tmp/ro/paper1-pig" "$tmp/ro/paper1-scans-seven"
chmod 555 "$tmp/ro"/paper1-*
chmod 755 "$tmp"
as=
if [ "$(id -u)" -eq 0 ]; then
  as="setpriv --reuid=65534 --regid=65534 --clear-groups"
  command -v setpriv >/dev/null && $as "$BONELAB" "$S/pig.lua" --help >/dev/null 2>&1 || as=skip
fi
if [ "$as" = skip ]; then
  echo "skipped: a folder that cannot be written in (root, and setpriv cannot run bonelab as nobody)"
else
  for s in chicken pig; do
    expect "$s results not writable" 1 "$s.lua: cannot write in '$tmp/ro/paper1-$s': permission denied" -- \
      $as "$BONELAB" "$S/$s.lua" "$tmp/ro"
  done
  expect "scans results not writable" 1 "scans.lua: cannot write in '$tmp/ro/paper1-scans-seven': permission denied" -- \
    $as "$BONELAB" "$S/scans.lua" "$tmp/seven" "$tmp/ro"
fi
# a folder that can be written in is left as it was
expect "args.folder" 0 "$tmp/made/here" -- "$BONELAB" -e "print(dofile('$S/args.lua').folder('x.lua', '$tmp/made/here'))"
[ -z "$(ls -A "$tmp/made/here")" ] || fail "args.folder left a file: $(ls -A "$tmp/made/here")"

if [ "$failures" -ne 0 ]; then
  echo "$failures checks failed"
  exit 1
fi
echo "all checks passed"
