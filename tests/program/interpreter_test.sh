#!/bin/sh
# interpreter_test: bonelab as a stand-alone Lua interpreter, case by case as Lua 5.4's own test of lua(1)
# (testes/main.lua) checks it: interpreter_test.sh BONELAB. The differences that are on purpose (the -v
# text, -h printing the usage, messages that start "bonelab:" whatever the program's path) are those of
# the man page's section THE INTERPRETER; cli_test.sh has the command line's other cases.
BONELAB=$1
. "$(dirname "$0")/check.sh"
unset LUA_PATH LUA_PATH_5_4 LUA_CPATH LUA_CPATH_5_4

# Standard input as the script
: >"$tmp/in"
expect "- reads an empty stdin" 0 "" -- "$BONELAB" -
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
expect "LUA_CPATH_5_4 before LUA_CPATH" 0 "yacc" -- \
  env LUA_CPATH_5_4=yacc LUA_CPATH=x "$BONELAB" -e 'print(package.cpath)'
expect "-E ignores LUA_PATH" 0 "nil" -- env LUA_PATH=xxx "$BONELAB" -E -e 'print(package.path:find("xxx"))'
default=$("$BONELAB" -E -e 'io.write(package.path)')
expect ";; in LUA_PATH is the default path" 0 "a;$default;b" -- env LUA_PATH='a;;b' "$BONELAB" -e 'print(package.path)'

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
echo 'assert(arg) print("lib sees arg")' >"$tmp/needsarg.lua"
expect "arg is set before -l" 0 "lib sees arg" -- env LUA_PATH="$tmp/?.lua" "$BONELAB" -l needsarg -e ''
printf 'print(({...})[30])\n' >"$tmp/many.lua"
# shellcheck disable=SC2046
expect "thirty arguments" 0 "a30" -- "$BONELAB" "$tmp/many.lua" $(seq -f 'a%g' 1 30)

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

printf 'function f(x)\n  local y = [[\nline]]\n  return x + 1, y\nend\nreturn f(100)\n' >"$tmp/in"
expect "-i with a function over several lines" 0 \
  "$V$(printf '\nfunction f(x)\n  local y = [[\nline]]\n  return x + 1, y\nend\nreturn f(100)\n101\tline')" -- \
  "$BONELAB" -e "_PROMPT='' _PROMPT2=''" -i
: >"$tmp/in"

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
cat >"$tmp/gc.lua" <<'LUA'
u1 = setmetatable({}, {__gc = function() error("XYZ") end})
u2 = setmetatable({}, {__gc = function() error("ZYX") end})
LUA
expect "errors in finalizers are warnings" 0 "" -- "$BONELAB" -W "$tmp/gc.lua"
stderr_has "errors in finalizers are warnings" "ZYX)"
stderr_has "errors in finalizers are warnings" "XYZ)"
cat >"$tmp/order.lua" <<'LUA'
print("creating 1")
setmetatable({}, {__gc = function() print(1) end})
print("creating 2")
setmetatable({}, {__gc = function()
  print("2")
  print("creating 3")
  setmetatable({}, {__gc = function() print(3) end}) -- made after lua_close began: never finalized
  print(collectgarbage())
  os.exit(0, true)
end})
LUA
expect "finalizers at os.exit, in order" 0 "$(printf 'creating 1\ncreating 2\n2\ncreating 3\nnil\n1')" -- \
  "$BONELAB" -W "$tmp/order.lua"
printf 'io.output("%s/alo.txt"); io.write("alo")\n' "$tmp" >"$tmp/open.lua"
expect "an open file is flushed at exit" 0 "" -- "$BONELAB" "$tmp/open.lua"
[ "$(cat "$tmp/alo.txt")" = "alo" ] || fail "an open file is flushed at exit: '$(cat "$tmp/alo.txt")'"
expect "os.exit(true, true)" 0 "" -- "$BONELAB" -e 'os.exit(true, true)'
expect "os.exit(1, true)" 1 "" -- "$BONELAB" -e 'os.exit(1, true)'
[ -s "$tmp/err" ] && fail "os.exit(1, true): stderr '$(cat "$tmp/err")'"
expect "-v then -e" 0 "$V$(printf '\nhello')" -- "$BONELAB" -v -e "print'hello'"
printf '#!comment without a newline' >"$tmp/comment.lua"
expect "a first line comment" 0 "" -- "$BONELAB" "$tmp/comment.lua"
printf '#!comment\nprint(debug.getinfo(1).currentline)\n' >"$tmp/comment.lua"
expect "line numbers after a first line comment" 0 "2" -- "$BONELAB" "$tmp/comment.lua"

# Wrong command lines
for option in --- -Ex -vv -iv; do
  expect "option $option" 1 "" -- "$BONELAB" "$option"
  stderr_has "option $option" "bonelab: unrecognized option '$option'"
done
expect "-e without its argument" 1 "" -- "$BONELAB" -e
stderr_has "-e without its argument" "'-e' needs argument"
expect "-l without its argument" 1 "" -- "$BONELAB" -l
stderr_has "-l without its argument" "'-l' needs argument"
expect "-e with a syntax error" 1 "" -- "$BONELAB" -e a
stderr_has "-e with a syntax error" "syntax error"

# Ctrl-C: SIGINT stops the running chunk as an error that pcall catches
# (the output file is emptied first, so that the wait below sees this program's output, not the last one's)
: >"$tmp/out"
"$BONELAB" -e 'pcall(function() print(12) io.stdout:flush() while true do end end) print(42)' >"$tmp/out" &
pid=$!
for _ in 1 2 3 4 5 6 7 8 9 10; do [ -s "$tmp/out" ] && break; sleep 0.2; done
kill -INT $pid
wait $pid
[ "$(cat "$tmp/out")" = "$(printf '12\n42')" ] || fail "SIGINT inside pcall: stdout '$(cat "$tmp/out")'"

# ... and a chunk stuck in C code, which never reaches the hook, ends at the second one
: >"$tmp/out"
"$BONELAB" -e "print(15) io.stdout:flush() string.find(string.rep('a', 100000), '.*b')" >"$tmp/out" &
pid=$!
for _ in 1 2 3 4 5 6 7 8 9 10; do [ -s "$tmp/out" ] && break; sleep 0.2; done
sleep 0.5
kills=0
while kill -INT $pid 2>/dev/null && [ $kills -lt 20 ]; do
  kills=$((kills + 1))
  sleep 0.2
done
if kill -0 $pid 2>/dev/null; then
  kill -KILL $pid
  fail "SIGINT in C code: still running after $kills signals"
fi
wait $pid
[ $kills -ge 2 ] || fail "SIGINT in C code: ended after $kills signal(s), expected at least 2"

checks_done
