#!/usr/bin/python3
"""The rotating drum with gravity (prm/drum-gravity/*.prm) against the
measured velocity profile of Alizadeh et al. (2013), and one method against
the other.

    compare-drum-gravity.py [--data CSV] [--omega 1.2147] [--radius 0.12]
                            [--revolutions 1] [--out-dir DIR] RUN [RUN_B]
    compare-drum-gravity.py --height H --slab ZMIN,ZMAX ... RUN3D [RUN_B]

A 3D drum (its axis along z, --height long) is analysed on the slab of
cells whose centres lie in ZMIN <= z <= ZMAX, taken as one 2D drum. A run
by the rotating frame (--rotating-frame for RUN, --rotating-frame-b for
RUN_B) is turned back into the absolute frame, its cells by omega t and its
absolute velocity with them.

For each run folder (solution.pvd and its VTU files, monitor.csv):
  - averages the fields over the last --revolutions turns of the drum (the
    flow is steady in the drum's frame, not in time, cell by cell on a
    turning rotor, so every output is first sampled on one fixed grid of
    --grid spacing: the value of the cell whose centre is nearest), the
    particle velocity weighted by alpha_p;
  - finds the free surface where the averaged alpha_p crosses half its bed
    value (the median of alpha_p where it exceeds 0.45), on vertical lines
    over the middle of the drum (|x| <= --surface-half-width), and fits a
    line to it: the dynamic angle of repose and its distance to the axis;
  - samples, along the normal to that line through the axis, the particle
    velocity parallel to it (positive downslope) against the signed distance
    y along the normal (axis 0, wall -R), the measurement's coordinates; and
    compares it with the measured points: relative L2 difference
    ||u - u_exp|| / ||u_exp||, largest |u - u_exp|, the share of points
    within +-10 % of the measured value, the depth of the flowing layer (from
    the surface to the zero-velocity line), the zero-velocity line's y;
  - the charge: particle mass per unit depth at the first step (monitor.csv)
    against rho_p times the integral over the disc of the run's Particles/
    Initial volume fraction (from its parameters.prm), and against rho_p
    --bed times the segment below y = -(--fill-depth); and what sampling
    that expression at each cell centre alone gives on the first VTU;
  - the steadiness: the averaged profile of each of the last revolutions,
    and the monitor's largest particle speed over the run.
With two runs, also the relative L2 difference of the time-averaged fields
(alpha_p and both components of the particle velocity, over the grid) and
of the profile, RUN against RUN_B.
Writes drum-gravity-profile.png (both runs, the measured points with the
+-10 % band), drum-gravity-alpha_p.png (the first run's averaged alpha_p and
particle velocity with the fitted surface and the normal) and
drum-gravity-monitor.png (the largest particle speed against time) to
--out-dir. The sampling uses scipy's k-d tree where scipy is installed (a
few seconds for two runs), otherwise a search with numpy alone (minutes).
Exit status 0; the numbers are the result.
"""
import argparse
import base64
import csv
import math
import os
import re
import xml.etree.ElementTree as ET
import zlib

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_DATA = os.path.join(HERE, "..", "..", "shared", "validation-data",
                            "alizadeh2013_rpt_velocity_profile_digitized.csv")

VTK_TYPES = {"Float32": "<f4", "Float64": "<f8", "Int32": "<i4", "Int64": "<i8",
             "UInt8": "<u1", "UInt32": "<u4", "UInt64": "<u8", "Int8": "<i1"}


# ---------------------------------------------------------------- reading

def read_data_array(node, compressed, header_type):
    """The values of one <DataArray>: ascii, or base64 binary (zlib-compressed
    blocks as deal.II and VTK write them, or raw with a length header)."""
    dtype = np.dtype(VTK_TYPES[node.get("type")])
    text = "".join((node.text or "").split())
    if node.get("format", "ascii") == "ascii":
        return np.array(text.split(), dtype=dtype)
    hsize = np.dtype(header_type).itemsize
    if not compressed:
        raw = base64.b64decode(text)
        n = int(np.frombuffer(raw[:hsize], dtype=header_type)[0])
        return np.frombuffer(raw[hsize:hsize + n], dtype=dtype)

    # The header (number of blocks, block size, last block size, the
    # compressed size of each block) is encoded on its own, then the blocks.
    def b64_len(nbytes):
        return 4 * ((nbytes + 2) // 3)

    first = base64.b64decode(text[:b64_len(3 * hsize)])
    n_blocks = int(np.frombuffer(first[:hsize], dtype=header_type)[0])
    header_bytes = (3 + n_blocks) * hsize
    header = np.frombuffer(base64.b64decode(text[:b64_len(header_bytes)])[:header_bytes],
                           dtype=header_type)
    sizes = header[3:3 + n_blocks]
    body = base64.b64decode(text[b64_len(header_bytes):])
    out, pos = [], 0
    for s in sizes:
        out.append(zlib.decompress(body[pos:pos + int(s)]))
        pos += int(s)
    return np.frombuffer(b"".join(out), dtype=dtype)


def read_vtu(path):
    """Cells of one .vtu piece: centroids (n, 2), polygon areas (n,), and each
    field's value per cell (point data of deal.II's patches: every vertex of
    a cell carries the cell's value; cell data is taken as it is)."""
    root = ET.parse(path).getroot()
    compressed = root.get("compressor") is not None
    header_type = "<u8" if root.get("header_type") == "UInt64" else "<u4"
    piece = root.find("UnstructuredGrid/Piece")
    arr = lambda node: read_data_array(node, compressed, header_type)
    pts3 = arr(piece.find("Points/DataArray")).reshape(-1, 3).astype(float)
    pts = pts3[:, :2]
    cells = {a.get("Name"): arr(a) for a in piece.find("Cells")}
    conn = cells["connectivity"].astype(np.int64)
    offsets = cells["offsets"].astype(np.int64)
    starts = np.concatenate([[0], offsets[:-1]])
    nv = offsets - starts
    if not np.all(nv == nv[0]):
        raise SystemExit("%s: cells of different vertex counts are not supported" % path)
    idx = conn.reshape(len(offsets), nv[0])
    # deal.II's quadrilaterals in VTK order (counter-clockwise): shoelace.
    # A hexahedron of a drum extruded along z: its lower face's area times
    # its height over the drum's (--height), an area per unit depth, and its
    # centre's z in the fields as "_z" (for --slab).
    face = idx[:, :4]
    px, py = pts[face, 0], pts[face, 1]
    area = 0.5 * np.abs(np.sum(px * np.roll(py, -1, axis=1) - np.roll(px, -1, axis=1) * py, axis=1))
    centre = np.stack([pts[idx, 0].mean(axis=1), pts[idx, 1].mean(axis=1)], axis=1)
    z = pts3[idx, 2]
    if nv[0] == 8:
        area = area * (z.max(axis=1) - z.min(axis=1)) / HEIGHT[0]
    fields = {}
    pd = piece.find("PointData")
    if pd is not None:
        for a in pd:
            v = arr(a).astype(float)
            if len(v) == len(pts):
                fields[a.get("Name")] = v[idx].mean(axis=1)
    cd = piece.find("CellData")
    if cd is not None:
        for a in cd:
            v = arr(a).astype(float)
            if len(v) == len(offsets):
                fields[a.get("Name")] = v
    fields["_z"] = z.mean(axis=1)
    return centre, area, fields


# A run by the rotating frame (--rotating-frame): its cells are at rest in
# the frame that turns at omega t, its absolute velocity (u_p_abs_*) in the
# frame's components.
FRAME = [False]


def in_the_drum(t, centre, area, fields, omega):
    """The cells and the particle velocity of an output at time t in the
    absolute frame: as they are, or turned by omega t (--rotating-frame)."""
    if not FRAME[0]:
        return centre, area, fields
    c, s = math.cos(omega * t), math.sin(omega * t)
    turn = lambda x, y: (c * x - s * y, s * x + c * y)
    x, y = turn(centre[:, 0], centre[:, 1])
    fields = dict(fields)
    fields["u_p_x"], fields["u_p_y"] = turn(fields["u_p_abs_x"], fields["u_p_abs_y"])
    return np.stack([x, y], axis=1), area, fields


# A 3D run: the drum's length [m] (--height), and the slab of cells whose
# centres lie in zmin <= z <= zmax that the fields are taken from (--slab).
HEIGHT = [1.0]
SLAB = [None]


def read_snapshot(pvtu_paths, whole=False):
    """All pieces of one output time (the stator's and the rotor's .pvtu); in
    3D the cells of --slab only, unless whole."""
    centres, areas, fields = [], [], {}
    for p in pvtu_paths:
        root = ET.parse(p).getroot()
        for piece in root.iter("Piece"):
            c, a, f = read_vtu(os.path.join(os.path.dirname(p), piece.get("Source")))
            centres.append(c)
            areas.append(a)
            for k, v in f.items():
                fields.setdefault(k, []).append(v)
    centre, area = np.concatenate(centres), np.concatenate(areas)
    fields = {k: np.concatenate(v) for k, v in fields.items()}
    if SLAB[0] is not None and not whole:
        keep = (fields["_z"] >= SLAB[0][0]) & (fields["_z"] <= SLAB[0][1])
        centre, area = centre[keep], area[keep]
        fields = {k: v[keep] for k, v in fields.items()}
    return centre, area, fields


def read_pvd(run):
    """[(t, [pvtu files])] of a run folder, in time order."""
    root = ET.parse(os.path.join(run, "solution.pvd")).getroot()
    by_time = {}
    for ds in root.iter("DataSet"):
        by_time.setdefault(float(ds.get("timestep")), []).append(os.path.join(run, ds.get("file")))
    return sorted(by_time.items())


def read_monitor(run):
    with open(os.path.join(run, "monitor.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def read_measurement(path):
    with open(path) as f:
        rows = [l for l in f if not l.startswith("#")]
    rec = list(csv.DictReader(rows))
    y = np.array([float(r["y_m"]) for r in rec])
    u = np.array([float(r["u_parallel_m_s"]) for r in rec])
    order = np.argsort(y)
    return y[order], u[order]


# ------------------------------------------------------------- sampling

def nearest_cells(centres, points, chunk=2048):
    """Index of the cell whose centre is nearest to each point (scipy's
    k-d tree where there is one, else by brute force)."""
    try:
        from scipy.spatial import cKDTree
        return cKDTree(centres).query(points)[1]
    except ImportError:
        pass
    out = np.empty(len(points), dtype=np.int64)
    for i in range(0, len(points), chunk):
        p = points[i:i + chunk]
        d = ((p[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2)
        out[i:i + chunk] = d.argmin(axis=1)
    return out


class Grid:
    """A square grid of points over the drum (those within radius - h/2)."""

    def __init__(self, radius, h):
        n = int(math.ceil(radius / h))
        self.x1 = (np.arange(-n, n + 1)) * h
        X, Y = np.meshgrid(self.x1, self.x1, indexing="ij")
        self.X, self.Y = X, Y
        self.inside = X ** 2 + Y ** 2 < (radius - 0.5 * h) ** 2
        self.points = np.stack([X[self.inside], Y[self.inside]], axis=1)
        self.h = h

    def to_array(self, values):
        a = np.full(self.X.shape, np.nan)
        a[self.inside] = values
        return a

    def interpolate(self, values, pts):
        """Bilinear interpolation of grid values (NaN outside) at pts."""
        a = self.to_array(values)
        x0 = self.x1[0]
        fx = (pts[:, 0] - x0) / self.h
        fy = (pts[:, 1] - x0) / self.h
        i = np.clip(np.floor(fx).astype(int), 0, len(self.x1) - 2)
        j = np.clip(np.floor(fy).astype(int), 0, len(self.x1) - 2)
        tx, ty = fx - i, fy - j
        v00, v10, v01, v11 = a[i, j], a[i + 1, j], a[i, j + 1], a[i + 1, j + 1]
        return ((1 - tx) * (1 - ty) * v00 + tx * (1 - ty) * v10 + (1 - tx) * ty * v01 + tx * ty * v11)


SAMPLED = {}  # the grid samples of each output read, by its files and slab


def average_run(run, grid, omega, revolutions, t_end=None):
    """The run's fields averaged over its last revolutions up to t_end (the
    last output), on the grid; the times averaged and all outputs."""
    snaps = read_pvd(run)
    if t_end is None:
        t_end = snaps[-1][0]
    period = 2 * math.pi / abs(omega)
    t0 = t_end - revolutions * period
    window = [(t, f) for t, f in snaps if t0 - 1e-9 <= t <= t_end + 1e-9]
    # Endpoints of a whole number of periods are the same state: weigh them
    # half (trapezoidal rule over the outputs).
    sums = {"alpha_p": 0, "ap_ux": 0, "ap_uy": 0}
    weights = 0
    for k, (t, files) in enumerate(window):
        key = (tuple(files), SLAB[0])
        if key not in SAMPLED:
            c, a, f = in_the_drum(t, *read_snapshot(files), omega)
            cell = nearest_cells(c, grid.points)
            al = f["alpha_p"][cell]
            SAMPLED[key] = {"alpha_p": al, "ap_ux": al * f["u_p_x"][cell],
                            "ap_uy": al * f["u_p_y"][cell]}
        vals = SAMPLED[key]
        w = 0.5 if k in (0, len(window) - 1) else 1.0
        for q in sums:
            sums[q] = sums[q] + w * vals[q]
        weights += w
    avg = {q: v / weights for q, v in sums.items()}
    safe = np.maximum(avg["alpha_p"], 1e-12)
    avg["u_p_x"] = avg["ap_ux"] / safe
    avg["u_p_y"] = avg["ap_uy"] / safe
    return avg, [t for t, _ in window], snaps


def bed_at_the_wall(run, window, omega):
    """The bed's speed at the wall over the outputs at the times `window`: on
    the cells of the outermost ring (centres within 0.5 mm of the largest
    radius) where alpha_p > 0.5, the alpha_p-weighted mean of u_theta/(omega r)
    (1: turning with the drum), and the share of those cells below 0.9."""
    ratio, weight, slow, n = 0.0, 0.0, 0, 0
    for t, files in read_pvd(run):
        if not any(abs(t - w) < 1e-9 for w in window):
            continue
        c, a, f = in_the_drum(t, *read_snapshot(files), omega)
        r = np.hypot(c[:, 0], c[:, 1])
        ring = (r > r.max() - 5e-4) & (f["alpha_p"] > 0.5)
        u_theta = (c[ring, 0] * f["u_p_y"][ring] - c[ring, 1] * f["u_p_x"][ring]) / r[ring]
        q = u_theta / (omega * r[ring])
        ratio += np.sum(f["alpha_p"][ring] * q)
        weight += np.sum(f["alpha_p"][ring])
        slow += int(np.sum(q < 0.9))
        n += int(np.sum(ring))
    return ratio / max(weight, 1e-300), slow / max(n, 1)


def free_surface(grid, alpha, half_width, bed=None):
    """The line where alpha_p crosses half its bed value, fitted over the
    vertical lines |x| <= half_width: (angle beta [rad], y at x = 0, bed
    value, crossing points)."""
    if bed is None:
        dense = alpha[alpha > 0.45]
        bed = float(np.median(dense)) if len(dense) else float(np.nanmax(alpha))
    level = 0.5 * bed
    A = grid.to_array(alpha)
    xs, ys = [], []
    for i, x in enumerate(grid.x1):
        if abs(x) > half_width:
            continue
        col = A[i, :]
        ok = ~np.isnan(col)
        yy, aa = grid.x1[ok], col[ok]
        # From the top down to the first value above the level.
        for j in range(len(aa) - 1, 0, -1):
            if aa[j] < level <= aa[j - 1]:
                t = (level - aa[j]) / (aa[j - 1] - aa[j])
                xs.append(x)
                ys.append(yy[j] + t * (yy[j - 1] - yy[j]))
                break
    xs, ys = np.array(xs), np.array(ys)
    slope, intercept = np.polyfit(xs, ys, 1)
    return math.atan(slope), intercept, bed, (xs, ys)


def profile(grid, avg, beta, radius, ds):
    """Along the normal to the surface through the axis: y from -R to +R/2,
    alpha_p and the particle velocity parallel to the surface (downslope
    positive)."""
    n = np.array([-math.sin(beta), math.cos(beta)])       # up, out of the bed
    t_down = -np.array([math.cos(beta), math.sin(beta)])  # along the surface
    if t_down[1] > 0:
        t_down = -t_down
    s = np.arange(-radius + grid.h, 0.5 * radius, ds)
    pts = s[:, None] * n[None, :]
    al = grid.interpolate(avg["alpha_p"], pts)
    ux = grid.interpolate(avg["ap_ux"], pts) / np.maximum(al, 1e-12)
    uy = grid.interpolate(avg["ap_uy"], pts) / np.maximum(al, 1e-12)
    u = ux * t_down[0] + uy * t_down[1]
    return s, al, u


def crossing(s, v, level, from_top=True):
    """The first s (scanning from the top, large s, or the bottom) where v
    crosses level, interpolated."""
    idx = range(len(s) - 1, 0, -1) if from_top else range(len(s) - 1)
    for j in idx:
        a, b = (j, j - 1) if from_top else (j, j + 1)
        if np.isnan(v[a]) or np.isnan(v[b]):
            continue
        if (v[a] - level) * (v[b] - level) <= 0 and v[a] != v[b]:
            return s[a] + (level - v[a]) / (v[b] - v[a]) * (s[b] - s[a])
    return float("nan")


def initial_expression(run):
    """Particles/Initial volume fraction as the run's parameters.prm has it."""
    section = []
    with open(os.path.join(run, "parameters.prm")) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line.startswith("subsection "):
                section.append(line[len("subsection "):].strip())
            elif line == "end":
                section.pop()
            elif section == ["Particles"] and re.match(r"set\s+Initial volume fraction\s*=", line):
                return line.split("=", 1)[1].strip()
    raise SystemExit("%s/parameters.prm: no Particles/Initial volume fraction" % run)


def muparser_to_numpy(expression):
    """f(x, y) from a muparser expression of x, y (the subset the case files
    use: arithmetic, ^, if(), comparisons, &&, ||, the usual functions)."""
    text = expression.replace("^", "**").replace("&&", "&").replace("||", "|")
    text = re.sub(r"\bif\s*\(", "_if(", text)
    names = {"_if": lambda c, a, b: np.where(c, a, b), "pi": math.pi, "sqrt": np.sqrt,
             "exp": np.exp, "log": np.log, "sin": np.sin, "cos": np.cos, "tan": np.tan,
             "tanh": np.tanh, "abs": np.abs, "min": np.minimum, "max": np.maximum}

    def f(x, y):
        with np.errstate(all="ignore"):
            return np.broadcast_to(np.asarray(eval(text, {"__builtins__": {}}, dict(names, x=x, y=y)),
                                              dtype=float), np.shape(x))
    return f


def integrate_over_disc(f, radius, rows=20000, cols=400):
    """The integral of f(x, y) over the disc: midpoint rows in y, each over its
    exact chord with midpoint points in x."""
    total = 0.0
    for k in range(0, rows, 1000):
        y = -radius + (np.arange(k, min(k + 1000, rows)) + 0.5) * 2 * radius / rows
        half = np.sqrt(radius ** 2 - y ** 2)
        t = (np.arange(cols) + 0.5) / cols
        X = -half[:, None] + 2 * half[:, None] * t[None, :]
        Y = np.broadcast_to(y[:, None], X.shape)
        total += np.sum(f(X, Y).mean(axis=1) * 2 * half) * 2 * radius / rows
    return total


def segment_area(radius, depth):
    return radius ** 2 * math.acos(depth / radius) - depth * math.sqrt(radius ** 2 - depth ** 2)


# ------------------------------------------------------------------ main

def analyse(run, args, grid, y_exp, u_exp):
    print("== %s" % run)
    avg, window, snaps = average_run(run, grid, args.omega, args.revolutions)
    period = 2 * math.pi / abs(args.omega)
    print("averaged over %d outputs, t = %.3f .. %.3f s (%.2f revolutions of %.3f s)" % (
        len(window), window[0], window[-1], (window[-1] - window[0]) / period, period))
    beta, y0, bed, pts = free_surface(grid, avg["alpha_p"], args.surface_half_width)
    print("bed alpha_p (median where > 0.45): %.4f; surface where alpha_p = %.4f" % (bed, bed / 2))
    print("dynamic angle of repose: %.2f deg (fitted over |x| <= %.3f m, %d lines); "
          "surface line %.4f m from the axis" % (
              math.degrees(beta), args.surface_half_width, len(pts[0]), abs(y0) * math.cos(beta)))
    s, al, u = profile(grid, avg, beta, args.radius, args.ds)
    s_surface = crossing(s, al, bed / 2, from_top=True)
    # The zero-velocity line: the first sign change of u below the surface.
    below = s < s_surface
    s_zero = crossing(s[below], u[below], 0.0, from_top=True)
    u_sim = np.interp(y_exp, s, u)
    diff = u_sim - u_exp
    rel_l2 = math.sqrt(np.sum(diff ** 2) / np.sum(u_exp ** 2))
    within = np.mean(np.abs(diff) <= 0.1 * np.abs(u_exp))
    res = {"beta": math.degrees(beta), "bed": bed, "s_surface": s_surface, "s_zero": s_zero,
           "depth": s_surface - s_zero, "rel_l2": rel_l2, "max_diff": np.max(np.abs(diff)),
           "y_max_diff": y_exp[np.argmax(np.abs(diff))], "within": within,
           "u_surface": float(np.interp(s_surface, s, u)), "s": s, "u": u, "alpha": al,
           "avg": avg, "surface_pts": pts, "y0": y0, "u_sim": u_sim}
    print("along the normal: surface (alpha_p = %.3f) at y = %.4f m, zero velocity at y = %.4f m: "
          "flowing layer %.4f m deep; u at the surface %.4f m/s" % (
              bed / 2, s_surface, s_zero, s_surface - s_zero, res["u_surface"]))
    print("against the measurement (%d points): relative L2 %.3f, largest |diff| %.4f m/s "
          "(at y = %.4f m), %.0f %% of points within +-10 %%" % (
              len(y_exp), rel_l2, res["max_diff"], res["y_max_diff"], 100 * within))

    res["wall_ratio"], res["wall_slow"] = bed_at_the_wall(run, window, args.omega)
    print("the bed at the wall (outermost cells, alpha_p > 0.5): u_theta/(omega r) %.4f, "
          "%.0f %% of them below 0.9" % (res["wall_ratio"], 100 * res["wall_slow"]))

    # Steadiness: each of the last revolutions on its own.
    t_last = snaps[-1][0]
    n_rev = int((t_last - snaps[0][0]) / period + 1e-9)
    for k in range(min(n_rev, args.steadiness_revolutions)):
        t_end = t_last - k * period
        a_k, _, _ = average_run(run, grid, args.omega, 1, t_end=t_end)
        b_k, _, _, _ = free_surface(grid, a_k["alpha_p"], args.surface_half_width)
        s_k, al_k, u_k = profile(grid, a_k, beta, args.radius, args.ds)
        ok = ~np.isnan(u) & ~np.isnan(u_k) & (al > 0.3)
        print("  revolution ending at t = %.2f s: angle %.3f deg, profile relative L2 against the "
              "last revolution's %.2e" % (t_end, math.degrees(b_k),
                                          math.sqrt(np.sum((u_k[ok] - u[ok]) ** 2) / np.sum(u[ok] ** 2))))

    # Steadiness in the monitor: the largest particle speed over each revolution.
    mon_t = read_monitor(run)
    t = mon_t["time"]
    for k in range(min(n_rev, args.steadiness_revolutions) - 1, -1, -1):
        m = (t > t_last - (k + 1) * period) & (t <= t_last - k * period)
        if np.any(m):
            v = mon_t["max_u_p"][m]
            print("  monitor, t = %.2f .. %.2f s: largest particle speed %.5f +- %.1e m/s "
                  "(mean +- std over %d steps)" % (t_last - (k + 1) * period, t_last - k * period,
                                                  v.mean(), v.std(), m.sum()))

    # The charge: the expression of the run's parameters.prm integrated over
    # the disc (rows of exact chords, fine enough to be exact to 1e-6),
    # against the particle mass per unit depth of the monitor's first row
    # and against alpha_p sampled at each cell centre of the first VTU.
    mon = read_monitor(run)
    expression = initial_expression(run)
    alpha0 = muparser_to_numpy(expression)
    exact = args.rho_p * integrate_over_disc(alpha0, args.radius)
    m0 = mon["particle_mass"][0] / HEIGHT[0]
    a_seg = segment_area(args.radius, args.fill_depth)
    print("charge: Initial volume fraction = '%s'" % expression)
    print("charge: particle mass per unit depth %.6f kg/m (monitor, t = %g s), exact integral of the "
          "expression %.6f kg/m: relative error %.2e; against rho_p 0.59 times the segment "
          "below y = -%g m (%.6f kg/m): %.4f" % (
              m0, mon["time"][0], exact, m0 / exact - 1, args.fill_depth,
              args.rho_p * args.bed * a_seg, m0 / (args.rho_p * args.bed * a_seg) - 1))
    res["charge_error"] = m0 / exact - 1
    res["mass_change"] = np.max(np.abs(mon["particle_mass"] / mon["particle_mass"][0] - 1))
    print("largest relative change of the particle mass over the run: %.2e" % res["mass_change"])
    c0, a0, f0 = read_snapshot(snaps[0][1], whole=True)
    centre = args.rho_p * np.sum(alpha0(c0[:, 0], c0[:, 1]) * a0)
    written = args.rho_p * np.sum(f0["alpha_p"] * a0)
    print("charge on the first VTU's straight-sided cells (area %.3e off pi R^2): as written %.2e "
          "off the exact integral, sampled at the cell centres instead %.2e" % (
              np.sum(a0) / (math.pi * args.radius ** 2) - 1, written / exact - 1, centre / exact - 1))
    res["centre_charge_error"] = centre / exact - 1
    return res


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run")
    parser.add_argument("run_b", nargs="?")
    parser.add_argument("--data", default=DEFAULT_DATA)
    parser.add_argument("--omega", type=float, default=1.2147, help="drum angular velocity [rad/s]")
    parser.add_argument("--radius", type=float, default=0.12, help="drum radius R [m]")
    parser.add_argument("--interface-radius", type=float, default=0.10,
                        help="the fields are also compared inside and outside it [m]")
    parser.add_argument("--revolutions", type=float, default=1.0, help="average over the last N turns")
    parser.add_argument("--steadiness-revolutions", type=int, default=3)
    parser.add_argument("--grid", type=float, default=1.5e-3, help="sampling grid spacing [m]")
    parser.add_argument("--ds", type=float, default=5e-4, help="step along the normal [m]")
    parser.add_argument("--surface-half-width", type=float, default=0.06,
                        help="the surface is fitted over |x| <= this [m]")
    parser.add_argument("--bed", type=float, default=0.59, help="nominal bed alpha_p of the charge")
    parser.add_argument("--fill-depth", type=float, default=0.03, help="initial surface below the axis [m]")
    parser.add_argument("--rho-p", type=float, default=2500.0)
    parser.add_argument("--height", type=float, default=None,
                        help="3D: the drum's length [m]; the charge is then per unit depth")
    parser.add_argument("--slab", default=None,
                        help="3D: 'zmin,zmax' [m], the cells whose centres lie between, as one 2D drum")
    parser.add_argument("--rotating-frame", action="store_true",
                        help="RUN is by the rotating frame (turned back by omega t)")
    parser.add_argument("--rotating-frame-b", action="store_true",
                        help="RUN_B is by the rotating frame")
    parser.add_argument("--axial-slabs", default=None,
                        help="3D: also the angle of repose of N equal slabs along z ('N' or "
                             "'N,N_B', one per run: best one slab per layer of cells)")
    parser.add_argument("--out-dir", default=".")
    parser.add_argument("--label", default=None)
    parser.add_argument("--label-b", default=None)
    args = parser.parse_args()

    if args.height:
        HEIGHT[0] = args.height
    if args.slab:
        SLAB[0] = tuple(float(v) for v in args.slab.split(","))
    y_exp, u_exp = read_measurement(args.data)
    grid = Grid(args.radius, args.grid)
    os.makedirs(args.out_dir, exist_ok=True)
    runs = [args.run] + ([args.run_b] if args.run_b else [])
    labels = [args.label or os.path.basename(os.path.normpath(args.run))]
    if args.run_b:
        labels.append(args.label_b or os.path.basename(os.path.normpath(args.run_b)))
    results = []
    for r, frame in zip(runs, (args.rotating_frame, args.rotating_frame_b)):
        FRAME[0] = frame
        results.append(analyse(r, args, grid, y_exp, u_exp))
    y_zero_exp = crossing(y_exp, u_exp, 0.0, from_top=True)
    print("measured: zero velocity at y = %.4f m; flowing layer %.4f m deep below y = %.4f m "
          "(the first point); largest u %.4f m/s" % (y_zero_exp, y_exp.max() - y_zero_exp,
                                                     y_exp.max(), u_exp.max()))

    if len(results) == 2:
        a, b = results
        inside = ~np.isnan(a["avg"]["alpha_p"])
        for q in ("alpha_p", "u_p_x", "u_p_y"):
            va, vb = a["avg"][q], b["avg"][q]
            if q != "alpha_p":  # velocity where there are particles
                m = (a["avg"]["alpha_p"] > 0.05) & (b["avg"]["alpha_p"] > 0.05)
            else:
                m = inside
            print("%s vs %s, time-averaged %s: relative L2 %.4f" % (
                labels[0], labels[1], q, math.sqrt(np.sum((va[m] - vb[m]) ** 2) / np.sum(vb[m] ** 2))))
        # Where they differ: the core and the crown apart, and the largest
        # difference of alpha_p.
        r = np.hypot(grid.points[:, 0], grid.points[:, 1])
        for where, m in (("r < %g m" % args.interface_radius, r < args.interface_radius),
                         ("r > %g m" % args.interface_radius, r > args.interface_radius),
                         ("alpha_p > 0.55 in both", (a["avg"]["alpha_p"] > 0.55) &
                          (b["avg"]["alpha_p"] > 0.55))):
            d = a["avg"]["alpha_p"][m] - b["avg"]["alpha_p"][m]
            print("  alpha_p where %s: relative L2 %.4f, largest |diff| %.4f" % (
                where, math.sqrt(np.sum(d ** 2) / np.sum(b["avg"]["alpha_p"][m] ** 2)), np.max(np.abs(d))))
        i = np.argmax(np.abs(a["avg"]["alpha_p"] - b["avg"]["alpha_p"]))
        print("  largest |diff| of alpha_p at (%.4f, %.4f) m: %.4f against %.4f" % (
            grid.points[i, 0], grid.points[i, 1], a["avg"]["alpha_p"][i], b["avg"]["alpha_p"][i]))
        speed_b = np.hypot(b["avg"]["u_p_x"], b["avg"]["u_p_y"])
        m = (a["avg"]["alpha_p"] > 0.05) & (b["avg"]["alpha_p"] > 0.05)
        print("%s vs %s, time-averaged particle velocity (vector) where both alpha_p > 0.05: "
              "relative L2 %.4f" % (labels[0], labels[1], math.sqrt(
                  np.sum((a["avg"]["u_p_x"][m] - b["avg"]["u_p_x"][m]) ** 2 +
                         (a["avg"]["u_p_y"][m] - b["avg"]["u_p_y"][m]) ** 2) /
                  np.sum(speed_b[m] ** 2))))
        ok = (a["alpha"] > 0.3) & (b["alpha"] > 0.3)
        ub = np.interp(a["s"], b["s"], b["u"])
        print("%s vs %s, profile along each one's normal where alpha_p > 0.3: relative L2 %.4f, "
              "largest |diff| %.4f m/s; at the measured points: relative L2 %.4f" % (
                  labels[0], labels[1],
                  math.sqrt(np.sum((a["u"][ok] - ub[ok]) ** 2) / np.sum(ub[ok] ** 2)),
                  np.max(np.abs(a["u"][ok] - ub[ok])),
                  math.sqrt(np.sum((a["u_sim"] - b["u_sim"]) ** 2) / np.sum(b["u_sim"] ** 2))))

    # The profile figure.
    fig, ax = plt.subplots(figsize=(6, 5))
    order = np.argsort(y_exp)
    ax.fill_betweenx(y_exp[order], 0.9 * u_exp[order], 1.1 * u_exp[order], color="0.85",
                     label="measured +-10 %")
    ax.plot(u_exp, y_exp, "ko", ms=4, label="Alizadeh et al. (2013), RPT")
    styles = ["-", "--"]
    for k, (r, lab) in enumerate(zip(results, labels)):
        m = ~np.isnan(r["u"]) & (r["alpha"] > 0.05)
        ax.plot(r["u"][m], r["s"][m], styles[k], color="C%d" % k,
                label="%s (surface %.1f deg)" % (lab, r["beta"]))
        ax.axhline(r["s_surface"], color="C%d" % k, lw=0.8, ls=":")
    yy = np.array([-args.radius, 0.0])
    ax.plot(args.omega * yy, yy, ":", color="0.4", label="rigid rotation, u = omega y")
    ax.axvline(0, color="0.6", lw=0.5)
    ax.set_xlabel("particle velocity parallel to the free surface [m/s] (downslope > 0)")
    ax.set_ylabel("distance along the normal through the axis, y [m]")
    ax.set_ylim(-args.radius, 0.0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("drum with gravity, last revolution averaged", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out_dir, "drum-gravity-profile.png"), dpi=90)
    plt.close(fig)

    # Steadiness: the monitor's largest particle speed over the run.
    fig, ax = plt.subplots(figsize=(6, 3))
    for k, (run, lab) in enumerate(zip(runs, labels)):
        mon = read_monitor(run)
        ax.plot(mon["time"], mon["max_u_p"], "-", color="C%d" % k, lw=0.7, label=lab)
    period = 2 * math.pi / abs(args.omega)
    t_last = read_monitor(runs[0])["time"][-1]
    ax.axvspan(t_last - args.revolutions * period, t_last, color="0.9", label="averaged")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("largest |U_p| [m/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out_dir, "drum-gravity-monitor.png"), dpi=80)
    plt.close(fig)

    # The averaged alpha_p of the first run, its surface and normal.
    r = results[0]
    fig, ax = plt.subplots(figsize=(5, 4.5))
    A = grid.to_array(r["avg"]["alpha_p"])
    im = ax.pcolormesh(grid.x1, grid.x1, A.T, shading="nearest", cmap="viridis", vmin=0, vmax=0.64)
    fig.colorbar(im, ax=ax, label="alpha_p (averaged)")
    step = 3
    Ux, Uy = grid.to_array(r["avg"]["u_p_x"]), grid.to_array(r["avg"]["u_p_y"])
    mask = A > 0.1
    Xs, Ys = grid.X[::step, ::step], grid.Y[::step, ::step]
    ax.quiver(Xs[mask[::step, ::step]], Ys[mask[::step, ::step]], Ux[::step, ::step][mask[::step, ::step]],
              Uy[::step, ::step][mask[::step, ::step]], color="w", scale=6, width=0.003)
    b = math.radians(r["beta"])
    xl = np.array([-args.radius, args.radius])
    ax.plot(xl, r["y0"] + math.tan(b) * xl, "r-", lw=1, label="fitted surface, %.1f deg" % r["beta"])
    ax.plot([0, args.radius * math.sin(b)], [0, -args.radius * math.cos(b)], "r:", lw=1,
            label="normal through the axis")
    th = np.linspace(0, 2 * math.pi, 200)
    ax.plot(args.radius * np.cos(th), args.radius * np.sin(th), "k-", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlim(-args.radius, args.radius)
    ax.set_ylim(-args.radius, args.radius)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("%s, last revolution" % labels[0], fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out_dir, "drum-gravity-alpha_p.png"), dpi=80)
    plt.close(fig)
    if args.axial_slabs:
        axial_angles(args, grid, runs, labels)
    print("PNGs in", os.path.abspath(args.out_dir))


def axial_angles(args, grid, runs, labels):
    """3D: the dynamic angle of repose of each of --axial-slabs equal slabs
    along z, printed and drawn against the slab's distance from z = 0 (an end
    wall) in drum-gravity-axial-angle.png. Within a slab each grid point takes
    the cell nearest in (x, y), of any of the slab's layers: one slab per
    layer of cells is the clean choice."""
    counts = [int(v) for v in args.axial_slabs.split(",")]
    fig, ax = plt.subplots(figsize=(6, 4))
    for j, (run, label) in enumerate(zip(runs, labels)):
        n = counts[min(j, len(counts) - 1)]
        FRAME[0] = (args.rotating_frame, args.rotating_frame_b)[j]
        edges = np.linspace(0, HEIGHT[0], n + 1)
        z, angle = [], []
        for k in range(n):
            SLAB[0] = (edges[k], edges[k + 1])
            avg, _, _ = average_run(run, grid, args.omega, args.revolutions)
            beta = free_surface(grid, avg["alpha_p"], args.surface_half_width)[0]
            z.append(0.5 * (edges[k] + edges[k + 1]))
            angle.append(math.degrees(beta))
            print("%s: slab %.4f .. %.4f m, dynamic angle of repose %.2f deg" % (
                label, edges[k], edges[k + 1], angle[-1]))
        ax.plot(z, angle, "o-", label=label)
    ax.axhline(27, color="k", ls=":", label="measured, about 27 deg")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, max(hi, 28))
    ax.set_xlabel("distance from the end wall z [m]")
    ax.set_ylabel("dynamic angle of repose [deg]")
    ax.set_xlim(0, HEIGHT[0])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("surface angle along the drum, last revolution averaged", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out_dir, "drum-gravity-axial-angle.png"), dpi=80)
    plt.close(fig)


if __name__ == "__main__":
    main()
