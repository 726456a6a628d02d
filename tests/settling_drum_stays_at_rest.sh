#!/usr/bin/env bash
# A bed at rest runs for as long as asked: the settling drum run on to 30 s
# settles and stays settled (doc/verification/v4-two-fluid.md). Its
# freeboard empties to α_p ~ 1e-35 and below; there the particles' momentum
# and q2p equations keep the residual volume fraction (1e-6) as mass. (With
# 1e-8 and the α_p part of the particle-pressure force alone, q2p and U_p
# ran away in those cells near 19.9 s; with the whole force, the default,
# that run stays at rest to 30 s too.) A second run checks that a run going
# faster than its Two-fluid/Diverging speed factor allows stops, says so and
# keeps its checkpoint.
#   settling_drum_stays_at_rest.sh gyre case.prm [end time]
set -u
gyre=$1
prm=$2
end=${3:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
run() {
  "$gyre" --set "Time/End time=$end" --set Output/Directory=$1 --set 'Output/Write VTU=false' \
    --set 'Output/Interval=1' "${@:2}" "$prm" > $1.txt 2>&1
}
run rest
status=$?
grep '^gyre: error' rest.txt
[ $status -eq 0 ] || { echo "FAIL: the settled drum did not reach t = $end s"; exit 1; }
# monitor.csv: 2 time, 5 particle mass, 9 max q2p, 11 max |U_p|, 12 max packed |U_p|
awk -F, -v end="$end" 'NR == 2 { m0 = $5 }
  NR > 1 { if ($11 > u) u = $11; if ($2 > 10 && $9 > q) q = $9; t = $2; m = $5; p = $12 }
  END {
    dm = (m - m0) / m0; if (dm < 0) dm = -dm
    printf "t = %g s: largest |U_p| %g m/s, largest q2p after 10 s %g m2/s2, packed |U_p| at the end %g m/s, particle mass change %g\n", t, u, q, p, dm
    ok = t >= end - 1e-9 && u < 2 && q < 0.05 && p < 0.01 && dm < 1e-10
    if (!ok) { print "FAIL: not at rest (bounds: |U_p| < 2, q2p < 0.05, packed |U_p| < 0.01, mass 1e-10)"; exit 1 }
  }' rest/monitor.csv || exit 1

# The divergence check itself, deterministically: a speed factor of 0.3
# (0.54 m/s here) stops the beads' first fall.
"$gyre" --set 'Time/End time=2' --set Output/Directory=slow --set 'Output/Write VTU=false' \
  --set 'Output/Interval=0.05' --set 'Two-fluid/Diverging speed factor=0.3' "$prm" > slow.txt 2>&1
status=$?
grep '^gyre: error' slow.txt
[ $status -ne 0 ] || { echo "FAIL: a speed factor of 0.3 did not stop the run"; exit 1; }
grep -q '^gyre: error: the two-fluid run diverges at step [0-9]*, t = ' slow.txt ||
  { echo "FAIL: not stopped as diverging"; exit 1; }
[ -f slow/checkpoint/info ] || { echo "FAIL: no checkpoint kept"; exit 1; }
echo "OK: at rest for $end s; the divergence stop keeps the checkpoint of $(head -n 2 slow/checkpoint/info | tr '\n' ' ')"
