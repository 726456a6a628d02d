#!/usr/bin/env bash
# Run a shipped case file and check that it ended without an error and wrote
# its outputs (pipefail: a run that stops with an error after writing some
# output fails here).
#   run_short.sh gyre case.prm [gyre options, e.g. --set 'Time/End time=3']
set -euo pipefail
gyre=$1
prm=$2
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$gyre" "$@" "$prm" | tail -n 15
dir=$(find . -name solution.pvd -printf '%h\n' | head -n 1)
test -n "$dir" && test -s "$dir/monitor.csv" && test -s "$dir/parameters.prm"
grep -q 'part="1"' "$dir/solution.pvd"
echo "OK: $(wc -l < "$dir/monitor.csv") monitor rows, $(grep -c DataSet "$dir/solution.pvd") VTU records in $dir"
