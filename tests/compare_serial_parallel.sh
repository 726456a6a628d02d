#!/usr/bin/env bash
# The monitor series (time, dt, mass, min, max) of a run on 2 ranks must
# equal the serial one to 1e-10 relative.
set -eu
gyre=$1
mpirun=$2
prm=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/serial" "$work/parallel"
(cd "$work/serial" && "$gyre" "$prm" | tail -n 3)
(cd "$work/parallel" && "$mpirun" -np 2 "$gyre" "$prm" | tail -n 3)
rows=$(wc -l < "$work/serial/output/monitor.csv")
echo "comparing $rows rows of monitor.csv (serial vs 2 ranks)"
numdiff -q -s ' \t\n,' -r 1e-10 -a 1e-14 "$work/serial/output/monitor.csv" "$work/parallel/output/monitor.csv"
echo "OK: equal to 1e-10 relative"
