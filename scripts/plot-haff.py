#!/usr/bin/env python3
"""Draw Haff's cooling as computed by the unit test Agitation.haff_cooling_*
(files haff-cooling-dt<N>.csv, written where the test runs) against the
analytic decay, and the relative error.

    scripts/plot-haff.py build/tests/haff-cooling-dt20.csv build/tests/haff-cooling-dt40.csv -o haff.png
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("files", nargs="+")
parser.add_argument("-o", "--output", default="haff.png")
args = parser.parse_args()

fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
for name in args.files:
    rows = list(csv.DictReader(open(name)))
    t = [float(r["t_over_tau_H"]) for r in rows]
    theta = [float(r["theta"]) for r in rows]
    exact = [float(r["theta_exact"]) for r in rows]
    label = name.rsplit("dt", 1)[-1].replace(".csv", "")
    top.semilogy(t, theta, "o", ms=2.5, label=f"Gyre, dt = tau_H/{label}")
    bottom.plot(t[1:], [100 * (a / b - 1) for a, b in zip(theta[1:], exact[1:])], label=f"dt = tau_H/{label}")
top.semilogy(t, exact, "k-", lw=1, label="Theta0 / (1 + t/tau_H)^2")
top.set_ylabel("granular temperature Theta [m²/s²]")
top.legend()
bottom.set_xlabel("t / tau_H")
bottom.set_ylabel("relative error [%]")
bottom.axhline(0, color="k", lw=0.5)
bottom.legend()
fig.suptitle("Haff cooling: alpha_p = 0.44, e_c = 0.9, d_p = 3 mm, Theta0 = 0.01 m²/s²", fontsize=10)
fig.tight_layout()
fig.savefig(args.output, dpi=120)
print("wrote", args.output)
