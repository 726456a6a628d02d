#!/usr/bin/env bash
# A few steps of the coarse mixer with its blades turning from the first
# step, on 2 ranks and on 1: the particle mass stays what it was charged
# to 1e-12 relative, alpha_p stays below alpha_max = 0.64, and the two runs'
# monitor series agree to the solver tolerance `rel`.
#   mixer_short_run.sh gyre mpirun case.prm steps rel [gyre options…]
set -euo pipefail
gyre=$1
mpirun=$2
prm=$3
steps=$4
rel=$5
shift 5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
options=(--set "Time/Maximum steps=$steps" --set "Rotor/Angular velocity=2.0944"
         --set "Output/Write VTU=false" --set "Output/Checkpoint=false" "$@")
for n in 1 2; do
  mkdir -p "$work/np$n"
  (cd "$work/np$n" && "$mpirun" -np $n "$gyre" "${options[@]}" --set "Output/Directory=out" "$prm" |
     grep -E '^step|mass change' | tail -n 2)
done
python3 - "$work/np2/out/monitor.csv" "$steps" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == int(sys.argv[2]), "%d steps in the monitor, not %s" % (len(rows), sys.argv[2])
m0 = float(rows[0]["particle_mass"])
drift = max(abs(float(r["particle_mass"]) / m0 - 1) for r in rows)
amax = max(float(r["max_alpha_p"]) for r in rows)
speed = max(float(r["max_u_p"]) for r in rows)
print("2 ranks: charge %.6f kg, mass drift %.2e, max alpha_p %.4f, max |U_p| %.3f m/s"
      % (m0, drift, amax, speed))
assert abs(m0 - 2.8) < 2.8e-3, "the charge is not 2.8 kg to 0.1 %"
assert drift <= 1e-12, "the particle mass drifts by %.3e" % drift
assert amax < 0.64, "alpha_p reached %.5f >= alpha_max" % amax
assert speed > 0.2, "the blades do not stir the bed (max |U_p| %.3f m/s)" % speed
PY
numdiff -q -s ' \t\n,' -r "$rel" -a 1e-12 "$work/np1/out/monitor.csv" "$work/np2/out/monitor.csv"
echo "OK: 2 ranks equal to 1 rank to $rel relative"
