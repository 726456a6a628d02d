#!/usr/bin/python3
"""The 3D two-fluid benchmark of prm/bench/cylinder-bed.prm (a bed of glass
beads on the floor of a vertical cylinder, gravity, a short rotor turning in
it, rotor/stator): its first steps on one rank and on two, their cost per
cell-step without the set-up, the timer split, the peak memory per cell and
the two ranks' parallel efficiency, time(1) / (2 time(2)).

    scripts/bench-3d.py [--refinements 2] [--steps 10] [--ranks 1,2]
                        [--out bench-3d] [--set 'Section/Key=value' ...]

Refinements 2 is 220 160 cells. The step time is the run's timer total less
its set-up and output. Builds Gyre first (scripts/build.sh). The state is the
start of a stirred bed, whose particle momentum and q2p take more iterations
than a developed flow: say which steps when quoting the figure.
"""
import argparse
import os
import re
import subprocess
import sys
import time

from gyre_runs import GYRE, ROOT, build, cell_count, timer_split

PRM = os.path.join(ROOT, "prm", "bench", "cylinder-bed.prm")


def run(ranks, args):
    out = os.path.join(os.path.abspath(args.out), "np%d" % ranks)
    os.makedirs(out, exist_ok=True)
    cmd = [GYRE, "--set", "Output/Directory=" + out,
           "--set", "Mesh/Refinements=%d" % args.refinements,
           "--set", "Time/Maximum steps=%d" % args.steps]
    for s in args.set or []:
        cmd += ["--set", s]
    cmd.append(PRM)
    if ranks > 1:
        cmd = ["mpirun", "-np", str(ranks), "--oversubscribe"] + cmd
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    t0 = time.time()
    with open(out + ".log", "w") as log:
        code = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=env).returncode
    wall = time.time() - t0
    if code != 0:
        sys.exit("gyre failed (exit %d), see %s.log" % (code, out))
    text = open(out + ".log").read()
    # The run's own report: the largest rank's peak and the sum over ranks.
    memory = re.search(r"peak memory: (\S+) MB on the largest rank, (\S+) MB over", text)
    cells = cell_count(text)
    split = timer_split(text)
    steps = int(re.findall(r"^step\s+(\d+)", text, re.M)[-1])
    seconds = {name: float(s) for name, _, s, _ in split}
    stepping = sum(s for name, s in seconds.items() if name not in ("setup", "output"))
    stats = [l for l in text.splitlines() if re.match(r"^(q2p|alpha_p|momentum|pressure):", l)]
    return dict(ranks=ranks, cells=cells, steps=steps, wall=wall, stepping=stepping,
                setup=seconds.get("setup", 0.), peak=float(memory.group(1)),
                total=float(memory.group(2)), split=split, stats=stats,
                us=1e6 * stepping / (steps * cells))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--refinements", type=int, default=2)
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--ranks", default="1,2")
    parser.add_argument("--out", default="bench-3d")
    parser.add_argument("--set", action="append", help="passed to gyre --set")
    args = parser.parse_args()
    build()
    os.makedirs(args.out, exist_ok=True)
    results = [run(int(n), args) for n in args.ranks.split(",")]

    print("\n3D stirred bed (prm/bench/cylinder-bed.prm), %d cells, %d steps" % (
        results[0]["cells"], results[0]["steps"]))
    print("%5s %10s %11s %11s %14s %16s %10s" % (
        "ranks", "wall [s]", "set-up [s]", "steps [s]", "us/cell-step", "peak/rank [MB]", "kB/cell"))
    for r in results:
        print("%5d %10.1f %11.1f %11.1f %14.2f %16.0f %10.2f" % (
            r["ranks"], r["wall"], r["setup"], r["stepping"], r["us"] * r["ranks"], r["peak"],
            1024.0 * r["total"] / r["cells"]))
    print("(us/cell-step: core-seconds per cell and step, i.e. times the ranks)")
    one = [r for r in results if r["ranks"] == 1]
    for r in results:
        if one and r["ranks"] > 1:
            print("parallel efficiency on %d ranks: %.3f" % (
                r["ranks"], one[0]["stepping"] / (r["ranks"] * r["stepping"])))
    for r in results:
        print("\n%d rank(s):" % r["ranks"])
        for line in r["stats"]:
            print("  " + line)
        for name, calls, seconds, percent in r["split"]:
            print("  %-30s %8s calls %9.2f s %6s %%" % (name, calls, float(seconds), percent))


if __name__ == "__main__":
    main()
