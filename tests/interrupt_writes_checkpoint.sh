#!/usr/bin/env bash
# SIGINT or SIGTERM stops a run after the step under way, with a
# checkpoint, one message that says where it is, and a non-zero exit; the
# restart goes on from it. A second signal stops the run at once.
#   interrupt_writes_checkpoint.sh gyre mpirun ranks SIGNAL case.prm
set -u
gyre=$1 mpirun=$2 ranks=$3 signal=$4 prm=$5
work=$(mktemp -d)
pid=
trap '[ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"
run() {
  if [ "$ranks" = 1 ]; then "$gyre" "$@"; else "$mpirun" -np "$ranks" "$gyre" "$@"; fi
}
# The processes of the ranks: the run itself, or mpirun's children.
ranks_of() {
  if [ "$ranks" = 1 ]; then echo "$1"; else pgrep -P "$1"; fi
}
start() {
  local args=(--set "Output/Directory=$work/run" --set "Time/End time=1e6"
              --set "Output/Progress interval=0" --set "Output/Interval=0" "$prm")
  # Started directly, not through a function: $! must be gyre or mpirun.
  if [ "$ranks" = 1 ]; then
    "$gyre" "${args[@]}" > stdout.txt 2> stderr.txt &
  else
    "$mpirun" -np "$ranks" "$gyre" "${args[@]}" > stdout.txt 2> stderr.txt &
  fi
  pid=$!
  for _ in $(seq 1 600); do
    [ "$(grep -c '^step' stdout.txt)" -ge 3 ] && return 0
    sleep 0.1
  done
  echo "FAIL: the run did not start"; cat stderr.txt; exit 1
}
fail() { echo "FAIL: $1"; cat stdout.txt | tail -n 3; cat stderr.txt; exit 1; }

# One signal: the step finishes, the checkpoint is written.
start
kill -s "$signal" $(ranks_of "$pid")
wait "$pid"
status=$?
pid=
[ $status -ne 0 ] || fail "exit status 0"
[ "$(grep -c '^gyre: error:' stderr.txt)" -eq 1 ] || fail "not one error message"
grep -Eq "^gyre: error: stopped by SIG$signal after step [0-9]+, t = .* its checkpoint is in $work/run/checkpoint" \
  stderr.txt || fail "message"
stopped=$(sed -n 's/.*stopped by [A-Z]* after step \([0-9]*\),.*/\1/p' stderr.txt)
grep -qx "step $stopped" run/checkpoint/info || fail "checkpoint/info is not of step $stopped"
echo "stopped by $signal after step $stopped, status $status"
run --set "Output/Directory=$work/run" --set "Time/Maximum steps=$((stopped + 2))" --restart "$prm" \
  > restart.txt 2>&1 || { cat restart.txt; fail "the restart failed"; }
grep -q "restarted from .* at step $stopped," restart.txt || fail "not restarted from step $stopped"

# Two signals: stopped at once, without waiting for the step.
rm -rf run
start
targets=$(ranks_of "$pid")
kill -s "$signal" $targets
kill -s "$signal" $targets
for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$pid" 2>/dev/null && fail "still running 10 s after the second signal"
wait "$pid"
status=$?
pid=
[ $status -ne 0 ] || fail "exit status 0 after two signals"
echo "OK: two signals stopped the run at once (status $status)"
