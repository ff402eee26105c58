#!/usr/bin/env python3
"""Medians over the rounds of run.sh: mask stages per data set and the 1024^3 conversion, before and after."""
import glob, json, os, statistics, sys

d = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
med = statistics.median


def load(pattern):
    out = []
    for p in sorted(glob.glob(os.path.join(d, pattern))):
        try:
            out.append(json.load(open(p)))
        except json.JSONDecodeError:  # a run still writing it
            pass
    return out


mb, ma = load("mask_before_*.json"), load("mask_after_*.json")
if mb and ma:
    keys = ["face_flags_seconds", "cells_strength_and_dilation_seconds", "dilation_seconds", "mask_seconds",
            "mask_strength_seconds"]
    print(f"mask, {len(mb)} before / {len(ma)} after rounds, medians of the rounds' medians (s); before -> after")
    print("| data set | " + " | ".join(k.replace("_seconds", "") for k in keys) + " |")
    print("|---|" + "---|" * len(keys))
    for i, r in enumerate(mb[0]["results"]):
        cells = []
        for k in keys:
            b = med(x["results"][i][k] for x in mb)
            a = med(x["results"][i][k] for x in ma)
            cells.append(f"{b:.4f} -> {a:.4f} ({b / a:.2f}x)")
        print(f"| {r['dataset']} | " + " | ".join(cells) + " |")
    for name, runs in (("before", mb), ("after", ma)):
        ok = all(x["results"][i]["active_fraction_strength"] == mb[0]["results"][i]["active_fraction_strength"]
                 for x in runs for i in range(len(x["results"])))
        print(f"{name}: active fractions equal to before round 1: {ok}")
for tag in ("before", "after", "orig"):
    rs = [x["results"][0] for x in load(f"convert_{tag}_*.json")]
    if not rs:
        continue
    f = lambda k: med(r[k] for r in rs)
    print(f"convert 1024^3 {tag} ({len(rs)} runs): {f('input_mb_per_s'):.1f} MB/s (runs "
          f"{', '.join(str(r['input_mb_per_s']) for r in rs)}), {f('seconds'):.1f} s, cpu {f('cpu_s'):.1f} s, "
          f"read {f('read_s'):.1f} derive {f('derive_s'):.1f} mask {f('mask_s'):.1f} compress {f('compress_s'):.1f} s, "
          f"peak RSS {f('peak_rss_mb'):.0f} MB, ratio {f('compression_ratio')}, bricks {rs[0]['bricks']}, "
          f"pvb {f('pvb_mb')} MB, load before {', '.join(str(r['load_avg_before']) for r in rs)}")
