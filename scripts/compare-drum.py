#!/usr/bin/python3
"""Compare two runs of the rotating drum (e.g. rotor/stator against sliding
wall) through their angle-averaged radial profiles (profile-t*.csv).

    compare-drum.py [--omega 1.21] [--radius 0.12] [--out-dir DIR]
                    [--steady-from 90] [--combined 10,20,30,40] RUN_A RUN_B

For every time both runs wrote, draws one PNG per quantity (alpha_p and
u_theta/(omega R), the paper's Figs. 6-8; the steady plots add u_theta = omega r)
and prints, per time and quantity,
  - the relative L2 difference ||a - b|| / ||b|| over the profile bins, both
    unweighted (a function of r on [0, R]) and area-weighted (r dr),
  - the largest pointwise difference;
and, for the times >= --steady-from, the largest |u_theta - omega r|/(omega R)
over the bins where alpha_p > 0.3 (the rigid-body criterion).
--combined also draws drum-alpha_p.png and drum-u_theta.png with the listed
times on one figure each (both runs, one colour per time).
Exit status 0; the numbers are the result, the judgement is the reader's.
"""
import argparse
import csv
import glob
import math
import os
import re
import subprocess
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_profiles(directory):
    profiles = {}
    for path in glob.glob(os.path.join(directory, "profile-t*.csv")):
        t = float(re.search(r"profile-t([0-9.eE+-]+)\.csv$", path).group(1))
        with open(path) as f:
            rows = list(csv.DictReader(f))
        profiles[round(t, 6)] = {k: [float(r[k]) for r in rows] for k in rows[0]}
    return profiles


def save_radial_figure(fig, ax, ylabel, path, title=None):
    """Label a figure of profiles against r, save it as a PNG and close it."""
    ax.set_xlabel("r [m]")
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def study_arguments(doc, work_dir):
    """The command-line options the drum studies share: --build, --end-time,
    --jobs, --work-dir, --reuse, --omega, --radius."""
    parser = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--end-time", type=float, default=40.0)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--work-dir", default=work_dir)
    parser.add_argument("--reuse", action="store_true",
                        help="skip runs whose output directory already holds the last profile")
    parser.add_argument("--omega", type=float, default=1.21, help="drum angular velocity [rad/s]")
    parser.add_argument("--radius", type=float, default=0.12, help="drum radius R [m]")
    return parser


def run_cases(cases, jobs):
    """Run cases [(label, command, directory)], at most `jobs` at a time,
    each writing its output to directory/run.log; stop naming the cases that
    failed."""
    queue = list(cases)
    running = []
    failed = []
    while queue or running:
        while queue and len(running) < jobs:
            label, cmd, d = queue.pop(0)
            os.makedirs(d, exist_ok=True)
            log = open(os.path.join(d, "run.log"), "w")
            print("running %s ..." % label, flush=True)
            running.append((subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT), label, log))
        finished = None
        while finished is None:
            for item in running:
                if item[0].poll() is not None:
                    finished = item
                    break
            else:
                time.sleep(1)
        p, label, log = finished
        log.close()
        running.remove(finished)
        if p.returncode != 0:
            failed.append("%s (see %s)" % (label, log.name))
    if failed:
        raise SystemExit("failed: " + "; ".join(failed))


def relative_l2(a, b, w):
    num = sum(wi * (ai - bi) ** 2 for ai, bi, wi in zip(a, b, w))
    den = sum(wi * bi ** 2 for bi, wi in zip(b, w))
    return math.sqrt(num / den) if den > 0 else float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_a")
    parser.add_argument("run_b")
    parser.add_argument("--omega", type=float, default=1.21, help="drum angular velocity [rad/s]")
    parser.add_argument("--radius", type=float, default=0.12, help="drum radius R [m]")
    parser.add_argument("--out-dir", default=".", help="where the PNGs go")
    parser.add_argument("--steady-from", type=float, default=90.0, help="times from which the rigid-body check runs [s]")
    parser.add_argument("--label-a", default=None)
    parser.add_argument("--label-b", default=None)
    parser.add_argument("--combined", default=None, help="comma-separated times for the combined figures")
    args = parser.parse_args()

    label_a = args.label_a or os.path.basename(os.path.normpath(args.run_a))
    label_b = args.label_b or os.path.basename(os.path.normpath(args.run_b))
    pa, pb = read_profiles(args.run_a), read_profiles(args.run_b)
    times = sorted(set(pa) & set(pb))
    if not times:
        raise SystemExit("no profile time common to %s and %s" % (args.run_a, args.run_b))
    scale = args.omega * args.radius
    os.makedirs(args.out_dir, exist_ok=True)

    print("%8s  %-14s %12s %12s %12s" % ("t [s]", "quantity", "rel L2", "rel L2 (area)", "max |diff|"))
    for t in times:
        a, b = pa[t], pb[t]
        r = a["r"]
        for q, label, s in (("alpha_p", "alpha_p", 1.0), ("u_theta", "u_theta/(omega R)", scale)):
            qa = [v / s for v in a[q]]
            qb = [v / s for v in b[q]]
            print("%8g  %-14s %12.4g %12.4g %12.4g" % (
                t, q, relative_l2(qa, qb, [1.0] * len(r)), relative_l2(qa, qb, r),
                max(abs(x - y) for x, y in zip(qa, qb))))
            fig, ax = plt.subplots(figsize=(6, 4.5))
            ax.plot(r, qa, "-o", ms=3, label=label_a)
            ax.plot(r, qb, "--s", ms=3, label=label_b)
            if q == "u_theta" and t >= args.steady_from:
                ax.plot([0, args.radius], [0, 1], ":k", label="rigid body, u_theta = omega r")
            save_radial_figure(fig, ax, label, os.path.join(args.out_dir, "drum-%s-t%g.png" % (q, t)),
                               "drum, t = %g s" % t)

    if args.combined:
        wanted = [round(float(x), 6) for x in args.combined.split(",")]
        for q, label, s in (("alpha_p", "alpha_p", 1.0), ("u_theta", "u_theta/(omega R)", scale)):
            fig, ax = plt.subplots(figsize=(7, 5))
            for j, t in enumerate(w for w in wanted if w in pa and w in pb):
                ax.plot(pa[t]["r"], [v / s for v in pa[t][q]], "-", color="C%d" % j,
                        label="%s, t = %g s" % (label_a, t))
                ax.plot(pb[t]["r"], [v / s for v in pb[t][q]], "o", ms=4, mfc="none", color="C%d" % j,
                        label="%s, t = %g s" % (label_b, t))
            save_radial_figure(fig, ax, label, os.path.join(args.out_dir, "drum-%s.png" % q))

    steady = [t for t in times if t >= args.steady_from]
    for t in steady:
        for name, p in ((label_a, pa[t]), (label_b, pb[t])):
            dev = [abs(u - args.omega * x) / scale
                   for x, u, al in zip(p["r"], p["u_theta"], p["alpha_p"]) if al > 0.3]
            print("t = %g s, %s: max |u_theta - omega r|/(omega R) where alpha_p > 0.3: %s over %d of %d bins" % (
                t, name, "%.4g" % max(dev) if dev else "-", len(dev), len(p["r"])))
    print("PNGs in", os.path.abspath(args.out_dir))


if __name__ == "__main__":
    main()
