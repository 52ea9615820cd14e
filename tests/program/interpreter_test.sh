#!/bin/sh
# interpreter_test: bonelab as a stand-alone Lua interpreter, case by case as Lua 5.4's own test of lua(1)
# (testes/main.lua) checks it: interpreter_test.sh BONELAB. The differences that are on purpose (the -v
# text, -h printing the usage, messages that start "bonelab:" whatever the program's path) are those of
# the man page's section THE INTERPRETER; cli_test.sh has the command line's other cases.
BONELAB=$1
. "$(dirname "$0")/check.sh"
unset LUA_PATH LUA_PATH_5_4 LUA_CPATH LUA_CPATH_5_4

# Standard input as the script
printf 'print(\n1, a\n)\n' >"$tmp/in"
expect "- reads stdin" 0 "$(printf '1\tnil')" -- "$BONELAB" -
printf 'print(arg[1])\n' >"$tmp/in"
expect "an option after - is an argument" 0 "-h" -- "$BONELAB" - -h

# The environment
echo 'print(X)' >"$tmp/x.lua"
: >"$tmp/in"
expect "BONELAB_INIT sees arg" 0 "3.2" -- env BONELAB_INIT='X = tonumber(arg[1])' "$BONELAB" "$tmp/x.lua" 3.2
expect "BONELAB_INIT_5_4 before BONELAB_INIT" 0 "10" -- \
  env BONELAB_INIT_5_4='X = 10' BONELAB_INIT='X = 3' "$BONELAB" "$tmp/x.lua"
expect "error in BONELAB_INIT" 1 "" -- env BONELAB_INIT="error('msg')" "$BONELAB" -e ''
stderr_has "error in BONELAB_INIT" "bonelab: BONELAB_INIT:1: msg"
expect "error in BONELAB_INIT_5_4" 1 "" -- env BONELAB_INIT_5_4="error('msg')" "$BONELAB" -e ''
stderr_has "error in BONELAB_INIT_5_4" "bonelab: BONELAB_INIT_5_4:1: msg"
expect "-E ignores BONELAB_INIT_5_4" 0 "nil" -- env BONELAB_INIT_5_4='X = 10' "$BONELAB" -E "$tmp/x.lua"
expect "LUA_PATH_5_4 before LUA_PATH" 0 "y" -- env LUA_PATH_5_4=y LUA_PATH=x "$BONELAB" -e 'print(package.path)'

# The global arg, as it is when the script starts
printf 'print(...)\n' >"$tmp/in"
expect "script arguments come from arg" 0 "100" -- "$BONELAB" -e 'arg[1] = 100' -
expect "arguments added to arg" 0 "$(printf 'a\tb')" -- "$BONELAB" -e 'arg[2] = "b"' - a
expect "arg that is not a table" 1 "" -- "$BONELAB" -e 'arg = 1' -
stderr_has "arg that is not a table" "bonelab: 'arg' is not a table"
cat >"$tmp/args.lua" <<'LUA'
assert(#arg == 3 and arg[1] == 'a' and arg[2] == 'b' and arg[3] == 'c')
assert(arg[-1] == '--' and arg[-2] == "-e " and arg[-3]:match("bonelab$"))
assert(arg[4] == nil and arg[-4] == nil)
local a, b, c = ...
assert(a == 'a' and b == 'b' and c == 'c')
print("ok")
LUA
: >"$tmp/in"
expect "arg with an empty -e and --" 0 "ok" -- "$BONELAB" "-e " -- "$tmp/args.lua" a b c

# The REPL off a terminal: prompts (_PROMPT, _PROMPT2, through tostring) and the lines read, as lua does;
# -i prints the version first
V=$("$BONELAB" -v)
printf 'y = 2\ny * 21\nfunction f()\nend\n' >"$tmp/in"
expect "-i < file prints the prompts and the lines" 0 "$V$(printf '\n> y = 2\n> y * 21\n42\n> function f()\n>> end\n> ')" -- \
  "$BONELAB" -E -e '' -i
printf '(6*2-6) -- ===\na =\n10\nprint(a)\na' >"$tmp/in"
expect "-i with empty prompts" 0 "$V$(printf '\n(6*2-6) -- ===\n6\na =\n10\nprint(a)\n10\na\n10')" -- \
  "$BONELAB" -e "_PROMPT='' _PROMPT2=''" -i
printf 'x = {\n}\n' >"$tmp/in"
expect "_PROMPT and _PROMPT2" 0 "$V$(printf '\nPx = {\nQ}\nP')" -- "$BONELAB" -e "_PROMPT='P' _PROMPT2='Q'" -i
printf ' --\na = 2\n' >"$tmp/in"
expect "a _PROMPT that is not a string" 0 "$V$(printf '\n1 --\n2a = 2\n3')" -- "$BONELAB" -e \
  'local C = 0; _PROMPT = setmetatable({}, {__tostring = function() C = C + 1; return C end})' -i
printf '1 + 1\n' >"$tmp/in"
expect "a _PROMPT whose __tostring fails" 0 "$V$(printf '\n> 1 + 1\n2\n> ')" -- "$BONELAB" -e \
  '_PROMPT = setmetatable({}, {__tostring = function() error("no prompt") end})' -i
stderr_has "a _PROMPT whose __tostring fails" "bonelab: (command line):1: no prompt"
printf '10\n' >"$tmp/in"
expect "error in print" 0 "$V$(printf '\n> 10\n> ')" -- "$BONELAB" -e 'print = nil' -i
stderr_has "error in print" "error calling 'print'"
printf "a = [[b\nc\nd\ne]]\n=a\n" >"$tmp/in"
expect "-i with a long string and =" 0 "$V$(printf '\na = [[b\nc\nd\ne]]\n=a\nb\nc\nd\ne')" -- \
  "$BONELAB" -e "_PROMPT='' _PROMPT2=''" -i

# Error objects
cat >"$tmp/errobj.lua" <<'LUA'
local m = setmetatable({x = 0}, {__tostring = function(x)
  return "line " .. tostring(debug.getinfo(4).currentline + x.x)
end})
error(m)
LUA
: >"$tmp/in"
expect "an error object with __tostring" 1 "" -- "$BONELAB" "$tmp/errobj.lua"
[ "$(cat "$tmp/err")" = "bonelab: line 4" ] || fail "an error object with __tostring: stderr '$(cat "$tmp/err")'"
expect "an error object without __tostring" 1 "" -- "$BONELAB" -e 'error{}'
stderr_has "an error object without __tostring" "bonelab: (error object is a table value)"

# The library's own behaviour inside bonelab: debug.debug, warnings, finalizers, os.exit
printf 'io.stderr:write(1000)\ncont\n' >"$tmp/in"
expect "debug.debug" 0 "" -- "$BONELAB" -e "require 'debug'.debug()"
[ "$(cat "$tmp/err")" = "lua_debug> 1000lua_debug> " ] || fail "debug.debug: stderr '$(cat "$tmp/err")'"
cat >"$tmp/warn.lua" <<'LUA'
warn("@off", "XXX", "@off")
warn("@off")
warn("@on", "YYY")
warn("@on")
warn("Z", "Z")
LUA
: >"$tmp/in"
expect "warnings under -W" 0 "" -- "$BONELAB" -W "$tmp/warn.lua"
[ "$(cat "$tmp/err")" = "$(printf 'Lua warning: @offXXX@off\nLua warning: ZZ')" ] || fail "-W: stderr '$(cat "$tmp/err")'"
expect "no warnings by default" 0 "" -- "$BONELAB" -e 'warn("XXX")'
[ -s "$tmp/err" ] && fail "no warnings by default: stderr '$(cat "$tmp/err")'"
cat >"$tmp/close.lua" <<'LUA'
local x <close> = setmetatable({}, {__close = function(_, err) assert(err == nil) print("ok") end})
local y <close> = setmetatable({}, {__close = function() print(120) end})
os.exit(true, true)
LUA
expect "os.exit closes the to-be-closed variables" 0 "$(printf '120\nok')" -- "$BONELAB" "$tmp/close.lua"
expect "os.exit(false, true)" 1 "" -- "$BONELAB" -e 'os.exit(false, true)'
[ -s "$tmp/err" ] && fail "os.exit(false, true): stderr '$(cat "$tmp/err")'"
printf '#!comment without a newline' >"$tmp/comment.lua"
expect "a first line comment" 0 "" -- "$BONELAB" "$tmp/comment.lua"
printf '#!comment\nprint(debug.getinfo(1).currentline)\n' >"$tmp/comment.lua"
expect "line numbers after a first line comment" 0 "2" -- "$BONELAB" "$tmp/comment.lua"

# Ctrl-C: SIGINT stops the running chunk as an error that pcall catches
# (the output file is emptied first, so that the wait below sees this program's output, not the last one's)
: >"$tmp/out"
"$BONELAB" -e 'pcall(function() print(12) io.stdout:flush() while true do end end) print(42)' >"$tmp/out" &
pid=$!
for _ in 1 2 3 4 5 6 7 8 9 10; do [ -s "$tmp/out" ] && break; sleep 0.2; done
kill -INT $pid
wait $pid
[ "$(cat "$tmp/out")" = "$(printf '12\n42')" ] || fail "SIGINT inside pcall: stdout '$(cat "$tmp/out")'"

checks_done
