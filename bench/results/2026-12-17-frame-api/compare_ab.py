#!/usr/bin/env python3
"""A/B of two builds' Table 1 runs (old-N.json, new-N.json): fastest frame per configuration, best over rounds."""
import json, glob, statistics
def load(prefix):
    best = {}
    ident = {}
    for f in sorted(glob.glob(f'/tmp/ab/{prefix}-*.json')):
        try: d = json.load(open(f))
        except Exception: continue
        for r in d['results']:
            for v in r['views']:
                for fr in v['frames']:
                    k = (r['dataset'], v['view'], fr['backend'], fr['skip'])
                    best[k] = min(best.get(k, 1e9), fr['seconds'])
                    ident[k] = fr.get('identical_to_cpu_dense')
    return best, ident
old, oi = load('old'); new, ni = load('new')
ratios = []
for k in sorted(old):
    if k in new:
        ratios.append(new[k] / old[k])
        print(f"{k[0]:14s} {k[1]:9s} {k[2]:9s} {k[3]:5s} old {old[k]:8.4f} new {new[k]:8.4f} new/old {new[k]/old[k]:.3f}  identical-to-dense old {oi[k]} new {ni[k]}")
print(f"{len(ratios)} configurations: new/old median {statistics.median(ratios):.3f}, min {min(ratios):.3f}, max {max(ratios):.3f}")
