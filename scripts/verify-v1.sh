#!/usr/bin/env bash
# V1 verification study: the blob on the interface carried once round by the
# fluid, on a still mesh and with the crown spinning at 2Ω, -Ω and Ω, at
# four resolutions; prints the tables and draws doc/verification/v1-convergence.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh > /dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
levels=${1:-4}
for omega in 0 6.283185307179586 -3.141592653589793 3.141592653589793; do
  sed -e "s/^  set Angular velocity = .*/  set Angular velocity = $omega/" \
      -e "s/^  set Blob width .*/  set Blob width = 0.03/" \
      -e "s/^  set Refinements .*/  set Refinements = 0/" \
      -e "s|^  set Directory = .*|  set Directory = $work/out|" \
      -e "s/^  set Interval .*/  set Write VTU = false/" prm/rotating-scalar.prm > "$work/case.prm"
  echo "rotor ω = $omega rad/s (fluid Ω = π rad/s)"
  ./build/gyre --convergence "$levels" "$work/case.prm" | sed -n '/^Convergence/,$p' | tee "$work/table-$omega.txt"
  echo
done
PY=$( [ -x /usr/bin/python3 ] && echo /usr/bin/python3 || echo python3 )
"$PY" - "$work" <<'PY'
import glob, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
work = sys.argv[1]
labels = {"0": "still mesh", "6.283185307179586": "rotor at 2Ω", "-3.141592653589793": "rotor at −Ω",
          "3.141592653589793": "rotor at Ω"}
fig, ax = plt.subplots(figsize=(6, 4.5))
for omega, label in labels.items():
    rows = [l.split() for l in open(f"{work}/table-{omega}.txt") if l.strip() and l.split()[0].isdigit()]
    cells = [int(r[1]) for r in rows]
    err = [float(r[4]) for r in rows]
    ax.loglog(cells, err, "o-", label=label)
c = [int(r.split()[1]) for r in open(f"{work}/table-0.txt") if r.strip() and r.split()[0].isdigit()]
ax.loglog(c, [2e-3 * (c[0] / x) for x in c], "k--", lw=0.8, label="second order")
ax.set_xlabel("cells")
ax.set_ylabel("L1 error after one revolution")
ax.set_title("V1: blob through the sliding interface (SOLU + Heun)")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig("doc/verification/v1-convergence.png", dpi=120)
print("wrote doc/verification/v1-convergence.png")
PY
