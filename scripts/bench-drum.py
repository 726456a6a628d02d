#!/usr/bin/python3
"""The reference paper's drum (prm/drum/*.prm) by both methods, one core
each, one after the other: wall time, peak memory, steps, the time step at
steady state, the cost per cell-step, the rotor/stator / sliding-wall ratio
and each run's timer split; then the profiles of the two runs compared
(scripts/compare-drum.py, PNGs in the output folder).

    scripts/bench-drum.py [--end-time 100] [--out bench-drum] [--concurrent]
                          [--peer] [--set 'Section/Key=value' ...]

--concurrent runs both methods at once (one per core: half the wait, noisier
timings). --peer also runs the OpenFOAM drum of ../shared/peers/openfoam-drum
(sliding wall, if twoPhaseEulerFoam is installed) and prints the wall-time
ratio. Builds Gyre first (scripts/build.sh). Figures vary by about 10 % from
run to run on a shared machine; the paper reports 815 s (rotor/stator) and
690 s (sliding wall) for 100 s on one core of its machine.
"""
import argparse
import csv
import os
import re
import resource
import shutil
import subprocess
import sys
import time

from gyre_runs import GYRE, ROOT, build, cell_count, timer_split

METHODS = ("rotor-stator", "sliding-wall")


def start(method, args):
    out = os.path.join(os.path.abspath(args.out), method)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    cmd = [GYRE, "--set", "Output/Directory=" + out, "--set", "Time/End time=%g" % args.end_time]
    for s in args.set or []:
        cmd += ["--set", s]
    cmd.append(os.path.join(ROOT, "prm", "drum", method + ".prm"))
    log = open(out + ".log", "w")
    return out, subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT), time.time()


def finish(run, status=None, usage=None):
    out, proc, t0 = run
    # Peak memory of this child alone: wait4 reports its rusage.
    if status is None:
        _, status, usage = os.wait4(proc.pid, 0)
    wall = time.time() - t0
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit("gyre failed (exit %d), see %s.log" % (code, out))
    return out, wall, usage.ru_maxrss / 1024.0


def summarise(out, wall, peak_mb, steady_from):
    rows = list(csv.DictReader(open(os.path.join(out, "monitor.csv"))))
    steps = len(rows)
    steady = [float(r["dt"]) for r in rows if float(r["time"]) >= steady_from and r["binding"] in ("1", "2")]
    text = open(out + ".log").read()
    cells = cell_count(text)
    split = timer_split(text)
    mass = re.search(r"particle mass change (\S+), gas mass change (\S+)", text)
    return dict(steps=steps, wall=wall, peak=peak_mb, cells=cells,
                dt=sum(steady) / len(steady) if steady else float("nan"),
                us=1e6 * wall / (steps * cells), split=split,
                mass=(float(mass.group(1)), float(mass.group(2))) if mass else None,
                alpha_max=max(float(r["max_alpha_p"]) for r in rows))


def peer(args):
    """The OpenFOAM peer's sliding-wall drum (its own 5169-cell staircase
    mesh, R = 0.1 m): its SUMMARY line as a dict, or None."""
    run = os.path.join(ROOT, "..", "shared", "peers", "openfoam-drum", "run.sh")
    if not os.path.exists(run) or not os.path.exists("/usr/share/openfoam/etc/bashrc"):
        print("peer: OpenFOAM (Debian package openfoam) or %s not found; skipped" % run)
        return None
    out = subprocess.run(["bash", run, "slide", "%g" % args.end_time, "%g" % args.end_time],
                         capture_output=True, text=True).stdout
    open(os.path.join(args.out, "peer.log"), "w").write(out)
    line = [l for l in out.splitlines() if l.startswith("SUMMARY")]
    if not line:
        print("peer: no SUMMARY line, see %s" % os.path.join(args.out, "peer.log"))
        return None
    return dict(kv.split("=", 1) for kv in line[-1].split() if "=" in kv)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--end-time", type=float, default=100.0)
    parser.add_argument("--out", default="bench-drum")
    parser.add_argument("--concurrent", action="store_true")
    parser.add_argument("--peer", action="store_true")
    parser.add_argument("--set", action="append", help="passed to gyre --set")
    args = parser.parse_args()
    build()
    os.makedirs(args.out, exist_ok=True)
    results = {}
    if args.concurrent:
        runs = {r[1].pid: r for r in (start(m, args) for m in METHODS)}
        finished = {}
        while len(finished) < len(runs):
            # Whichever ends first: its own wall time and peak memory.
            pid, status, usage = os.wait4(-1, 0)
            if pid in runs:
                finished[pid] = finish(runs[pid], status, usage)
        done = [finished[pid] for pid in runs]
    else:
        done = [finish(start(m, args)) for m in METHODS]
    steady_from = 0.9 * args.end_time
    for m, (out, wall, peak) in zip(METHODS, done):
        results[m] = summarise(out, wall, peak, steady_from)

    print("\nDrum, %g s of physical time, one core per run%s" % (
        args.end_time, " (both at once)" if args.concurrent else ""))
    print("%-14s %8s %9s %7s %12s %14s %12s %12s" % (
        "method", "wall [s]", "peak [MB]", "steps", "dt_steady [s]", "us/cell-step", "mass change", "max alpha_p"))
    for m in METHODS:
        r = results[m]
        print("%-14s %8.1f %9.0f %7d %12.4g %14.2f %12.2g %12.4f" % (
            m, r["wall"], r["peak"], r["steps"], r["dt"], r["us"],
            max(r["mass"]) if r["mass"] else float("nan"), r["alpha_max"]))
    rs, sw = results["rotor-stator"], results["sliding-wall"]
    print("rotor/stator / sliding wall: wall time %.3f, per step %.3f (paper: 815/690 = 1.18)" % (
        rs["wall"] / sw["wall"], (rs["wall"] / rs["steps"]) / (sw["wall"] / sw["steps"])))
    for m in METHODS:
        print("\ntimer split, %s:" % m)
        for name, calls, seconds, percent in results[m]["split"]:
            print("  %-30s %8s calls %9.1f s %6s %%" % (name, calls, float(seconds), percent))
    if args.peer:
        p = peer(args)
        if p:
            wall = float(p.get("wall_s", "nan"))
            print("\nOpenFOAM twoPhaseEulerFoam (peer), sliding wall, %s cells, %s steps to t = %s s: "
                  "%.1f s wall, %s us/cell-step (status %s)" % (
                      p.get("cells"), p.get("steps"), p.get("t_end_reached"), wall,
                      p.get("cost_us_per_cell_step"), p.get("status")))
            print("Gyre sliding wall / OpenFOAM sliding wall, wall time: %.3f; rotor/stator / OpenFOAM: %.3f" % (
                sw["wall"] / wall, rs["wall"] / wall))
    print()
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "compare-drum.py"),
                    os.path.join(args.out, "rotor-stator"), os.path.join(args.out, "sliding-wall"),
                    "--out-dir", os.path.join(args.out, "png"), "--steady-from", "%g" % steady_from])


if __name__ == "__main__":
    main()
