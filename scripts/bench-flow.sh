#!/usr/bin/env bash
# Time per step of the incompressible flow (the two-fluid step with the gas
# alone) and its split (momentum prediction, rotation + interface rebuild,
# pressure with the flux correction, velocity correction) for Couette flow at
# about 5 000 and 80 000 cells, rotor/stator and sliding wall, one core.
#   scripts/bench-flow.sh [steps]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh > /dev/null
steps=${1:-10}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-13s %7s %6s %10s %11s %11s %11s %11s %11s\n' method cells steps "ms/step" prediction rebuild pressure correction "us/cell-step"
for refinement in 0 2; do
  for method in rotor-stator sliding-wall; do
    sed -e "s/^  set Rotor cells around .*/  set Rotor cells around  = 224/" \
        -e "s/^  set Stator cells around .*/  set Stator cells around = 192/" \
        -e "s/^  set Rotor radial cells .*/  set Rotor radial cells  = 12/" \
        -e "s/^  set Stator radial cells .*/  set Stator radial cells = 12/" \
        -e "s/^  set Refinements .*/  set Refinements         = $refinement/" \
        -e "s/^  set End time = .*/  set End time = 15\n  set Maximum steps = $steps/" \
        -e "s|^  set Directory = .*|  set Directory = $work/out|" \
        -e "s/^  set Interval .*/  set Write VTU = false/" prm/couette/$method.prm > "$work/case.prm"
    ./build/gyre "$work/case.prm" > "$work/log.txt"
    cells=$(sed -n 's/.*2D: \([0-9]*\) stator + \([0-9]*\) rotor.*/\1 \2/p' "$work/log.txt" | awk '{print $1+$2}')
    total=$(awk -F'|' '/Total wallclock/{gsub(/[ s]/,"",$3); print $3}' "$work/log.txt")
    part() { awk -F'|' -v name="$1" '$2 ~ name {gsub(/[ s]/,"",$4); print $4}' "$work/log.txt"; }
    pred=$(part "prediction"); rot=$(part "rotation"); pres=$(part "pressure"); corr=$(part "velocity correction")
    awk -v m=$method -v c=$cells -v n=$steps -v t=$total -v a=$pred -v b=$rot -v p=$pres -v q=$corr 'BEGIN{
      s = a + b + p + q; printf "%-13s %7d %6d %10.1f %10.1f%% %10.1f%% %10.1f%% %10.1f%% %11.2f\n", m, c, n, 1000*s/n, 100*a/s, 100*b/s, 100*p/s, 100*q/s, 1e6*s/(n*c)}'
  done
done
