#!/usr/bin/env python3
"""Usage: check_mms_orders.py GYRE CASE.prm LEVELS FIELD:ORDER[,FIELD:ORDER...]
                              [--against OTHER.prm WITHIN] [--set K=V ...]

Runs `GYRE --convergence LEVELS CASE.prm` (a two-fluid manufactured
solution), reads the org-mode table it prints and fails, naming the field,
if the L1 or L2 order between the last two levels of a field listed is
below its ORDER (fields: alpha_p, U_g, U_p, p, q2p). With
--against, runs OTHER.prm the same way and fails if any field's error on
any level differs from OTHER's by more than the fraction WITHIN of OTHER's
(the rotor/stator method against the sliding wall on the same fields).
"""
import subprocess
import sys


def table(gyre, prm, levels, extra):
    run = subprocess.run([gyre, *extra, "--convergence", levels, prm],
                         capture_output=True, text=True)
    if run.returncode != 0:
        print(run.stdout[-3000:], run.stderr[-3000:])
        sys.exit(f"gyre --convergence {levels} {prm} failed (exit {run.returncode})")
    # The table follows the line that announces it (the runs' timer
    # summaries before it are tables too).
    out = run.stdout.split("\nManufactured solution")
    rows = [line for line in out[-1].splitlines() if line.startswith("|")] if len(out) > 1 else []
    if len(rows) < 3:
        print(run.stdout[-3000:])
        sys.exit(f"no convergence table in the output of {prm}")
    print(prm)
    print("\n".join(rows))
    header = [c.strip() for c in rows[0].strip("|").split("|")]
    return [dict(zip(header, [c.strip() for c in r.strip("|").split("|")])) for r in rows[1:]]


def main():
    gyre, prm, levels, fields = sys.argv[1:5]
    rest = sys.argv[5:]
    against = None
    if rest[:1] == ["--against"]:
        against, within, rest = rest[1], float(rest[2]), rest[3:]
    rows = table(gyre, prm, levels, rest)
    failed = []
    for item in fields.split(","):
        field, min_order = item.split(":")
        for norm in ("L1", "L2"):
            order = float(rows[-1][f"{norm} {field}...red.rate.log2"])
            print(f"{norm} {field}: order {order:.2f}")
            if not order >= float(min_order):
                failed.append(f"{norm} {field} order {order:.2f} < {min_order}")
    if against:
        other = table(gyre, against, levels, rest)
        for a, b in zip(rows, other):
            for key in a:
                if key.startswith("L") and not key.endswith("log2"):
                    ea, eb = float(a[key]), float(b[key])
                    print(f"level {a['level']} {key}: {ea:.4g} against {eb:.4g}")
                    if not abs(ea - eb) <= within * eb:
                        failed.append(f"level {a['level']} {key} {ea:.4g} against {eb:.4g}")
    if failed:
        print("FAILED: " + "; ".join(failed))
        return 1
    print("passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
