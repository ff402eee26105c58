#!/usr/bin/env python3
"""The TGV run's check: its kinetic-energy dissipation rate against the published curve's peak.

Reads the run's histories (energy.txt, enstrophy.txt and the parts a resumed run kept, *-before-T.txt) from the work
directory, forms E(t) = <|u|^2 / 2> and the dissipation rates -dE/dt (all of the solver's dissipation, numerical
included) and nu <|curl u|^2> (the physical one, as the resolved field carries it), and prints both at the sample
times and their peaks against the reference: 0.0127 at t = 9.0 (pseudo-spectral DNS at 512^3, van Rees et al. 2011,
Brachet et al. 1983). At t = 0 both equal nu <|curl u|^2> = 3 / (4 * 1600) = 4.6875e-4 for the exact field.
Usage: dissipation.py WORKDIR [--json FILE]"""
import glob
import json
import math
import os
import re
import sys

NU = 1.0 / 1600.0
VOLUME = (2 * math.pi) ** 3
REFERENCE_PEAK, REFERENCE_PEAK_TIME = 0.0127, 9.0


def history(work, name):
    """(t, sum) of a Gerris OutputScalarSum file and its kept parts, later runs winning from their restart time on."""
    parts = []
    for path in glob.glob(os.path.join(work, name + "-before-*.txt")):
        start = float(re.search(r"-before-(.*)\.txt$", path).group(1))
        parts.append((start, path))
    # The parts before each restart, oldest first, then the current file (from the latest restart on).
    parts.sort()
    series = {}
    bounds = [p[0] for p in parts] + [math.inf]
    files = [p[1] for p in parts] + [os.path.join(work, name + ".txt")]
    lower = -math.inf
    for upper, path in zip(bounds, files):
        if not os.path.exists(path):
            continue
        with open(path) as f:
            for line in f:
                w = line.split()
                if len(w) >= 5 and w[-4] == "time:" and w[-2] == "sum:":
                    t, s = float(w[-3]), float(w[-1])
                    if lower <= t < upper or (upper == math.inf and t >= lower):
                        series[t] = s
        lower = upper
    return sorted(series.items())


def derivative(ts, ys):
    """-dy/dt by second-order differences on uneven steps (one-sided at the ends)."""
    n = len(ts)
    out = []
    for k in range(n):
        if n < 3:
            out.append(-(ys[-1] - ys[0]) / (ts[-1] - ts[0]))
            continue
        a = 0 if k == 0 else (n - 3 if k == n - 1 else k - 1)
        x = ts[k]
        d = 0.0
        for i in range(a, a + 3):
            num, den = 0.0, 1.0
            for j in range(a, a + 3):
                if j == i:
                    continue
                den *= ts[i] - ts[j]
                prod = 1.0
                for m in range(a, a + 3):
                    if m not in (i, j):
                        prod *= x - ts[m]
                num += prod
            d += ys[i] * num / den
        out.append(-d)
    return out


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    work = sys.argv[1]
    energy = history(work, "energy")
    enstrophy = dict(history(work, "enstrophy"))
    if len(energy) < 3:
        sys.exit("dissipation: fewer than 3 steps in %s/energy.txt" % work)
    # The run stops a hundredth of a sample interval past its last sample (so that sample's output fires): that last
    # short step would make the end's one-sided difference noise.
    while len(energy) > 3 and energy[-1][0] - energy[-2][0] < 0.1 * (energy[-2][0] - energy[-3][0]):
        energy.pop()
    ts = [t for t, _ in energy]
    es = [s / VOLUME for _, s in energy]
    eps_e = derivative(ts, es)
    eps_w = [NU * enstrophy[t] / VOLUME if t in enstrophy else float("nan") for t in ts]
    k = max(range(len(ts)), key=lambda i: eps_e[i])
    kw = max(range(len(ts)), key=lambda i: eps_w[i] if eps_w[i] == eps_w[i] else -1)
    print("tgv: dissipation rate (E = <|u|^2/2>; %d solver steps, t = %g .. %g)" % (len(ts), ts[0], ts[-1]))
    print("tgv:      t        E      -dE/dt  nu<|w|^2>")
    next_t = 0.0
    for i, t in enumerate(ts):
        if t + 1e-9 >= next_t or i == len(ts) - 1:
            print("tgv: %6.2f  %.5f  %.6f  %.6f" % (t, es[i], eps_e[i], eps_w[i]))
            next_t += 0.5
    print("tgv: t = 0: -dE/dt %.4e, nu<|w|^2> %.4e, exact %.4e" % (eps_e[0], eps_w[0], 0.75 * NU))
    err = (eps_e[k] - REFERENCE_PEAK) / REFERENCE_PEAK
    errw = (eps_w[kw] - REFERENCE_PEAK) / REFERENCE_PEAK
    print("tgv: peak -dE/dt %.5f at t = %.2f; nu<|w|^2> %.5f at t = %.2f; reference %.4f at t = %.1f" %
          (eps_e[k], ts[k], eps_w[kw], ts[kw], REFERENCE_PEAK, REFERENCE_PEAK_TIME))
    print("tgv: error of the peak: -dE/dt %+.1f%% (at %+.2f in time), nu<|w|^2> %+.1f%% (at %+.2f)" %
          (100 * err, ts[k] - REFERENCE_PEAK_TIME, 100 * errw, ts[kw] - REFERENCE_PEAK_TIME))
    if "--json" in sys.argv:
        out = sys.argv[sys.argv.index("--json") + 1]
        with open(out, "w") as f:
            json.dump({"t": ts, "E": es, "eps_dEdt": eps_e, "eps_enstrophy": eps_w,
                       "peak": {"eps_dEdt": eps_e[k], "t": ts[k], "eps_enstrophy": eps_w[kw], "t_enstrophy": ts[kw]},
                       "reference": {"peak": REFERENCE_PEAK, "t": REFERENCE_PEAK_TIME}}, f, indent=1)


if __name__ == "__main__":
    main()
