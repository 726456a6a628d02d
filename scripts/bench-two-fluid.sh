#!/usr/bin/env bash
# Time per step of the two-fluid solver and its split, on the reference
# drum mesh (3840 core + 1280 crown = 5120 cells), glass beads at
# alpha_p = 0.44 under gravity, rotor/stator at 1.21 rad/s and sliding
# wall, one core.
#   scripts/bench-two-fluid.sh [steps]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh > /dev/null
steps=${1:-20}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for method in rotor-stator sliding-wall; do
  wall=wall
  [ $method = sliding-wall ] && wall=moving-wall
  cat > "$work/case.prm" <<PRM
set Dimension = 2
set Case      = two-fluid
subsection Mesh
  set Type = drum
end
subsection Rotor
  set Angular velocity = 1.21
end
subsection Flow
  set Rotation method     = $method
  set Boundary conditions = 0: $wall
end
subsection Particles
  set Initial volume fraction = 0.44
end
subsection Two-fluid
  set Gravity = 0, -9.81, 0
end
subsection Time
  set End time          = 100
  set Maximum steps     = $steps
  set Maximum time step = 0.01
end
subsection Linear solver
  set Tolerance = 1e-12
end
subsection Output
  set Directory = $work/out
  set Write VTU = false
end
PRM
  ./build/gyre "$work/case.prm" > "$work/log.txt"
  cells=$(sed -n 's/.*2D: \([0-9]*\) cells.*/\1/p' "$work/log.txt")
  total=$(awk -F'|' '/Total wallclock/{gsub(/[ s]/,"",$3); print $3}' "$work/log.txt")
  echo "$method: $cells cells, $steps steps, $(awk -v t=$total -v n=$steps 'BEGIN{printf "%.1f", 1000*t/n}') ms per step, $(awk -v t=$total -v n=$steps -v c=$cells 'BEGIN{printf "%.2f", 1e6*t/(n*c)}') us per cell-step"
  awk -F'|' 'NF >= 5 && $2 !~ /Section|Total/ && $3 ~ /[0-9]/ {gsub(/^ +| +$/,"",$2); gsub(/ /,"",$5); printf "  %-30s %s\n", $2, $5}' "$work/log.txt"
done
