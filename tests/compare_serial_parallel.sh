#!/usr/bin/env bash
# The monitor series of a run on 2 ranks must equal the serial one to a
# relative tolerance (default 1e-10; the solver tolerance for implicit runs).
#   compare_serial_parallel.sh gyre mpirun case.prm [rel [abs [gyre options…]]]
set -euo pipefail
gyre=$1
mpirun=$2
prm=$3
tol=${4:-1e-10}
abs=${5:-1e-14}
shift $(( $# < 5 ? $# : 5 ))
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/serial" "$work/parallel"
(cd "$work/serial" && "$gyre" "$@" "$prm" | tail -n 3)
(cd "$work/parallel" && "$mpirun" -np 2 "$gyre" "$@" "$prm" | tail -n 3)
rows=$(wc -l < "$work/serial/output/monitor.csv")
# DROP_COLUMNS (a regular expression of column names, e.g. '^torque_')
# leaves columns out of the comparison: the ones that are zero up to the
# solvers' tolerance in that case, where no relative tolerance can hold.
for run in serial parallel; do
  awk -F, -v drop="${DROP_COLUMNS:-^$}" 'NR == 1 { for (i = 1; i <= NF; ++i) keep[i] = ($i !~ drop) }
    { line = ""; for (i = 1; i <= NF; ++i) if (keep[i]) line = line (line == "" ? "" : ",") $i; print line }' \
    "$work/$run/output/monitor.csv" > "$work/$run.csv"
done
echo "comparing $rows rows of monitor.csv (serial vs 2 ranks): $(head -n 1 "$work/serial.csv")"
numdiff -q -s ' \t\n,' -r "$tol" -a "$abs" "$work/serial.csv" "$work/parallel.csv"
echo "OK: equal to $tol relative"
