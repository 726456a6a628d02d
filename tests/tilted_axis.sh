#!/usr/bin/env bash
# The same case about the z axis through the origin and about another axis,
# with gravity and the initial bed turned with it: every monitor column
# (masses, extremes, speeds, torques about the axis) is frame-invariant, so
# the two runs must agree to the solver tolerance `rel`.
#   tilted_axis.sh gyre mpirun case.prm steps rel "ox, oy, oz" "ex, ey, ez" [gyre options…]
# The case's initial volume fraction must be an expression of z alone and
# its gravity along -z.
set -euo pipefail
gyre=$1
mpirun=$2
prm=$3
steps=$4
rel=$5
origin=$6
direction=$7
shift 7
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
alpha=$(sed -n 's/^ *set Initial volume fraction *= *//p' "$prm" | sed 's/ *#.*//')
gravity=$(sed -n 's/^ *set Gravity *= *//p' "$prm" | sed 's/ *#.*//')
for a in "$@"; do # the options may set them
  case "$a" in
    "Particles/Initial volume fraction="*) alpha=${a#*=} ;;
    "Two-fluid/Gravity="*) gravity=${a#*=} ;;
  esac
done
[ -n "$alpha" ] && [ -n "$gravity" ] || { echo "no Initial volume fraction or Gravity in $prm"; exit 1; }
# z' = e.(x - o), the height along the new axis, and gravity along -e.
read -r axial tilted_gravity < <(python3 - "$origin" "$direction" "$gravity" <<'PY'
import math, sys
o = [float(v) for v in sys.argv[1].split(',')]
e = [float(v) for v in sys.argv[2].split(',')]
g = [float(v) for v in sys.argv[3].split(',')]
assert g[0] == 0 and g[1] == 0, "gravity must be along z"
n = math.sqrt(sum(v * v for v in e))
e = [v / n for v in e]
axial = "(" + "+".join("(%r)*(%s-(%r))" % (e[d], "xyz"[d], o[d]) for d in range(3)) + ")"
print(axial.replace(" ", ""), ",".join("%r" % (g[2] * v) for v in e))
PY
)
options=(--set "Time/Maximum steps=$steps" --set "Output/Write VTU=false"
         --set "Output/Checkpoint=false" "$@")
(cd "$work" && "$mpirun" -np 1 "$gyre" "${options[@]}" --set "Output/Directory=z" "$prm" |
   grep -E '^step' | tail -n 1)
(cd "$work" && "$mpirun" -np 1 "$gyre" "${options[@]}" --set "Output/Directory=tilted" \
   --set "Mesh/Axis origin=$origin" --set "Mesh/Axis direction=$direction" \
   --set "Two-fluid/Gravity=$tilted_gravity" \
   --set "Particles/Initial volume fraction=${alpha//z/$axial}" "$prm" | grep -E '^step' | tail -n 1)
python3 - "$work/z/monitor.csv" "$work/tilted/monitor.csv" "$steps" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) == int(sys.argv[3]), "%d and %d steps, not %s" % (len(a), len(b), sys.argv[3])
speed = max(float(r["max_u_p"]) for r in a)
torques = [c for c in a[0] if c.startswith("torque_")]
print("about z: max |U_p| %.4g m/s, torques %s" % (speed, ", ".join(
    "%s %.4g" % (c, float(a[-1][c])) for c in torques)))
worst = max(abs(float(x[c]) - float(y[c])) / max(abs(float(x[c])), 1e-300)
            for x, y in zip(a, b) for c in x
            if c not in ("step", "binding") and abs(float(x[c])) > 1e-9)
print("largest relative difference of a monitor value above 1e-9, other axis against z: %.2e" % worst)
assert speed > 1e-3, "nothing moves (max |U_p| %.3g m/s): the test could not fail" % speed
PY
numdiff -q -s ' \t\n,' -r "$rel" -a 1e-12 "$work/z/monitor.csv" "$work/tilted/monitor.csv"
echo "OK: about the axis through ($origin) along ($direction) equal to the z axis to $rel relative"
