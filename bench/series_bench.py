#!/usr/bin/env python3
"""Out of core across time: a series container's conversion, sizes, memory and the viewer playing it.

Measures, for a series index made by `pvcast convert --series` (the TGV of `./run dataset tgv`):
  * the container's size per step (pvcast info --json);
  * the peak RSS of a paged render of the last step of series cut to 1, 2, 5, ... steps (an index naming the first N
    step files), and of the first step against the last: out of core across time means the step count and the step
    shown do not change what a render holds;
  * the viewer on a Vulkan device (lavapipe) at 512^2 under xvfb-run: the first frame, interaction frames of an
    orbit, and play-through (steps shown converged per second), from its --frame-log.
Optionally (--convert 'GLOB') it converts the snapshots again into a scratch series and reports the rate per step.
Prints a JSON report; --out DIR writes it there as series.json.
Usage: series_bench.py SERIES.pvb [--cli build/bin/pvcast] [--convert 'snapshots/*.nrrd'] [--out DIR] [--no-viewer]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def peak_rss_mib(cmd):
    """The command's peak resident set (GNU time's %M) in MiB, and its wall seconds."""
    t0 = time.monotonic()
    r = subprocess.run(["/usr/bin/time", "-f", "%M"] + cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("series_bench: %s failed: %s" % (" ".join(cmd), r.stderr.strip()))
    return int(r.stderr.strip().splitlines()[-1]) / 1024.0, time.monotonic() - t0


def cut_index(index, n, path):
    """An index naming the first n steps of `index` (paths made absolute, so it may live elsewhere)."""
    with open(index, "rb") as f:
        text = f.read()
    j = json.loads(text[8:])
    base = os.path.dirname(os.path.abspath(index))
    j["steps"] = [{"time": s["time"], "file": os.path.join(base, s["file"])} for s in j["steps"][:n]]
    with open(path, "wb") as f:
        f.write(b"PVSERIES\n" + json.dumps(j, indent=1).encode() + b"\n")


def viewer(cli, index, times, work, size, budget):
    """Frame log of `pvcast view` on lavapipe: first frame, an orbit, then playing through steps."""
    script = os.path.join(work, "play.txt")
    steps = min(8, len(times) - 1)
    with open(script, "w") as f:
        f.write("wait\norbit 30 0 10\nwait\nplay %d\nwait\nquit\n" % steps)
    log = os.path.join(work, "frames.jsonl")
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 %dx%dx24" % (size + 64, size + 64), cli, "view", index, "--backend",
           "vulkan", "--device", "llvmpipe", "--width", str(size), "--height", str(size), "--dvr", "on",
           "--script", script, "--frame-log", log, "-q"]
    if budget:
        cmd += ["--vram-budget", str(budget)]
    t0 = time.monotonic()
    subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=3600)
    wall = time.monotonic() - t0
    frames = [json.loads(line) for line in open(log)]
    first = next(f for f in frames if f.get("converged") and "converged_s" in f)
    # The orbit: the interaction frames after the first convergence and before the play starts (step still 0).
    i0 = frames.index(first)
    orbit = [f["frame_ms"] for f in frames[i0 + 1:] if f.get("interaction") and f.get("step", 0) == first.get("step", 0)]
    # Play-through: from the first frame of the next step to the convergence of the last step played.
    start = next(i for i, f in enumerate(frames) if f.get("step", 0) != first.get("step", 0))
    last_step = frames[-1].get("step")
    end = max(i for i, f in enumerate(frames) if f.get("step") == last_step and f.get("converged"))
    play_s = frames[end]["t"] - frames[start]["t"] + frames[start]["frame_ms"] / 1e3
    per_step = {}
    for f in frames[start:end + 1]:
        if f.get("converged") and "converged_s" in f:
            per_step[f["step"]] = f["converged_s"]
    return {
        "size": size, "vram_budget_mib": budget, "wall_s": round(wall, 2),
        "first_frame_s": first["converged_s"],
        "orbit_frame_ms_median": sorted(orbit)[len(orbit) // 2] if orbit else None,
        "orbit_frame_ms_max": max(orbit) if orbit else None,
        "played_steps": steps, "play_s": round(play_s, 3), "play_steps_per_s": round(steps / play_s, 3),
        "converged_s_per_step": per_step,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("series")
    ap.add_argument("--cli", default="build/bin/pvcast")
    ap.add_argument("--convert", help="snapshot glob to convert again (rate per step)")
    ap.add_argument("--out")
    ap.add_argument("--budget", type=float, default=64, help="MiB for the paged renders")
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--no-viewer", action="store_true")
    a = ap.parse_args()
    report = {"series": a.series, "machine": {"nproc": os.cpu_count(), "load": open("/proc/loadavg").read().split()[:3]}}
    info = json.loads(run([a.cli, "info", a.series, "--json"]).stdout)
    times = info["times"]
    report["steps"] = len(times)
    report["dims"] = info["dims"]
    report["step_file_bytes"] = info["step_file_bytes"]
    report["series_bytes"] = info["series_bytes"]
    work = tempfile.mkdtemp(prefix="pvcast-series-bench-")
    try:
        if a.convert:
            out = os.path.join(work, "again.pvb")
            t0 = time.monotonic()
            r = run([a.cli, "convert", a.convert, "--series", "--w", "Da", "-o", out])
            rates = [float(m.group(1)) for m in re.finditer(r"active, ([0-9.]+) s \(", r.stdout)]
            report["convert"] = {"wall_s": round(time.monotonic() - t0, 2), "step_s": rates,
                                 "step_s_median": sorted(rates)[len(rates) // 2] if rates else None}
            shutil.rmtree(out[:-4] + ".steps", ignore_errors=True)
        # Peak RSS of a paged render of the last step, against the number of steps in the series.
        rss = []
        counts = sorted({n for n in (1, 2, 5, 10, 20, len(times)) if n <= len(times)})
        for n in counts:
            idx = os.path.join(work, "cut-%d.pvb" % n)
            cut_index(a.series, n, idx)
            png = os.path.join(work, "cut-%d.png" % n)
            m, s = peak_rss_mib([a.cli, "render", idx, "--time", str(times[n - 1]), "--backend", "cpu", "--vram-budget",
                                 str(a.budget), "--width", "256", "--height", "256", "-q", "-o", png])
            rss.append({"steps": n, "time": times[n - 1], "peak_rss_mib": round(m, 1), "wall_s": round(s, 2)})
        report["rss_vs_steps"] = rss
        first_last = []
        for t in (times[0], times[-1]):
            m, s = peak_rss_mib([a.cli, "render", a.series, "--time", str(t), "--backend", "cpu", "--vram-budget",
                                 str(a.budget), "--width", "256", "--height", "256", "-q", "-o", os.path.join(work, "fl.png")])
            first_last.append({"time": t, "peak_rss_mib": round(m, 1), "wall_s": round(s, 2)})
        report["first_vs_last"] = first_last
        if not a.no_viewer:
            report["viewer"] = viewer(a.cli, a.series, times, work, a.size, 0)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    text = json.dumps(report, indent=1)
    print(text)
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "series.json"), "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
