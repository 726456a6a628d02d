#!/usr/bin/python3
"""The drum (prm/drum/*.prm) on its 5120-cell mesh and on the mesh with every
cell halved (Mesh/Refinements = 1, 20480 cells), by both methods.

    drum-refinement-study.py [--build build] [--end-time 40] [--jobs 2]
                             [--work-dir refinement-study] [--reuse]

Prints, per profile time, the relative L2 difference (over the radial bins,
as compare-drum.py) of alpha_p and u_theta/(omega R) between the two meshes
for each method, and between the two methods on each mesh; draws
refinement-study-alpha_p.png and -u_theta.png at the last time. --reuse
skips runs whose output directory already holds the last profile. The fine
runs take about 20 minutes each on one core to 40 s.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
compare = __import__("compare-drum")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

METHODS = ("rotor-stator", "sliding-wall")
LEVELS = (0, 1)


def cells(level):
    return 5120 * 4 ** level


def main():
    args = compare.study_arguments(__doc__, "refinement-study").parse_args()
    work = os.path.abspath(args.work_dir)
    build = os.path.abspath(args.build)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    last = "profile-t%.3f.csv" % args.end_time

    def run_dir(method, level):
        return os.path.join(work, "%s-%d" % (method, cells(level)))

    cases = []
    # The fine runs first: they take longest.
    for level in reversed(LEVELS):
        for method in METHODS:
            d = run_dir(method, level)
            if args.reuse and os.path.exists(os.path.join(d, last)):
                continue
            cmd = [os.path.join(build, "gyre"),
                   "--set", "Mesh/Refinements=%d" % level,
                   "--set", "Time/End time=%g" % args.end_time,
                   "--set", "Output/Directory=%s" % d,
                   "--set", "Output/Interval=%g" % args.end_time,
                   os.path.join(root, "prm", "drum", method + ".prm")]
            cases.append(("%s, %d cells" % (method, cells(level)), cmd, d))
    compare.run_cases(cases, args.jobs)

    prof = {(m, l): compare.read_profiles(run_dir(m, l)) for m in METHODS for l in LEVELS}
    times = sorted(set.intersection(*[set(p) for p in prof.values()]))
    scale = args.omega * args.radius

    def rel(a, b, q):
        s = scale if q == "u_theta" else 1.0
        return compare.relative_l2([v / s for v in a[q]], [v / s for v in b[q]], [1.0] * len(a[q]))

    print()
    print("relative L2 difference of the radial profiles (bins of compare-drum.py)")
    print("%6s %-9s %22s %22s %20s %20s" % ("t [s]", "quantity", "RS 20480 vs 5120", "SW 20480 vs 5120",
                                           "RS vs SW, 5120", "RS vs SW, 20480"))
    for t in times:
        for q in ("alpha_p", "u_theta"):
            row = [rel(prof[(m, 1)][t], prof[(m, 0)][t], q) for m in METHODS]
            row += [rel(prof[(METHODS[0], l)][t], prof[(METHODS[1], l)][t], q) for l in LEVELS]
            print("%6g %-9s %21.2f%% %21.2f%% %19.2f%% %19.2f%%" % ((t, q) + tuple(100 * v for v in row)))

    t = times[-1]
    for q, label, s in (("alpha_p", "alpha_p", 1.0), ("u_theta", "u_theta/(omega R)", scale)):
        fig, ax = plt.subplots(figsize=(7, 5))
        for j, level in enumerate(LEVELS):
            for m, style in zip(METHODS, ("-", "o")):
                p = prof[(m, level)][t]
                ax.plot(p["r"], [v / s for v in p[q]], style, ms=4, mfc="none", color="C%d" % j,
                        label="%s, %d cells" % (m, cells(level)))
        out = os.path.join(work, "refinement-study-%s.png" % q)
        compare.save_radial_figure(fig, ax, label, out, "drum, t = %g s" % t)
        print("wrote", out)


if __name__ == "__main__":
    main()
