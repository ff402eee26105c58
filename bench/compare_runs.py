#!/usr/bin/env python3
"""Compares the Table 1 speed-up ratios of two benchmark result directories: does a second run reproduce the first?

Usage: bench/compare_runs.py bench/results/A bench/results/B [--tolerance 0.25]
Prints one row per data set, view, backend and ratio with both values and their relative difference, and exits 1
when any ratio differs by more than the tolerance (default 25%, the noise seen on shared 2-core machines).
"""
import argparse
import json
import os
import sys


def ratios(path):
    with open(os.path.join(path, "table1.json")) as fh:
        d = json.load(fh)
    out = {}
    for r in d["results"]:
        for v in r.get("views", []):
            for backend, s in v.get("speedups", {}).items():
                for name, value in s.items():
                    if isinstance(value, (int, float)):
                        out[(r["dataset"], v["view"], backend, name)] = float(value)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("first")
    ap.add_argument("second")
    ap.add_argument("--tolerance", type=float, default=0.25)
    a = ap.parse_args()
    r1, r2 = ratios(a.first), ratios(a.second)
    common = sorted(set(r1) & set(r2))
    if not common:
        print("compare_runs: the two runs share no ratio", file=sys.stderr)
        return 2
    worst = 0.0
    print("| Data set | View | Backend | Ratio | First | Second | Rel. diff |\n|---|---|---|---|---|---|---|")
    for k in common:
        x, y = r1[k], r2[k]
        rel = abs(x - y) / max(abs(x), abs(y), 1e-12)
        worst = max(worst, rel)
        print(f"| {k[0]} | {k[1]} | {k[2]} | {k[3]} | {x:.3g} | {y:.3g} | {100 * rel:.0f}% |")
    print(f"\n{len(common)} ratios; largest relative difference {100 * worst:.0f}% (tolerance {100 * a.tolerance:.0f}%)")
    return 0 if worst <= a.tolerance else 1


if __name__ == "__main__":
    sys.exit(main())
