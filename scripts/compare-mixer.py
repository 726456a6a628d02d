#!/usr/bin/env python3
"""Compare two runs of the flat-bladed mixer (prm/mixer/) in the blades'
frame, as the reference paper does (its section 5, Figs 11-15):

- the bed's surface height against the angle at r = 0.08 m, the surface
  being where alpha_p crosses 0.3 coming down a vertical line;
- the particles' tangential velocity relative to the blades,
  u_theta - omega r, along the radius at 37.5 and 60 degrees ahead of a
  blade and at two heights (0.010 and 0.026 m), and along z at r = 0.08 m
  at those angles; the relative L2 difference of each profile;
- the two runs cell by cell over the rotor, where their cells coincide in
  the blades' frame (relative L2 of alpha_p and of u_p relative to the
  blades);
- the torque on the blades, the floor, the vessel's wall and the shaft
  against time (the monitor's torque columns);
- pictures: the bed's surface seen from above, alpha_p and the particle
  velocity projected on the cylinder r = 0.08 m unrolled (Fig 13), and
  alpha_p on a vertical cut through the blades.

Either run may be by rotor-stator (its rotor's cells are turned back by the
rotor's angle, integrated from Rotor/Angular velocity in the run's
parameters.prm, and its absolute velocities made relative to the blades) or
by the rotating frame (its cells and velocities are already in the blades'
frame). Angles are counted from the blade along +x in the direction the
blades turn; "ahead" is the side the blade moves towards. The two blades
are averaged: each profile at angle phi is the mean of phi and phi + 180.

    scripts/compare-mixer.py RUN_A RUN_B [--time T] [--out DIR] [--prefix NAME]
"""
import argparse
import importlib
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np
from scipy.interpolate import LinearNDInterpolator
from scipy.spatial import cKDTree

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
vtu = importlib.import_module("compare-drum-gravity")

R_LINE = 0.08          # m, the paper's cylinder of Figs 11-13
SURFACE = 0.3          # alpha_p of the bed's surface
ANGLES = (37.5, 60.0)  # degrees ahead of the blade (Figs 12, 14)
HEIGHTS = (0.010, 0.026)


def parameter(run, name):
    """The value of `set name = ...` in the run's parameters.prm."""
    with open(os.path.join(run, "parameters.prm")) as f:
        for line in f:
            m = re.match(r"\s*set\s+%s\s*=\s*(.*?)\s*(#.*)?$" % re.escape(name), line)
            if m:
                return m.group(1)
    raise SystemExit("%s: no '%s' in parameters.prm" % (run, name))


def omega_of(run):
    """Rotor/Angular velocity as a function of t (a muparser expression in t
    with min, max and the arithmetic the case files use)."""
    expr = parameter(run, "Angular velocity").replace("^", "**")
    env = {"min": np.minimum, "max": np.maximum, "sin": np.sin, "cos": np.cos,
           "exp": np.exp, "pi": math.pi}
    return lambda t: np.asarray(eval(expr, env, {"t": np.asarray(t, dtype=float)}), dtype=float) \
        * np.ones_like(np.asarray(t, dtype=float))


def rotor_angle(run, t):
    """The angle the rotor has turned by at t: the integral of omega."""
    s = np.linspace(0., t, 200001)
    w = omega_of(run)(s)
    return float(np.sum(0.5 * (w[1:] + w[:-1]) * np.diff(s)))


def read_cells(pvtu_paths):
    """Cell centres (n, 3), volumes (n,) and fields of one output time."""
    centres, volumes, fields = [], [], {}
    for p in pvtu_paths:
        root = ET.parse(p).getroot()
        for piece in root.iter("Piece"):
            path = os.path.join(os.path.dirname(p), piece.get("Source"))
            r = ET.parse(path).getroot()
            compressed = r.get("compressor") is not None
            ht = "<u8" if r.get("header_type") == "UInt64" else "<u4"
            pc = r.find("UnstructuredGrid/Piece")
            arr = lambda n: vtu.read_data_array(n, compressed, ht)
            pts = arr(pc.find("Points/DataArray")).reshape(-1, 3).astype(float)
            cells = {a.get("Name"): arr(a) for a in pc.find("Cells")}
            idx = cells["connectivity"].astype(np.int64).reshape(-1, 8)
            x = pts[idx]
            centres.append(x.mean(axis=1))
            # An extruded hexahedron: its lower quadrilateral times its height.
            q = x[:, :4, :2][:, [0, 1, 3, 2]]
            area = 0.5 * np.abs(np.sum(q[:, :, 0] * np.roll(q[:, :, 1], -1, axis=1)
                                       - np.roll(q[:, :, 0], -1, axis=1) * q[:, :, 1], axis=1))
            volumes.append(area * (x[:, 4:, 2].mean(axis=1) - x[:, :4, 2].mean(axis=1)))
            for a in pc.find("PointData"):
                v = arr(a).astype(float)
                if len(v) == len(pts):
                    fields.setdefault(a.get("Name"), []).append(v[idx].mean(axis=1))
    return (np.concatenate(centres), np.concatenate(volumes),
            {k: np.concatenate(v) for k, v in fields.items()})


class Run:
    """One run at one output time, in the blades' frame."""

    def __init__(self, run, t_wanted):
        self.run = run
        self.method = parameter(run, "Rotation method")
        outputs = vtu.read_pvd(run)
        t, files = min(outputs, key=lambda o: abs(o[0] - t_wanted)) if t_wanted is not None \
            else outputs[-1]
        self.t = t
        x, self.volume, f = read_cells(files)
        self.alpha = f["alpha_p"]
        u = np.stack([f["u_p_x"], f["u_p_y"], f["u_p_z"]], axis=1)
        w = float(omega_of(run)(t))
        self.omega = w
        if self.method == "rotating-frame":
            self.angle = 0.
            xb, ub = x, u                       # already relative to the blades
        else:
            self.angle = rotor_angle(run, t)
            c, s = math.cos(-self.angle), math.sin(-self.angle)
            turn = lambda v: np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1],
                                       v[:, 2]], axis=1)
            xb, ub = turn(x), turn(u)
            ub[:, 0] += w * xb[:, 1]            # minus omega e_z x x
            ub[:, 1] -= w * xb[:, 0]
        self.x, self.u = xb, ub
        r = np.hypot(xb[:, 0], xb[:, 1])
        self.u_theta = (-xb[:, 1] * ub[:, 0] + xb[:, 0] * ub[:, 1]) / r
        monitor = vtu.read_monitor(run)
        self.mass = float(monitor["particle_mass"][np.argmin(np.abs(monitor["time"] - t))])
        self._interp = None

    def interp(self, values, pts):
        """Linear interpolation of cell values at points (NaN outside the
        cell centres' hull: outside it scipy searches every simplex, which
        made a picture take minutes)."""
        if self._interp is None:
            self._interp = LinearNDInterpolator(self.x, np.zeros(len(self.x)))
            r = np.hypot(self.x[:, 0], self.x[:, 1])
            # inside the polygon of the outermost centres, and their z range
            self._hull = (r.max() * math.cos(math.pi / 48), self.x[:, 2].min(), self.x[:, 2].max())
        self._interp.values = np.ascontiguousarray(values, dtype=float).reshape(-1, 1)
        pts = np.asarray(pts, dtype=float)
        shape = pts.shape[:-1]
        pts = pts.reshape(-1, 3)
        r_max, z0, z1 = self._hull
        inside = (np.hypot(pts[:, 0], pts[:, 1]) <= r_max) & (pts[:, 2] >= z0) & (pts[:, 2] <= z1)
        out = np.full(len(pts), np.nan)
        out[inside] = self._interp(pts[inside]).ravel()
        return out.reshape(shape)


def line_points(r, phi_deg, z):
    phi = np.radians(phi_deg)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=-1)


def surface_heights(run, phis, zs):
    """Height where alpha_p falls through SURFACE coming down each vertical
    line at r = R_LINE."""
    P, Z = np.meshgrid(phis, zs, indexing="ij")
    a = run.interp(run.alpha, line_points(R_LINE, P, Z).reshape(-1, 3)).reshape(P.shape)
    h = np.full(len(phis), np.nan)
    for i in range(len(phis)):
        col = a[i]
        for k in range(len(zs) - 1, 0, -1):
            if np.isfinite(col[k - 1]) and col[k - 1] >= SURFACE > col[k]:
                f = (col[k - 1] - SURFACE) / (col[k - 1] - col[k])
                h[i] = zs[k - 1] + f * (zs[k] - zs[k - 1])
                break
    return h


def both_blades(run, values, pts_of_phi, phi):
    """The mean of a profile at phi and phi + 180 (the two blades)."""
    return 0.5 * (run.interp(values, pts_of_phi(phi)) + run.interp(values, pts_of_phi(phi + 180.)))


def rel_l2(a, b):
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.linalg.norm(a[ok] - b[ok]) / max(np.linalg.norm(b[ok]), 1e-300))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_a")
    ap.add_argument("run_b")
    ap.add_argument("--time", type=float, help="output time [s] (default: each run's last)")
    ap.add_argument("--out", default=".", help="folder of the figures")
    ap.add_argument("--prefix", default="mixer", help="first part of the figures' names")
    ap.add_argument("--label-a")
    ap.add_argument("--label-b")
    args = ap.parse_args()
    runs = [Run(args.run_a, args.time), Run(args.run_b, args.time)]
    labels = [args.label_a or runs[0].method, args.label_b or runs[1].method]
    os.makedirs(args.out, exist_ok=True)
    for lab, r in zip(labels, runs):
        print("%s: %s at t = %.4f s, rotor angle %.4f rad, omega %.4f rad/s, particles %.6f kg"
              % (lab, r.run, r.t, r.angle, r.omega, r.mass))

    # The torques of the monitor against time (blades: id 4; the vessel's
    # wall 0 and floor 2, the shaft 1).
    fig, ax = plt.subplots(figsize=(8, 4))
    names = {"torque_4": "blades", "torque_2": "floor", "torque_0": "vessel wall",
             "torque_1": "shaft"}
    for lab, r, style in zip(labels, runs, ("-", "--")):
        mon = vtu.read_monitor(r.run)
        late = mon["time"] >= mon["time"][-1] - 1.0
        for col, name in names.items():
            if col in mon:
                ax.plot(mon["time"], mon[col], style, label="%s, %s" % (name, lab))
        if "torque_4" in mon:
            print("%s: torque on the blades over the last second %.3f N m (min %.3f, max %.3f); "
                  "floor %.3f, vessel wall %.3f, shaft %.2e N m"
                  % (lab, np.mean(mon["torque_4"][late]), np.min(mon["torque_4"][late]),
                     np.max(mon["torque_4"][late]), np.mean(mon["torque_2"][late]),
                     np.mean(mon["torque_0"][late]), np.mean(mon["torque_1"][late])))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("torque of the flow on the wall about z [N m]")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, args.prefix + "-torque.png"), dpi=120)

    # Cell by cell over the rotor (r < R_j), where the cells coincide.
    a, b = runs
    tree = cKDTree(b.x)
    d, j = tree.query(a.x)
    same = (d < 1e-7) & (np.hypot(a.x[:, 0], a.x[:, 1]) < 0.1235)
    w = a.volume[same]
    da = np.sqrt(np.sum(w * (a.alpha[same] - b.alpha[j[same]]) ** 2) / np.sum(w * b.alpha[j[same]] ** 2))
    mom_a, mom_b = a.alpha[same, None] * a.u[same], b.alpha[j[same], None] * b.u[j[same]]
    du = np.sqrt(np.sum(w[:, None] * (mom_a - mom_b) ** 2) / np.sum(w[:, None] * mom_b ** 2))
    print("over the rotor's %d coinciding cells: relative L2 of alpha_p %.4f, of alpha_p u_p "
          "relative to the blades %.4f" % (np.sum(same), da, du))

    # Bed height at r = 0.08 m against the angle (Fig 11).
    phis = np.arange(0., 360., 1.)
    zs = np.linspace(0.0005, 0.0995, 397)
    heights = [surface_heights(r, phis, zs) for r in runs]
    dh = np.abs(heights[0] - heights[1])
    print("bed surface at r = %.2f m (alpha_p = %.1f): mean %.2f / %.2f mm, range %.2f-%.2f / "
          "%.2f-%.2f mm; largest difference %.2f mm, mean %.2f mm"
          % (R_LINE, SURFACE, 1e3 * np.nanmean(heights[0]), 1e3 * np.nanmean(heights[1]),
             1e3 * np.nanmin(heights[0]), 1e3 * np.nanmax(heights[0]),
             1e3 * np.nanmin(heights[1]), 1e3 * np.nanmax(heights[1]),
             1e3 * np.nanmax(dh), 1e3 * np.nanmean(dh)))
    # The heap's slope: the surface at r = 0.08 m falls from its crest ahead
    # of a blade to its trough behind the next one; the angle of the line
    # fitted along the arc s = r phi between 25 % and 75 % of that fall.
    for h, lab in zip(heights, labels):
        slopes = []
        for start in (0., 180.):
            sel = (phis >= start) & (phis < start + 180.) & np.isfinite(h)
            ph, hh = phis[sel], h[sel]
            crest, trough = np.argmax(hh), np.argmin(hh)
            if trough <= crest:
                continue
            fall = hh[crest] - hh[trough]
            band = (np.arange(len(hh)) >= crest) & (np.arange(len(hh)) <= trough) & \
                (hh <= hh[crest] - 0.25 * fall) & (hh >= hh[trough] + 0.25 * fall)
            if np.sum(band) >= 3:
                k = np.polyfit(np.radians(ph[band]) * R_LINE, hh[band], 1)[0]
                slopes.append(math.degrees(math.atan(-k)))
        print("%s: heap slope at r = %.2f m behind its crest %s deg (crest %.1f mm at %.0f deg)"
              % (lab, R_LINE, " / ".join("%.1f" % v for v in slopes),
                 1e3 * np.nanmax(h), phis[np.nanargmax(h)]))
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for h, lab in zip(heights, labels):
        ax.plot(phis, 1e3 * h, label=lab)
    half = math.degrees(0.005 / R_LINE)
    for c in (0., 180.):
        ax.axvspan(c - half, c + half, color="0.8")
    ax.set_xlabel("angle from the blade, in the direction of rotation [deg]")
    ax.set_ylabel("bed surface at r = 0.08 m [mm]")
    ax.set_title("t = %.2f s (grey: the blades)" % runs[0].t)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, args.prefix + "-bed-height.png"), dpi=120)

    # u_theta relative to the blades, along r and along z (Figs 12, 14).
    rr = np.linspace(0.02, 0.12, 81)
    zz = np.linspace(0.001, 0.06, 119)
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    for i, phi in enumerate(ANGLES):
        for k, z in enumerate(HEIGHTS):
            ax = axes[i, k]
            prof = [both_blades(r, r.u_theta, lambda p: line_points(rr, p, np.full_like(rr, z)), phi)
                    for r in runs]
            for p, lab in zip(prof, labels):
                ax.plot(rr, p, label=lab)
            print("u_theta - omega r at %.1f deg, z = %.3f m along r: relative L2 difference %.4f "
                  "(|u| up to %.3f m/s)" % (phi, z, rel_l2(prof[0], prof[1]), np.nanmax(np.abs(prof[1]))))
            ax.set_title("%.1f deg ahead, z = %.3f m" % (phi, z))
            ax.set_xlabel("r [m]")
            ax.set_ylabel("u_theta,p - omega r [m/s]")
        ax = axes[i, 2]
        prof = [both_blades(r, r.u_theta, lambda p: line_points(np.full_like(zz, R_LINE), p, zz), phi)
                for r in runs]
        for p, lab in zip(prof, labels):
            ax.plot(p, zz, label=lab)
        print("u_theta - omega r at %.1f deg, r = %.2f m along z: relative L2 difference %.4f"
              % (phi, R_LINE, rel_l2(prof[0], prof[1])))
        ax.set_title("%.1f deg ahead, r = %.2f m" % (phi, R_LINE))
        ax.set_xlabel("u_theta,p - omega r [m/s]")
        ax.set_ylabel("z [m]")
    axes[0, 0].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, args.prefix + "-u-theta.png"), dpi=120)

    # Pictures: the surface from above, the unrolled cylinder r = 0.08 m,
    # and the vertical cut y = 0 through the blades.
    fig, axes = plt.subplots(3, 2, figsize=(12, 12))
    X, Y = np.meshgrid(np.linspace(-0.124, 0.124, 81), np.linspace(-0.124, 0.124, 81))
    zs = np.linspace(0.02, 0.07, 101)
    inside = (np.hypot(X, Y) < 0.1235) & (np.hypot(X, Y) > 0.017)
    s = np.radians(phis) * R_LINE
    zc = np.linspace(0.001, 0.07, 70)
    S, Zc = np.meshgrid(np.arange(0., 360., 3.), zc)
    for col, (r, lab) in enumerate(zip(runs, labels)):
        H = np.full(X.shape, np.nan)
        for i in range(X.shape[0]):
            pts = np.stack([np.repeat(X[i][:, None], len(zs), 1), np.repeat(Y[i][:, None], len(zs), 1),
                            np.repeat(zs[None, :], X.shape[1], 0)], axis=-1).reshape(-1, 3)
            a_col = r.interp(r.alpha, pts).reshape(X.shape[1], len(zs))
            for j in range(X.shape[1]):
                if not inside[i, j]:
                    continue
                c = a_col[j]
                above = np.where((c[:-1] >= SURFACE) & (c[1:] < SURFACE))[0]
                if len(above):
                    k = above[-1]
                    H[i, j] = zs[k] + (c[k] - SURFACE) / (c[k] - c[k + 1]) * (zs[k + 1] - zs[k])
        im = axes[0, col].pcolormesh(X, Y, 1e3 * H, shading="auto", vmin=30, vmax=60, cmap="viridis")
        axes[0, col].set_aspect("equal")
        axes[0, col].set_title("%s: bed surface height [mm] (alpha_p = 0.3)" % lab)
        fig.colorbar(im, ax=axes[0, col])
        pts = line_points(R_LINE, S, Zc).reshape(-1, 3)
        A = r.interp(r.alpha, pts).reshape(S.shape)
        ut = r.interp(r.u_theta, pts).reshape(S.shape)
        uz = r.interp(r.u[:, 2], pts).reshape(S.shape)
        im = axes[1, col].pcolormesh(S, 1e3 * Zc, A, shading="auto", vmin=0, vmax=0.64, cmap="YlOrBr")
        m = A > 0.05
        axes[1, col].quiver(S[m][::2], 1e3 * Zc[m][::2], ut[m][::2], uz[m][::2], scale=3, width=0.002)
        axes[1, col].set_title("%s: r = 0.08 m unrolled, alpha_p, (u_theta - omega r, u_z)" % lab,
                               fontsize=9)
        axes[1, col].set_xlabel("angle from the blade [deg]")
        axes[1, col].set_ylabel("z [mm]")
        fig.colorbar(im, ax=axes[1, col])
        xc = np.linspace(-0.124, 0.124, 200)
        XC, ZC = np.meshgrid(xc, zc)
        pts = np.stack([XC, np.zeros_like(XC), ZC], axis=-1).reshape(-1, 3)
        A = r.interp(r.alpha, pts).reshape(XC.shape)
        A[(np.abs(XC) < 0.1225) & (np.abs(XC) > 0.016) & (ZC > 0.002) & (ZC < 0.042)] = np.nan
        A[np.abs(XC) < 0.016] = np.nan
        im = axes[2, col].pcolormesh(1e3 * XC, 1e3 * ZC, A, shading="auto", vmin=0, vmax=0.64,
                                     cmap="YlOrBr")
        axes[2, col].set_title("%s: alpha_p on the cut through the blades (white)" % lab)
        axes[2, col].set_xlabel("x in the blades' frame [mm]")
        axes[2, col].set_ylabel("z [mm]")
        fig.colorbar(im, ax=axes[2, col])
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, args.prefix + "-fields.png"), dpi=100)
    print("figures: %s" % ", ".join(os.path.join(args.out, args.prefix + n) for n in
                                     ("-bed-height.png", "-u-theta.png", "-fields.png",
                                      "-torque.png")))


if __name__ == "__main__":
    main()
