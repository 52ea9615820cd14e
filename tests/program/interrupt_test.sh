#!/bin/sh
# interrupt_test: Ctrl-C (SIGINT) during ex:run, on worker processes and in the process itself, ends the
# program with the documented message "interrupted: STEP: N of M ... done and kept; run again to resume",
# exit status 1 and no traceback; a second run resumes from what was kept.
#   usage: interrupt_test.sh BONELAB SOURCE_DIR
BONELAB=$1
RUN=$2/tests/program/interrupt_run.lua
. "$(dirname "$0")/check.sh"

# interrupt NAME JOBS STEP: starts the run, waits until STEP has begun, sends SIGINT
interrupt() {
  name=$1 jobs=$2 step=$3
  dir="$tmp/$name"
  : >"$tmp/err"
  "$BONELAB" "$RUN" "$dir" "$jobs" >"$tmp/out" 2>"$tmp/err" &
  pid=$!
  # a step has begun when it printed its first line (plain lines: stderr is a file)
  for _ in $(seq 1 600); do grep -q "^$step " "$tmp/err" && break; sleep 0.1; done
  sleep 0.3
  kill -INT $pid
  wait $pid
  got=$?
  [ "$got" -eq 1 ] || fail "$name: exit status $got, expected 1: $(cat "$tmp/err")"
  [ -s "$tmp/out" ] && fail "$name: the run went on after SIGINT: $(cat "$tmp/out")"
  grep -q "stack traceback" "$tmp/err" && fail "$name: a traceback: $(cat "$tmp/err")"
  tail -n 1 "$tmp/err" | grep -Eq "^bonelab: interrupted: [a-z]+: [0-9]+ of [0-9]+ [a-z]+ done and kept; run again to resume$" ||
    fail "$name: the last line is not the interruption: $(cat "$tmp/err")"
  # resumed: what was kept is not computed again
  "$BONELAB" "$RUN" "$dir" "$jobs" >"$tmp/out" 2>"$tmp/err" || fail "$name: the second run failed: $(cat "$tmp/err")"
  grep -q "^run done$" "$tmp/out" || fail "$name: the second run: $(cat "$tmp/out")"
  computed=$(sed -n 's/^63 cells, \([0-9]*\) computed$/\1/p' "$tmp/out")
  [ -n "$computed" ] && [ "$computed" -le 60 ] || fail "$name: nothing was kept: $(cat "$tmp/out")"
}

interrupt workers 2 fits
interrupt in-process 0 fits
checks_done
