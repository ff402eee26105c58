#!/usr/bin/env python3
"""Summarizes `pvcast extract cylinder.pvb` output: where the vortex corelines and bifurcation lines cross time slices.

Usage: street_summary.py LINES.vtk [--times 11.5,12.5,13.5,14.5] [--xmin 0.5]
In the regular street each shed vortex is one coreline, rising through space-time as it drifts downstream: a slice
t = const should cut one core per vortex, alternating above and below the centre line (y = 0) from x to x.
"""
import argparse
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("vtk")
    ap.add_argument("--times", default="11.5,12.5,13.5,14.5")
    ap.add_argument("--xmin", type=float, default=0.5, help="ignore crossings upstream of this x (the near wake)")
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
