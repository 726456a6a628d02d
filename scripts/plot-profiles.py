#!/usr/bin/python3
"""Draw the radial profiles (profile-t*.csv) of two or more runs on one PNG
per quantity, one curve per run and time, and print their largest
differences relative to a velocity scale.

    plot-profiles.py [--quantity u_theta] [--scale 0.12] [--out fig.png] DIR1 DIR2 ...

Each DIR is a run's Output/Directory; curves are labelled by the folder name.
"""
import argparse
import csv
import glob
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_profiles(directory):
    profiles = {}
    for path in glob.glob(os.path.join(directory, "profile-t*.csv")):
        t = float(re.search(r"profile-t([0-9.eE+-]+)\.csv$", path).group(1))
        with open(path) as f:
            profiles[t] = list(csv.DictReader(f))
    return profiles


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dirs", nargs="+")
    parser.add_argument("--quantity", default="u_theta")
    parser.add_argument("--scale", type=float, default=1.0, help="divide the quantity by this (e.g. omega R)")
    parser.add_argument("--out", default="profiles.png")
    args = parser.parse_args()

    runs = [(os.path.basename(os.path.normpath(d)), read_profiles(d)) for d in args.dirs]
    times = sorted(set.intersection(*[set(p) for _, p in runs]))
    fig, ax = plt.subplots(figsize=(7, 5))
    styles = ["-", "--", ":", "-."]
    for k, (name, profiles) in enumerate(runs):
        for j, t in enumerate(times):
            rows = profiles[t]
            ax.plot([float(r["r"]) for r in rows], [float(r[args.quantity]) / args.scale for r in rows],
                    styles[k % len(styles)], color="C%d" % j, label="%s, t = %g s" % (name, t))
    ax.set_xlabel("r [m]")
    ax.set_ylabel(args.quantity + ("" if args.scale == 1.0 else " / %g" % args.scale))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print("wrote", args.out)
    base = runs[0][1]
    for name, profiles in runs[1:]:
        for t in times:
            d = max(abs(float(a[args.quantity]) - float(b[args.quantity])) for a, b in zip(base[t], profiles[t]))
            print("t = %g s: largest |%s(%s) - %s(%s)| = %.3g%s" % (
                t, args.quantity, runs[0][0], args.quantity, name, d / args.scale,
                "" if args.scale == 1.0 else " of the scale"))


if __name__ == "__main__":
    main()
