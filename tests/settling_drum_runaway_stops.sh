#!/usr/bin/env bash
# The settling drum run on to 30 s meets a runaway of q2p in nearly empty
# cells of its freeboard at 9.1 s (doc/verification/v4-two-fluid.md): the
# run must stop there as diverging, saying so, with its last checkpoint.
# Before, a q2p solve whose target was relative to |b| alone, and then a
# particle-momentum ILU kept over ten steps, failed first with a solver
# message; with those fixed and no divergence check, the run passed through
# the runaway (q2p 4e4 m2/s2, |U_p| 137 m/s) and two more. Once what holds
# agitation down where the particles are nearly absent is settled, this
# test becomes "runs 30 s".
#   settling_drum_runaway_stops.sh gyre case.prm [end time]
set -u
gyre=$1
prm=$2
end=${3:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$gyre" --set "Time/End time=$end" --set Output/Directory=out --set 'Output/Write VTU=false' \
  --set 'Output/Interval=1' "$prm" > log.txt 2>&1
status=$?
grep '^gyre: error' log.txt
[ $status -ne 0 ] || { echo "FAIL: the run went to t = $end s (update this test?)"; exit 1; }
grep -q '^gyre: error: the two-fluid run diverges at step [0-9]*, t = ' log.txt ||
  { echo "FAIL: not stopped as diverging"; exit 1; }
[ -f out/checkpoint/info ] || { echo "FAIL: no checkpoint kept"; exit 1; }
echo "OK: stopped as diverging; checkpoint of $(head -n 2 out/checkpoint/info | tr '\n' ' ')"
