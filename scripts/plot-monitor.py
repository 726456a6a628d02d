#!/usr/bin/python3
"""Plot a run's monitor.csv: relative change of the total scalar mass, and the
min / max of the scalar, against time.

    python3 scripts/plot-monitor.py output-rotating-scalar/monitor.csv [out.png]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else path.rsplit(".", 1)[0] + ".png"
    with open(path) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["time"]) for r in rows]
    m = [float(r["mass"]) for r in rows]
    m0 = m[0] if m[0] != 0 else 1.0
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    a.plot(t, [abs(x - m[0]) / abs(m0) for x in m], lw=1)
    a.set_yscale("symlog", linthresh=1e-16)
    a.set_ylabel("|mass − mass(0)| / mass(0)")
    a.grid(True, alpha=0.3)
    b.plot(t, [float(r["min"]) for r in rows], label="min")
    b.plot(t, [float(r["max"]) for r in rows], label="max")
    b.set_xlabel("time [s]")
    b.set_ylabel("scalar")
    b.legend()
    b.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()
