#!/usr/bin/env bash
# A checkpoint written by one rank cannot be restarted on two: one clear
# message, a non-zero exit, and the run's monitor left as it was.
set -u
gyre=$1 mpirun=$2 prm=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$gyre" --set "Output/Directory=$work/run" --set "Time/Maximum steps=5" "$prm" > /dev/null || exit 1
cp run/monitor.csv monitor.before
"$mpirun" -np 2 "$gyre" --set "Output/Directory=$work/run" --restart "$prm" > stdout.txt 2> stderr.txt
status=$?
cat stderr.txt
if [ $status -eq 0 ]; then echo "FAIL: exit status 0"; exit 1; fi
if [ "$(grep -c '^gyre: error:' stderr.txt)" -ne 1 ]; then echo "FAIL: not one error message"; exit 1; fi
grep -q "another mesh, case or number of ranks (1 rank(s)" stderr.txt || { echo "FAIL: message"; exit 1; }
cmp -s run/monitor.csv monitor.before || { echo "FAIL: the monitor was changed"; exit 1; }
echo "OK: refused with status $status"
