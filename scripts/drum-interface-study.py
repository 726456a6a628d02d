#!/usr/bin/python3
"""Move the drum's sliding interface at a fixed resolution and measure what
the move does to the profiles.

    drum-interface-study.py [--build build] [--end-time 40] [--jobs 2]
                            [--work-dir interface-study] [--reuse]

Three meshes of the same drum (prm/drum/*.prm) whose sliding interface sits
at R_j = 0.092, 0.100 (the paper's) and 0.108 m, i.e. a crown of 7, 5 and 3
cell layers (thickness 0.028, 0.020, 0.012 m). Every cell keeps its size:
the crown's layers are 0.004 m thick with 256 cells around, and the core's
square block scales with R_j at 44, 48, 52 cells a side, so that its cells
stay 2.09e-3 m wide and its rim has the crown's 3.27e-3 m spacing; only the
core's 8-layer O-grid ring stretches with R_j (radially R_j/16 = 5.8 to
6.8e-3 m at mid-side). 5136, 5120 and 5136 cells.

Both methods (rotor-stator, sliding-wall) run on every mesh to --end-time;
the sliding wall's interface is at rest, so its change from mesh to mesh is
what the (small) resolution changes alone do. Prints, per profile time, the
relative L2 difference (over the radial bins, as compare-drum.py) of
alpha_p and u_theta/(omega R) of each mesh against the R_j = 0.100 m mesh,
for each method, and rotor-stator against sliding wall on each mesh; and
draws interface-study-alpha_p.png / -u_theta.png (the last time).
--reuse skips runs whose output directory already holds the last profile.
--core-ring-cells 12 thins the ring's layers to R_j/24 = 3.8 to 4.5e-3 m at
mid-side, close to the crown's 4e-3, so that the packed layer's front sees
about the same radial spacing on whichever side of the interface it lies
(5840, 5888 and 5968 cells).
--same-cells keeps every cell of the mesh and moves only the interface: the
core's square block (48 cells a side) and its O-grid ring (--core-ring-cells
layers) end at r = 0.092 m, and seven circular layers 0.004 m thick with 192
cells around fill 0.092 < r < 0.12 m. The interface sits after 0, 2 or 4 of
them (Mesh/Core polar layers), so the crown has 7, 5 or 3 layers and all
three meshes are the same 5952 cells (with 12 ring layers). The sliding
wall's runs then differ only in where the interface's faces are.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
compare = __import__("compare-drum")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

MESHES = [  # (interface radius, core square cells, crown layers)
    (0.092, 44, 7),
    (0.100, 48, 5),
    (0.108, 52, 3),
]
METHODS = ("rotor-stator", "sliding-wall")


def run_dir(work, method, rj):
    return os.path.join(work, "%s-Rj%.3f" % (method, rj))


def command(args, method, mesh):
    rj, square, layers = mesh
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    sets = {
        "Mesh/Interface radius": "%g" % rj,
        "Mesh/Core square cells": square,
        "Mesh/Rotor radial cells": layers,
        "Mesh/Core ring cells": args.core_ring_cells,
    }
    if args.same_cells:
        sets["Mesh/Core square cells"] = 48
        sets["Mesh/Core polar layers"] = 7 - layers
        sets["Mesh/Rotor cells around"] = 4 * 48
    sets.update({
        "Time/End time": args.end_time,
        "Output/Directory": run_dir(args.work_dir, method, rj),
        "Output/Interval": args.end_time,
    })
    cmd = [os.path.join(args.build, "gyre")]
    for k, v in sets.items():
        cmd += ["--set", "%s=%s" % (k, v)]
    return cmd + [os.path.join(root, "prm", "drum", method + ".prm")]


def main():
    parser = compare.study_arguments(__doc__, "interface-study")
    parser.add_argument("--core-ring-cells", type=int, default=8,
                        help="layers of the core's O-grid ring (the case file's 8; 12 makes them "
                             "about as thick as the crown's near the interface)")
    parser.add_argument("--same-cells", action="store_true",
                        help="one mesh of 5952 cells for all three radii: only the interface moves")
    args = parser.parse_args()
    args.work_dir = os.path.abspath(args.work_dir)
    args.build = os.path.abspath(args.build)
    os.makedirs(args.work_dir, exist_ok=True)

    last = "profile-t%.3f.csv" % args.end_time
    cases = []
    for method in METHODS:
        for mesh in MESHES:
            d = run_dir(args.work_dir, method, mesh[0])
            if not (args.reuse and os.path.exists(os.path.join(d, last))):
                cases.append(("%s, R_j = %g m" % (method, mesh[0]), command(args, method, mesh), d))
    compare.run_cases(cases, args.jobs)

    prof = {(m, mesh[0]): compare.read_profiles(run_dir(args.work_dir, m, mesh[0]))
            for m in METHODS for mesh in MESHES}
    scale = args.omega * args.radius
    base = MESHES[1][0]
    times = sorted(set.intersection(*[set(p) for p in prof.values()]))

    def rel(a, b, q):
        s = scale if q == "u_theta" else 1.0
        qa = [v / s for v in a[q]]
        qb = [v / s for v in b[q]]
        return compare.relative_l2(qa, qb, [1.0] * len(qa))

    print()
    print("relative L2 difference of the radial profiles (bins of compare-drum.py)")
    print("%6s  %-13s %-9s %18s %18s %18s" % ("t [s]", "method", "quantity",
                                             "R_j 0.092 vs 0.100", "R_j 0.108 vs 0.100", "RS vs SW same mesh"))
    worst = {m: 0.0 for m in METHODS}
    for t in times:
        for m in METHODS:
            for q in ("alpha_p", "u_theta"):
                d = [rel(prof[(m, rj)][t], prof[(m, base)][t], q) for rj in (MESHES[0][0], MESHES[2][0])]
                worst[m] = max(worst[m], *d)
                rs_sw = ""
                if m == METHODS[0]:
                    rs_sw = " / ".join("%.2f%%" % (100 * rel(prof[(METHODS[0], mesh[0])][t],
                                                              prof[(METHODS[1], mesh[0])][t], q))
                                       for mesh in MESHES)
                print("%6g  %-13s %-9s %17.2f%% %17.2f%% %18s" % (t, m, q, 100 * d[0], 100 * d[1], rs_sw))
    for m in METHODS:
        print("largest change from moving the interface, %s: %.2f %%" % (m, 100 * worst[m]))

    t = times[-1]
    for q, label, s in (("alpha_p", "alpha_p", 1.0), ("u_theta", "u_theta/(omega R)", scale)):
        fig, ax = plt.subplots(figsize=(7, 5))
        for j, mesh in enumerate(MESHES):
            for m, style in zip(METHODS, ("-", "o")):
                p = prof[(m, mesh[0])][t]
                ax.plot(p["r"], [v / s for v in p[q]], style, ms=4, mfc="none", color="C%d" % j,
                        label="%s, R_j = %g m" % (m, mesh[0]))
            ax.axvline(mesh[0], color="C%d" % j, lw=0.8, ls=":")
        out = os.path.join(args.work_dir, "interface-study-%s.png" % q)
        compare.save_radial_figure(fig, ax, label, out, "drum, t = %g s; dotted lines: the interface" % t)
        print("wrote", out)


if __name__ == "__main__":
    main()
