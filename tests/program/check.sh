# check.sh: the helpers of the shell tests of the program (cli_test.sh, interpreter_test.sh), sourced
# by them. A test sets BONELAB, calls the checks, and ends with checks_done.
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
unset BONELAB_INIT BONELAB_INIT_5_4

fail() {
  echo "FAIL: $1"
  failures=$((failures + 1))
}

# expect NAME STATUS STDOUT -- command...: runs the command, stdin from $tmp/in (empty unless set)
expect() {
  name=$1 status=$2 want=$3
  shift 4
  "$@" <"$tmp/in" >"$tmp/out" 2>"$tmp/err"
  got=$?
  [ "$got" -eq "$status" ] || fail "$name: exit status $got, expected $status; stderr: $(cat "$tmp/err")"
  [ "$(cat "$tmp/out")" = "$want" ] || fail "$name: stdout was '$(cat "$tmp/out")', expected '$want'"
}

# stderr_has NAME TEXT: the last command's error output contains TEXT (a fixed string)
stderr_has() {
  grep -qF -- "$2" "$tmp/err" || fail "$1: stderr lacks '$2': $(cat "$tmp/err")"
}

checks_done() {
  if [ "$failures" -ne 0 ]; then
    echo "$failures checks failed"
    exit 1
  fi
  echo "all checks passed"
}

: >"$tmp/in"
