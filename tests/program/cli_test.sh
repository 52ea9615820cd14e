#!/bin/sh
# cli_test: the command line of bonelab, as lua(1) has it: cli_test.sh BONELAB.
# Each check runs the program and compares its output, error output and exit status with what lua does.
BONELAB=$1
. "$(dirname "$0")/check.sh"
cat >"$tmp/args.lua" <<'LUA'
print(#arg, arg[0]:match("args.lua$") ~= nil, arg[1], arg[2], select("#", ...), ...)
LUA
echo 'print(arg[-4] == arg[-4]:match(".*bonelab$"), arg[-3], arg[-2], arg[-1])' >"$tmp/neg.lua"
expect "script with arguments" 0 "$(printf '2\ttrue\ta\tb c\t2\ta\tb c')" -- "$BONELAB" "$tmp/args.lua" a "b c"
expect "negative indices" 0 "$(printf 'true\t-e\tx=1\t-W')" -- "$BONELAB" -e x=1 -W "$tmp/neg.lua"
expect "arg without a script" 0 "$(printf '%s\t-e' "$BONELAB")" -- "$BONELAB" -e 'print(arg[0], arg[1])'

expect "-e in order" 0 "$(printf '1\n3')" -- "$BONELAB" -e 'print(1)' -e 'x = 3' -e 'print(x)'
expect "-e attached" 0 "5" -- "$BONELAB" '-eprint(5)'
expect "-e without argument" 1 "" -- "$BONELAB" -e
stderr_has "-e without argument" "bonelab: '-e' needs argument"
stderr_has "-e without argument" "usage: bonelab"

mkdir -p "$tmp/lib"
echo 'return {answer = 42}' >"$tmp/lib/mymod.lua"
expect "-l mod" 0 "42" -- env LUA_PATH="$tmp/lib/?.lua" "$BONELAB" -l mymod -e 'print(mymod.answer)'
expect "-l g=mod" 0 "42	nil" -- env LUA_PATH="$tmp/lib/?.lua" "$BONELAB" -l g=mymod -e 'print(g.answer, mymod)'
expect "-l a bonelab module" 0 "true" -- "$BONELAB" -l m=bonelab.mesh -e 'print(m == mesh)'
expect "-l missing" 1 "" -- "$BONELAB" -l no_such_module
stderr_has "-l missing" "module 'no_such_module' not found"

expect "-v" 0 "bonelab 0.1.0 (Lua 5.4)" -- "$BONELAB" -v
expect "-h" 0 "$("$BONELAB" --help)" -- "$BONELAB" -h
"$BONELAB" -h | grep -q '^usage: bonelab \[options\] \[script \[args\]\]$' || fail "-h: no usage line"
"$BONELAB" -h | grep -q -- '-l g=mod' || fail "-h: no -l g=mod"
expect "unknown option" 1 "" -- "$BONELAB" -x
stderr_has "unknown option" "bonelab: unrecognized option '-x'"
expect "-- ends options" 0 "$(printf '1\ttrue\t-v\tnil\t1\t-v')" -- "$BONELAB" -- "$tmp/args.lua" -v

echo 'print("from stdin", ...)' >"$tmp/in"
expect "- is stdin" 0 "$(printf 'from stdin\tx\ty')" -- "$BONELAB" - x y
expect "piped stdin runs silently" 0 "from stdin" -- "$BONELAB"
printf 'x = 6\nprint(x * 7)\n' >"$tmp/in"
expect "piped stdin is one chunk" 0 "42" -- "$BONELAB"
printf 'print("s")\n' >"$tmp/s.lua"
printf 'y = 2\ny * 21\n' >"$tmp/in"
expect "-i runs the REPL after the script" 0 "$(printf 'bonelab 0.1.0 (Lua 5.4)\ns\n> y = 2\n> y * 21\n42\n> ')" -- "$BONELAB" -i "$tmp/s.lua"
: >"$tmp/in"

printf 'local function f()\n  error("deep trouble")\nend\nf()\n' >"$tmp/err.lua"
expect "error exit status" 1 "" -- "$BONELAB" "$tmp/err.lua"
[ "$(head -n 1 "$tmp/err")" = "bonelab: $tmp/err.lua:2: deep trouble" ] || fail "error message: $(head -n 1 "$tmp/err")"
[ "$(sed -n 2p "$tmp/err")" = "stack traceback:" ] || fail "error traceback: $(cat "$tmp/err")"
stderr_has "error traceback" "err.lua:4: in main chunk"
expect "error in -e" 1 "" -- "$BONELAB" -e 'error("e-boom")'
stderr_has "error in -e" "bonelab: (command line):1: e-boom"
expect "error object" 1 "" -- "$BONELAB" -e 'error({})'
stderr_has "error object" "bonelab: (error object is a table value)"
printf 'x = = 1\n' >"$tmp/syntax.lua"
expect "syntax error" 1 "" -- "$BONELAB" "$tmp/syntax.lua"
stderr_has "syntax error" "bonelab: $tmp/syntax.lua:1: unexpected symbol near '='"
expect "missing script" 1 "" -- "$BONELAB" "$tmp/none.lua"
stderr_has "missing script" "bonelab: cannot open $tmp/none.lua"
expect "os.exit" 3 "" -- "$BONELAB" -e 'os.exit(3)'
if [ -c /dev/full ]; then
  "$BONELAB" -e 'print("a table")' >/dev/full 2>"$tmp/err"
  [ $? -eq 1 ] || fail "stdout on a full disk: exit status 0"
  stderr_has "stdout on a full disk" "bonelab: cannot write standard output"
  "$BONELAB" -e 'io.write("x") os.exit(0)' >/dev/full 2>"$tmp/err"
  [ $? -eq 1 ] || fail "stdout on a full disk, os.exit: exit status 0"
  stderr_has "stdout on a full disk, os.exit" "bonelab: cannot write standard output: no space left on device"
fi
expect "error stops the options" 1 "" -- "$BONELAB" -e 'error("first")' -e 'print("never")'

expect "modules are globals and require" 0 "true	true" -- "$BONELAB" -e \
  'local b = require "bonelab"; local all = true; for k, v in pairs(b) do all = all and _G[k] == v end; print(all, b.help == help)'
expect "BONELAB_INIT" 0 "7" -- env BONELAB_INIT='z = 7' "$BONELAB" -e 'print(z)'
echo 'w = 8' >"$tmp/init.lua"
expect "BONELAB_INIT @file" 0 "8" -- env BONELAB_INIT="@$tmp/init.lua" "$BONELAB" -e 'print(w)'
expect "-E ignores BONELAB_INIT" 0 "nil" -- env BONELAB_INIT='z = 7' "$BONELAB" -E -e 'print(z)'

checks_done
