#!/bin/sh
# fault_campaign_test: scripts/fault-campaign on its small grid, with 4 kills at random moments (seed 16):
# every rerun after a kill, a damaged folder, ulimit -f, a full tmpfs (where the machine allows one) and two
# runs at once ends with the tables of an uninterrupted run, and leaves no process, phase file, claim, log
# or temporary file behind. Issue 16, "Shown by".
#   usage: fault_campaign_test.sh BONELAB SOURCE
BONELAB=$1
SOURCE=$2
. "$(dirname "$0")/check.sh"
export BONELAB
sh "$SOURCE/scripts/fault-campaign" -k 4 -s 16 "$tmp/campaign" >"$tmp/out" 2>&1
status=$?
cat "$tmp/out"
[ "$status" -eq 0 ] || fail "fault-campaign: exit status $status"
grep -q "^ok: two runs at once on one folder$" "$tmp/out" || fail "fault-campaign did not run to its end"
checks_done
