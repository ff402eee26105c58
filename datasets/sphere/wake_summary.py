#!/usr/bin/env python3
"""The physics check of the sphere run: steadiness, recirculation length and drag against the literature.

Usage: wake_summary.py WORKDIR [--from T]
The probe 2 D behind the sphere's centre (probe*.txt) records (U, V, W) every step: its change over the last
time unit shows whether the wake has settled. The axis behind the sphere (axis.txt, at the end) gives the
recirculation length, from the rear of the sphere to where U turns positive. The solid force (forces*.txt)
gives Cd = F_x / (rho U^2 pi D^2 / 8). References for a sphere at Re = 100 without rotation: a recirculation
length of 0.88 D (Johnson & Patel 1999, J. Fluid Mech. 378) and Cd = 24 / Re (1 + 0.1935 Re^0.6305) = 1.09
(the standard drag curve, Clift, Grace & Weber 1978); the slow turning (omega* = 0.2) changes both a little.
"""
import argparse
import glob
import math
import os

D, U = 0.125, 1.0


def history(work, stem, columns):
    """Rows (t, col...) of stem.txt and its stem-before-*.txt parts, in time order, a restart's repeats removed."""
    rows = {}
    for path in sorted(glob.glob(os.path.join(work, stem + "-before-*.txt"))) + [os.path.join(work, stem + ".txt")]:
        if not os.path.exists(path):
            continue
        for line in open(path):
            w = line.split()
            if not w or w[0].startswith("#"):
                continue
            rows[float(w[0])] = [float(w[c]) for c in columns]
    return [(t, *rows[t]) for t in sorted(rows)]


def recirculation(work):
    """(time, x where U on the axis turns positive behind the sphere) from the last block of axis.txt."""
    rows = []
    path = os.path.join(work, "axis.txt")
    if not os.path.exists(path):
        return None
    for line in open(path):
        w = line.split()
        if w and not w[0].startswith("#"):
            rows.append((float(w[0]), float(w[1]), float(w[6])))
    if not rows:
        return None
    t = rows[-1][0]
    last = sorted((x, u) for tt, x, u in rows if tt == t)
    for (xa, ua), (xb, ub) in zip(last, last[1:]):
        if ua < 0 <= ub:
            return t, xa + (xb - xa) * (-ua) / (ub - ua)
    return t, None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("work")
    ap.add_argument("--from", dest="t0", type=float, default=1.5, help="skip the start-up before this time")
    a = ap.parse_args()
    probe = history(a.work, "probe", [6, 7, 8])  # t, U, V, W at (2 D, 0, 0)
    if not probe or probe[-1][0] <= a.t0:
        raise SystemExit(f"wake_summary: no probe data after t = {a.t0} in {a.work}")
    late = [r for r in probe if r[0] >= a.t0]
    swing = [max(r[c] for r in late) - min(r[c] for r in late) for c in (1, 2, 3)]
    print(f"sphere: velocity 2 D behind the sphere for t = {a.t0} .. {late[-1][0]:.3f}: U = {late[-1][1]:.4f}, "
          f"changing by U {swing[0]:.2e}, V {swing[1]:.2e}, W {swing[2]:.2e} (steady when all are small)")
    rec = recirculation(a.work)
    if rec and rec[1] is not None:
        print(f"sphere: recirculation at t = {rec[0]:.3f} ends {(rec[1] - D / 2) / D:.2f} D behind the sphere "
              f"(Johnson & Patel 1999, no rotation: 0.88 D)")
    elif rec:
        print(f"sphere: no reversed flow on the axis at t = {rec[0]:.3f}")
    forces = history(a.work, "forces", [1, 4])  # t, pressure Fx, viscous Fx
    late = [r for r in forces if r[0] >= a.t0]
    if late:
        fx = sum(r[1] + r[2] for r in late) / len(late)
        print(f"sphere: mean drag after t = {a.t0}: Cd = {fx / (0.5 * U * U * math.pi * D * D / 4):.3f} "
              f"(standard drag curve, no rotation: 1.09; D is only 8 cells at level 6)")


if __name__ == "__main__":
    main()
