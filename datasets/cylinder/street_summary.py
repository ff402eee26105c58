#!/usr/bin/env python3
"""Summarizes `pvcast extract cylinder.pvb` output: where the vortex corelines and bifurcation lines cross time slices.

Usage: street_summary.py LINES.vtk [--times 11.5,12.5,13.5,14.5] [--xmin 0.5] [--xmax 7.0] [--cell 0.015625]
In the regular street each shed vortex is one coreline, rising through space-time as it drifts downstream: a slice
t = const should cut one core per vortex, alternating above and below the centre line (y = 0) from x to x.
It also measures how smooth the corelines are: the RMS distance, in cells, of their points from a running quadratic
fit in arc length over 8 cells (pvcast's corelineRoughness, core/line_stats.h), in the street (xmin <= x <= xmax).
"""
import argparse
import math
import sys


def read_vtk(path):
    """Points, polylines (index lists) and the per-point class of a legacy ASCII VTK polydata file."""
    words = open(path).read().split()
    i = 0
    pts, lines, cls = [], [], []
    while i < len(words):
        w = words[i]
        if w == "POINTS":
            n = int(words[i + 1])
            v = list(map(float, words[i + 3:i + 3 + 3 * n]))
            pts = [tuple(v[3 * k:3 * k + 3]) for k in range(n)]
            i += 3 + 3 * n
        elif w == "LINES":
            n = int(words[i + 1])
            i += 3
            for _ in range(n):
                k = int(words[i])
                lines.append(list(map(int, words[i + 1:i + 1 + k])))
                i += 1 + k
        elif w == "SCALARS" and words[i + 1] == "class":
            i += 5  # SCALARS class int 1 LOOKUP_TABLE default -> values follow "default"
            while words[i - 1] != "default":
                i += 1
            cls = list(map(int, words[i:i + len(pts)]))
            i += len(pts)
        else:
            i += 1
    return pts, lines, cls


def crossings(pts, line, t):
    """(x, y) where the polyline crosses the slice z = t."""
    out = []
    for a, b in zip(line, line[1:]):
        za, zb = pts[a][2], pts[b][2]
        if min(za, zb) <= t < max(za, zb):  # half-open: a point exactly on the slice counts once
            s = (t - za) / (zb - za)
            out.append(tuple(pts[a][c] + s * (pts[b][c] - pts[a][c]) for c in range(2)))
    return out


def quadratic_fit(s, pts, lo, hi, s0):
    """Value and slope at s0 of the least-squares quadratic through (s[j], pts[j]) for lo <= j <= hi."""
    m = [0.0] * 5
    r = [[0.0] * 3 for _ in range(3)]
    for j in range(lo, hi + 1):
        t = s[j] - s0
        for k in range(5):
            m[k] += t ** k
        for k in range(3):
            for c in range(3):
                r[k][c] += t ** k * pts[j][c]

    def det3(a):
        return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    g = [[m[0], m[1], m[2]], [m[1], m[2], m[3]], [m[2], m[3], m[4]]]
    d = det3(g)
    if not abs(d) > 1e-12 * m[0] * m[2] * m[4]:
        return None
    value, slope = [], []
    for c in range(3):
        col = [r[0][c], r[1][c], r[2][c]]
        value.append(det3([[col[i], g[i][1], g[i][2]] for i in range(3)]) / d)
        slope.append(det3([[g[i][0], col[i], g[i][2]] for i in range(3)]) / d)
    return value, slope


def roughness(pts, lines, kinds, cell, window, xmin, xmax):
    """RMS perpendicular distance (in cells) of coreline points from their running quadratic fit; and counts."""
    half = window / 2
    total, n, used = 0.0, 0, 0
    for line, kind in zip(lines, kinds):
        if kind != 1 or len(line) < 3:
            continue
        p = [pts[k] for k in line]
        s = [0.0]
        for a, b in zip(p, p[1:]):
            s.append(s[-1] + math.dist(a, b))
        if s[-1] < 4 * window:
            continue
        used += 1
        lo = hi = 0
        for i in range(len(p)):
            if s[i] < half or s[i] > s[-1] - half or not xmin <= p[i][0] <= xmax:
                continue
            while s[lo] < s[i] - half:
                lo += 1
            while hi + 1 < len(p) and s[hi + 1] <= s[i] + half:
                hi += 1
            fit = quadratic_fit(s, p, lo, hi, s[i]) if hi >= lo + 3 else None
            if fit is None:
                continue
            value, slope = fit
            norm = math.sqrt(sum(x * x for x in slope))
            e = [p[i][c] - value[c] for c in range(3)]
            along = sum(e[c] * slope[c] for c in range(3)) / norm
            total += max(sum(x * x for x in e) - along * along, 0.0) / cell ** 2
            n += 1
    return (math.sqrt(total / n) if n else 0.0), used, n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("vtk")
    ap.add_argument("--times", default="11.5,12.5,13.5,14.5")
    ap.add_argument("--xmin", type=float, default=0.5, help="ignore crossings upstream of this x (the near wake)")
    ap.add_argument("--xmax", type=float, default=7.0, help="measure roughness up to this x (short of the outflow)")
    ap.add_argument("--cell", type=float, default=1 / 64, help="the grid's cell size, the roughness' unit")
    a = ap.parse_args()
    pts, lines, cls = read_vtk(a.vtk)
    if not cls:
        sys.exit("street_summary: no class array in " + a.vtk)
    kinds = []
    for l in lines:
        cores = sum(cls[k] == 1 for k in l)
        kinds.append(1 if 2 * cores > len(l) else 0)
    mixed = sum(1 for l in lines if 0 < sum(cls[k] == 1 for k in l) < len(l))
    print(f"{len(lines)} lines: {sum(kinds)} vortex corelines, {len(kinds) - sum(kinds)} bifurcation lines, "
          f"{mixed} with both classes along them")
    for lo, hi, where in ((a.xmin, a.xmax, f"the street ({a.xmin} <= x <= {a.xmax})"), (-1e300, 1e300, "everywhere")):
        rms, used, n = roughness(pts, lines, kinds, a.cell, 8 * a.cell, lo, hi)
        print(f"coreline roughness {where}: {rms:.4f} cells RMS from a running quadratic over 8 cells "
              f"({used} corelines, {n} points)")
    for t in map(float, a.times.split(",")):
        for kind, name in ((1, "cores"), (0, "bifurcation")):
            xs = sorted(p for l, k in zip(lines, kinds) if k == kind for p in crossings(pts, l, t) if p[0] >= a.xmin)
            signs = "".join("+" if y > 0 else "-" for _, y in xs)
            alternating = all(signs[i] != signs[i + 1] for i in range(len(signs) - 1))
            gaps = [b[0] - a_[0] for a_, b in zip(xs, xs[1:])]
            mean_gap = sum(gaps) / len(gaps) if gaps else 0
            print(f"t = {t:5.2f} {name:12s}: {len(xs):3d} crossings at x >= {a.xmin}, y signs {signs} "
                  f"({'alternating' if alternating else 'not alternating'}), mean x gap {mean_gap:.3f}")


if __name__ == "__main__":
    main()
