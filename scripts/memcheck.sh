#!/usr/bin/env bash
# valgrind memcheck over a short two-fluid run with the rotor spinning and
# over a restart from its checkpoint (the settling drum of the MPI tests,
# rotor at 2 rad/s, 4 steps then 4 more). Fails on any memory error, and
# on a leak whose stack passes through Gyre's code (the MPI runtime's own
# allocations at MPI_Init are not Gyre's). About a minute.
#   bash scripts/memcheck.sh [path/to/gyre]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
gyre=${1:-$here/build/gyre}
case_prm=$here/tests/prm/mpi-two-fluid.prm
supp=/usr/share/openmpi/openmpi-valgrind.supp
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
status=0
run() {
  local name=$1
  shift
  local start=$(date +%s)
  valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=none --error-exitcode=3 \
    ${supp:+--suppressions=$supp} "$gyre" --set 'Rotor/Angular velocity=2' \
    --set 'Output/Interval=0.02' --set Output/Directory=out "$@" "$case_prm" > "$name.log" 2>&1 ||
    { echo "$name: memcheck found errors (or the run failed):"; grep -E '^==[0-9]+== (Invalid|Conditional|Use of|Syscall)|gyre: error' "$name.log" | head; status=1; }
  local errors=$(grep -o 'ERROR SUMMARY: [0-9]* errors' "$name.log" | tail -n 1)
  local ours=$(awk '/lost in loss record/ {block = ""; keep = 1} keep {block = block "\n" $0}
                    /^==[0-9]+== $/ {if (keep && block ~ /gyre::/) n++; keep = 0} END {print n + 0}' "$name.log")
  echo "$name: $errors; leaks through Gyre's code: $ours ($(($(date +%s) - start)) s)"
  [ "$ours" = 0 ] || status=1
}
[ -f "$supp" ] || supp=
run spinning --set 'Time/Maximum steps=4'
run restart --restart --set 'Time/Maximum steps=8'
grep -q '^restarted from' restart.log || { echo "restart: the run did not restart"; status=1; }
exit $status
