#!/usr/bin/env bash
# A run stopped after N steps and restarted from its checkpoint must give
# the monitor series of the uninterrupted run: to the relative and absolute
# tolerances given, or exactly when both are 0. The runs use `ranks` MPI
# ranks (1: serial). Further arguments are --set overrides for all runs.
#   restart_matches_uninterrupted.sh gyre mpirun ranks case.prm N rel abs [--set 'K=V' ...]
set -euo pipefail
gyre=$1 mpirun=$2 ranks=$3 prm=$4 steps=$5 rel=$6 abs=$7
shift 7
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {
  if [ "$ranks" = 1 ]; then "$gyre" "$@"; else "$mpirun" -np "$ranks" "$gyre" "$@"; fi
}
cd "$work"
run "$@" --set "Output/Directory=$work/whole" "$prm" > whole.log
grep "^step" whole.log | tail -n 1 || true
run "$@" --set "Output/Directory=$work/parts" --set "Time/Maximum steps=$steps" "$prm" > parts.log
grep "^step" parts.log | tail -n 1 || true
cat parts/checkpoint/info
run "$@" --set "Output/Directory=$work/parts" --restart "$prm" > restart.log
grep "restarted from" restart.log
grep -q "restarted from .* at step $steps," restart.log
rows=$(wc -l < whole/monitor.csv)
if [ "$rows" -ne "$(wc -l < parts/monitor.csv)" ]; then
  echo "FAIL: $rows monitor rows uninterrupted, $(wc -l < parts/monitor.csv) restarted"; exit 1
fi
if [ "$rows" -le $((steps + 2)) ]; then echo "FAIL: nothing run after step $steps"; exit 1; fi
# Every file the restarted collection lists exists.
for f in $(sed -n 's/.*file="\([^"]*\)".*/\1/p' parts/solution.pvd 2>/dev/null); do
  [ -f "parts/$f" ] || { echo "FAIL: solution.pvd lists a missing $f"; exit 1; }
done
if [ "$rel" = 0 ] && [ "$abs" = 0 ]; then
  cmp whole/monitor.csv parts/monitor.csv
  echo "OK: $rows monitor rows, restarted at step $steps, identical"
else
  numdiff -q -s ' \t\n,' -r "$rel" -a "$abs" whole/monitor.csv parts/monitor.csv
  echo "OK: $rows monitor rows, restarted at step $steps, equal to $rel relative ($abs absolute)"
fi
