#!/usr/bin/env python3
"""Runs every pvcast benchmark, keeps their JSON, and writes results.md with PNG plots into bench/results/<date>-<host>/."""
import argparse
import json
import os
import socket
import subprocess
import sys
import time

from pvbench_python import reexec_with_debian_python


try:
    import matplotlib
except ImportError:
    reexec_with_debian_python()
    matplotlib = None
if matplotlib is not None:
    matplotlib.use("Agg")  # no display on benchmark machines
    import matplotlib.pyplot as plt
else:
    plt = None  # results.md is still written, without plots

HERE = os.path.dirname(os.path.abspath(__file__))
PAPER_LABEL = "paper, NVIDIA IndeX CUDA on an RTX 2080 Ti — not comparable in absolute terms; compare ratios"


# ---- running ---------------------------------------------------------------------------------------------------

def benchmarks(build, quick):
    """(name, argv) of every benchmark; --quick picks sizes that finish in minutes on two cores."""
    b = lambda exe: os.path.join(build, "bin", exe)
    q = ["--quick"] if quick else []
    # CYLINDER rows come from the simulated data sets that `./run dataset cylinder [--size 380x47]` leaves here.
    cyl = []
    for size in ("640x80", "380x47"):
        work = os.path.join(build, "datasets", f"cylinder-{size}-level6")
        if os.path.exists(os.path.join(work, "complete")):
            cyl += ["--time-series", f"cylinder-{size}={work}/loc-*.txt:0.1"]
    return [
        ("table1", [b("pvcast-bench-table1")] + q + cyl),
        ("adaptive", [b("pvcast-bench-adaptive")] + q),
        ("peer_vtk", [sys.executable, os.path.join(HERE, "peer_vtk.py"), "--build", build] + q),
        ("foundation", [b("pvcast-bench-foundation"), "--all"] + (["--dims", "64", "--size", "256"] if quick else [])),
        ("convert", [b("pvcast-bench-convert"), "--sizes", "64,128" if quick else "128,256,512"]),
        ("outofcore", [b("pvcast-bench-outofcore")] + (["--quick"] if quick else ["--sizes", "256,512"])),
    ]


def run_all(build, quick, out, only):
    runs = {}
    log = open(os.path.join(out, "log.txt"), "a" if only else "w")  # a partial run keeps the others' log
    for name, argv in benchmarks(build, quick):
        if only and name not in only:
            continue
        print(f"report: running {name}: {' '.join(argv)}", file=sys.stderr, flush=True)
        log.write(f"$ {' '.join(argv)}\n")
        log.flush()
        t0 = time.time()
        try:
            p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            err, rc, stdout = p.stderr, p.returncode, p.stdout
        except OSError as e:
            err, rc, stdout = str(e), -1, ""
        wall = time.time() - t0
        log.write(err + f"[{name}: exit {rc}, {wall:.1f} s]\n\n")
        log.flush()
        sys.stderr.write(err)
        entry = {"argv": argv, "exit": rc, "wall_seconds": round(wall, 2)}
        try:
            data = json.loads(stdout) if rc == 0 else None
        except json.JSONDecodeError as e:
            data, entry["error"] = None, f"bad JSON: {e}"
        if data is not None:
            with open(os.path.join(out, name + ".json"), "w") as f:
                json.dump(data, f, indent=1)
        else:
            entry.setdefault("error", (err.strip().splitlines() or ["failed"])[-1])
        runs[name] = (entry, data)
        print(f"report: {name} done in {wall:.1f} s (exit {rc})", file=sys.stderr, flush=True)
    return runs


def load_existing(out, runs):
    """With --no-run, re-render the Markdown from the JSON already in the directory."""
    for name in ("table1", "adaptive", "peer_vtk", "foundation", "convert", "outofcore"):
        p = os.path.join(out, name + ".json")
        if os.path.exists(p):
            with open(p) as f:
                runs[name] = ({"argv": [], "exit": 0, "wall_seconds": None}, json.load(f))
    return runs


# ---- formatting ------------------------------------------------------------------------------------------------

def f(x, nd=2):
    if x is None:
        return "–"
    if isinstance(x, (int,)) and not isinstance(x, bool):
        return f"{x:,}"
    if abs(x) >= 1000:
        return f"{x:,.0f}"
    if x != 0 and abs(x) < 10 ** (-nd):
        return f"{x:.1e}"
    return f"{x:.{nd}f}"


def sig(x, n=3):
    """n significant digits: frame rates span 0.003 to 1000 fps across backends and views."""
    return "–" if x is None else f"{x:.{n}g}" if abs(x) < 1000 else f"{x:,.0f}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def frames_of(view):
    return {(fr["backend"], fr["skip"]): fr for fr in view["frames"]}


def machine_line(runs):
    m = None
    for name in ("table1", "adaptive", "foundation", "convert", "peer_vtk", "outofcore"):
        if name in runs and runs[name][1]:
            m = runs[name][1]["machine"]
            break
    if not m:
        return "Machine: unknown (no benchmark produced output)"
    dev = m.get("vulkan_device")
    drv = m.get("vulkan_driver")
    devtxt = f"CPU (TBB) and Vulkan on {dev}" if dev and dev != "none" else "CPU (TBB); no Vulkan device"
    t1 = runs.get("table1", (None, None))[1]
    if t1 and not t1["vulkan"]["available"] and dev and dev != "none":
        devtxt = f"CPU (TBB); Vulkan not run ({t1['vulkan'].get('why', '')}) though {dev} is present"
    drvtxt = f", driver {drv}" if drv and drv != "none" else ""
    return f"**Machine:** {m['cpu']}, {m['threads']} threads; device: {devtxt}{drvtxt}; host `{m['host']}`, {m['date']}."


# ---- sections --------------------------------------------------------------------------------------------------

def paper_rows(d):
    """The paper's row for each result: by name, and the simulated cylinder-NXxNY runs under the paper's cylinder."""
    rows = {r["dataset"]: r for r in d["paper"]["rows"]}
    out = {}
    for r in d["results"]:
        name = r["dataset"]
        key = "cylinder" if name.startswith("cylinder") else name
        if key in rows:
            out[name] = rows[key]
    return out


def section_table1(d, plots, out):
    s = d["settings"]
    md = ["## Table 1 on this machine",
          f"Settings: {s['size'][0]}x{s['size'][1]} pixels, {s['newton_iterations']} Newton iterations, "
          f"{s['step_voxels']} voxel step, v ∥ a, no DVR, tube radius = mask dilation = one voxel; "
          f"{s['timing']} (repeat {s['repeat']}). Far view = the default camera; close-up = camera inside the domain at 30% "
          "of the box diagonal, looking at the centre. Baseline = Bernstein face flags + subdivision to 1e-5 residual; "
          "filter = the mask precompute (face flags + dilation). The paper's \"w/ filter\" is our `mask` (Newton seeded only "
          "in mask cells, every sample visited); `hdda` also jumps over empty leaves and nodes; \"w/o\" is `none`."]
    if not d["vulkan"]["available"]:
        md.append(f"Vulkan columns: not run — {d['vulkan'].get('why', 'unavailable')}.")
    paper = paper_rows(d)
    rows = []
    for r in d["results"]:
        far, close = (frames_of(v) for v in r["views"])
        g = "×".join(str(x) for x in r["dims"])
        fps = lambda fr, b, k: fr[(b, k)]["fps"] if (b, k) in fr else None
        rows.append([r["dataset"], g, f(r["baseline_seconds"], 3), f(r["filter_seconds"], 3),
                     sig(fps(far, "cpu-dense", "mask")), sig(fps(far, "cpu-dense", "hdda")), sig(fps(far, "cpu-dense", "none")),
                     sig(fps(close, "cpu-dense", "mask")), sig(fps(close, "cpu-dense", "hdda")),
                     sig(fps(close, "cpu-dense", "none"))])
        if r["dataset"] in paper:
            p = paper[r["dataset"]]
            rows.append([f"*{r['dataset']} — paper†*", "×".join(str(x) for x in p["dims"]), f(p["baseline_seconds"]),
                         f(p["filter_seconds"]),
                         f(p["far_fps_with_filter"]), "–", f(p["far_fps_without_filter"]),
                         f(p["close_fps_with_filter"]), "–", f(p["close_fps_without_filter"])])
    md.append("### CPU backend, dense fields (fps)")
    md.append(f"† {PAPER_LABEL}. The paper's grids (its Grid column) at 1000×1000, whatever this run's sizes are; "
              "its CYLINDER is its own simulation, ours a Gerris run of the same set-up (./run dataset cylinder).")
    md.append(table(["Data set", "Grid", "PV baseline s", "Filter s", "Far w/ filter (mask)", "Far hdda", "Far w/o (none)",
                     "Close w/ filter (mask)", "Close hdda", "Close w/o (none)"], rows))

    # Every backend's fps and the skip ratios beside the paper's.
    rows = []
    for r in d["results"]:
        p = paper.get(r["dataset"])
        for vi, v in enumerate(r["views"]):
            fr = frames_of(v)
            for b, sp in v["speedups"].items():
                pr = None
                if p:
                    pr = p["far_filter_speedup"] if vi == 0 else p["close_filter_speedup"]
                rows.append([r["dataset"], v["view"], b, sig(fr[(b, "none")]["fps"]), sig(fr[(b, "mask")]["fps"]),
                             sig(fr[(b, "hdda")]["fps"]), f(sp["mask_over_none"]), f(sp["hdda_over_none"]),
                             f(sp["hdda_over_mask"]), f(pr) if pr else "–"])
    md.append("### Every backend: fps and speed-ups (ratios of fastest frames measured interleaved in one run)")
    md.append("`cpu-sparse` and `vulkan` render from the .pvb container: cells of leaves it does not hold read as outside, so "
              "their `none` skips those regions too and is not the paper's \"w/o filter\"; compare `none` on `cpu-dense`.")
    md.append(table(["Data set", "View", "Backend", "fps none", "fps mask", "fps hdda", "mask/none", "hdda/none",
                     "hdda/mask", "paper w/÷w/o"], rows))

    rows = []
    for r in d["results"]:
        rows.append([r["dataset"], f(r["fields_seconds"], 3), f(r["face_flags_seconds"], 3), f(r["baseline_seconds"], 3),
                     f(r["lines"]), f(r["filter_seconds"], 3), f(r["active_fraction"], 4), f(r.get("convert_seconds"), 3),
                     f(r.get("pvb_mb"), 2), f(r.get("sparse_decode_seconds"), 3), f(r.get("vulkan_upload_seconds"), 3)])
    md.append("### Precompute")
    md.append(table(["Data set", "Fields s", "Face flags s", "Baseline s", "Lines", "Filter s", "Active fraction",
                     "Convert .pvb s", ".pvb MB", "Sparse decode s", "Vulkan upload s"], rows))

    rows = []
    for r in d["results"]:
        for v in r["views"]:
            for fr in v["frames"]:
                if fr["backend"] != "cpu-dense":
                    continue
                w = fr["work"]
                rows.append([r["dataset"], v["view"], fr["skip"], f(w["samples"]), f(w["seeds"]), f(w["hits"]),
                             f(w["work_efficiency"], 4), f(fr["class_diff_vs_none"], 5)])
    md.append("### Work per frame (CPU dense): samples visited, Newton seeds, seeds that hit a tube")
    md.append("Work efficiency = hits / seeds (limit 1.0). The last column is the fraction of pixels whose line class "
              "differs from the same backend's `none` frame.")
    md.append(table(["Data set", "View", "Skip", "Samples", "Seeds", "Hits", "Work efficiency", "Class diff vs none"], rows))

    # Parity: the sparse and Vulkan frames against the CPU dense frame of the same skip mode.
    others = [b for b in d["results"][0]["views"][0]["speedups"] if b != "cpu-dense"] if d["results"] else []
    rows = []
    for r in d["results"]:
        for v in r["views"]:
            fr = frames_of(v)
            row = [r["dataset"], v["view"]]
            for b in others:
                for k in ("none", "mask", "hdda"):
                    x = fr.get((b, k))
                    if x is None:
                        row.append("–")
                    elif x["identical_to_cpu_dense"]:
                        row.append("identical")
                    elif x["class_diff_vs_cpu_dense"] == 0:
                        row.append("same classes")
                    else:
                        row.append(f"{x['class_diff_vs_cpu_dense'] * 100:.3f}% px")
            rows.append(row)
    if others:
        md.append("### Parity with the CPU dense frame of the same skip mode")
        md.append("\"identical\": RGBA and class byte for byte; \"same classes\": every pixel's line class agrees, colours "
                  "differ by rounding; otherwise the share of pixels whose class differs. (Sparse `none` may differ: cells "
                  "the container does not hold read as outside.)")
        md.append(table(["Data set", "View"] + [f"{b} {k}" for b in others for k in ("none", "mask", "hdda")], rows))

    if plt:
        names = [r["dataset"] for r in d["results"]]
        fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
        for vi, ax in enumerate(axes):
            backends = list(d["results"][0]["views"][vi]["speedups"].keys())
            width = 0.8 / (2 * len(backends) + 1)
            for bi, b in enumerate(backends):
                for si, key in enumerate(("mask_over_none", "hdda_over_none")):
                    xs = [i + (2 * bi + si) * width for i in range(len(names))]
                    ys = [r["views"][vi]["speedups"][b][key] for r in d["results"]]
                    ax.bar(xs, ys, width, label=f"{b} {key.replace('_over_', '/')}")
            pxs, pys = [], []
            for i, r in enumerate(d["results"]):
                if r["dataset"] in paper:
                    pxs.append(i + 2 * len(backends) * width)
                    pys.append(paper[r["dataset"]]["far_filter_speedup" if vi == 0 else "close_filter_speedup"])
            ax.bar(pxs, pys, width, color="k", label="paper w/÷w/o")
            ax.set_xticks([i + 0.4 for i in range(len(names))])
            ax.set_xticklabels(names, rotation=20)
            ax.set_yscale("log")
            ax.set_title(d["results"][0]["views"][vi]["view"])
            ax.grid(axis="y", alpha=0.3)
        axes[0].set_ylabel("speed-up over skip none")
        axes[1].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "table1_speedups.png"), dpi=110)
        plt.close(fig)
        plots.append(("table1_speedups.png", "Skip speed-ups per data set and backend, beside the paper's filter ratio"))
        md.append("![Table 1 speed-ups](table1_speedups.png)")
    return "\n\n".join(md)


def section_peer(d):
    md = ["## Extraction peer: VTK %s vtkParallelVectors vs pvcast's subdivision" % d["machine"].get("vtk", ""),
          "Both read the same v and w (pvcast's w = a, exported as float32). VTK gets hexahedra via "
          "vtkImageDataToPointSet; HigherOrderMethod is not used. Distances are in voxels to the exact lines "
          "(Stuart: y = 0, x − t ∈ {0, −2π} cores and −π saddle; moving centre: x = 3/2 − t/2, y = t/2 − 1/2); "
          "coverage = share of the exact lines with an extracted point within one voxel. " + d["settings"]["timing"] + "."]
    rows = []
    for r in d["results"]:
        g = "×".join(str(x) for x in r["dims"])
        for k, label in (("pvcast", "pvcast extract (subdivision)"), ("vtk", "vtkParallelVectors")):
            e = r[k]
            rows.append([r["dataset"], g, label, f(e["seconds"], 4), f(e["polylines"]), f(e["points"]),
                         f(e["max_distance_voxels"], 4), f(e["mean_distance_voxels"], 4), f(e["coverage"], 3)])
        rows.append([r["dataset"], g, "**VTK time ÷ pvcast time**", f(r["vtk_over_pvcast_seconds"], 1), "", "", "", "", ""])
    md.append(table(["Data set", "Grid", "Method", "Seconds", "Polylines", "Points", "Max dist (vox)", "Mean dist (vox)",
                     "Coverage"], rows))
    return "\n\n".join(md)


def section_adaptive(d, plots, out):
    md = ["## Adaptive empty-space skipping (CPU dense)",
          f"Far view; timing: {d['settings']['timing']}."]
    if "radius_sweep" in d:
        md.append("### (a) Speed-up vs active fraction (tube radius = mask dilation swept)")
        rows = []
        for s in d["radius_sweep"]:
            for p in s["points"]:
                rows.append([s["dataset"], f"{s['dims']}³", f"{s['size']}²", f(p["radius_voxels"]), f(p["active_fraction"], 4),
                             f(p["none_seconds"], 3), f(p["mask_seconds"], 3), f(p["hdda_seconds"], 3),
                             f(p["mask_over_none"]), f(p["hdda_over_none"]), f(p["hdda_over_mask"])])
        md.append(table(["Data set", "Grid", "Image", "Radius vox", "Active fraction", "none s", "mask s", "hdda s",
                         "mask/none", "hdda/none", "hdda/mask"], rows))
        if plt:
            fig, ax = plt.subplots(figsize=(6, 4))
            for i, s in enumerate(d["radius_sweep"]):
                xs = [p["active_fraction"] for p in s["points"]]
                c = f"C{i}"
                ax.plot(xs, [p["hdda_over_none"] for p in s["points"]], "o-", color=c, label=f"{s['dataset']} hdda/none")
                ax.plot(xs, [p["mask_over_none"] for p in s["points"]], "s--", color=c, alpha=0.6,
                        label=f"{s['dataset']} mask/none")
            ax.plot([x / 1000 for x in range(5, 1001)], [1000 / x for x in range(5, 1001)], ":", color="gray",
                    label="1 / active fraction")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("active fraction of cells (after dilation)")
            ax.set_ylabel("speed-up over skip none")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=8)
            fig.tight_layout()
            fig.savefig(os.path.join(out, "speedup_vs_active_fraction.png"), dpi=110)
            plt.close(fig)
            md.append("![speed-up vs active fraction](speedup_vs_active_fraction.png)")
    if "viewport_scaling" in d:
        v = d["viewport_scaling"]
        md.append(f"### (b) Viewport scaling ({v['dataset']} {v['dims']}³)")
        md.append(table(["Image", "none s", "hdda s", "hdda fps", "hdda Mpixel/s", "hdda/none"],
                        [[f"{p['size']}²", f(p["none_seconds"], 3), f(p["hdda_seconds"], 3), f(p["hdda_fps"], 2),
                          f(p["hdda_mpixels_per_second"], 2), f(p["hdda_over_none"])] for p in v["points"]]))
        if plt:
            fig, ax = plt.subplots(figsize=(6, 4))
            xs = [p["size"] ** 2 / 1e6 for p in v["points"]]
            ax.plot(xs, [p["none_seconds"] for p in v["points"]], "o-", label="none")
            ax.plot(xs, [p["hdda_seconds"] for p in v["points"]], "o-", label="hdda")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("megapixels")
            ax.set_ylabel("seconds per frame")
            ax.set_title(f"viewport scaling, {v['dataset']} {v['dims']}³")
            ax.grid(alpha=0.3, which="both")
            ax.legend()
            fig.tight_layout()
            fig.savefig(os.path.join(out, "viewport_scaling.png"), dpi=110)
            plt.close(fig)
            md.append("![viewport scaling](viewport_scaling.png)")
    if "grid_scaling" in d:
        g = d["grid_scaling"]
        md.append(f"### (b) Grid scaling ({g['dataset']}, {g['size']}² image, one world radius for every grid)")
        rows = []
        for p in g["points"]:
            if "skipped" in p:
                rows.append([f"{p['dims']}³", "skipped: " + p["skipped"], "", "", "", "", ""])
            else:
                rows.append([f"{p['dims']}³", f(p["fields_seconds"], 2), f(p["mask_seconds"], 3), f(p["active_fraction"], 4),
                             f(p["none_seconds"], 3), f(p["hdda_seconds"], 3), f(p["hdda_over_none"])])
        md.append(table(["Grid", "Fields s", "Mask s", "Active fraction", "none s", "hdda s", "hdda/none"], rows))
        if plt:
            pts = [p for p in g["points"] if "skipped" not in p]
            fig, ax = plt.subplots(figsize=(6, 4))
            xs = [p["dims"] for p in pts]
            ax.plot(xs, [p["none_seconds"] for p in pts], "o-", label="none")
            ax.plot(xs, [p["hdda_seconds"] for p in pts], "o-", label="hdda")
            ax.set_xscale("log", base=2)
            ax.set_yscale("log")
            ax.set_xlabel("grid edge n (n³ nodes)")
            ax.set_ylabel("seconds per frame")
            ax.set_title(f"grid scaling, {g['dataset']}, {g['size']}² image")
            ax.grid(alpha=0.3, which="both")
            ax.legend()
            fig.tight_layout()
            fig.savefig(os.path.join(out, "grid_scaling.png"), dpi=110)
            plt.close(fig)
            md.append("![grid scaling](grid_scaling.png)")
    if "step_quality" in d:
        md.append("### (c) Quality vs ray step (hdda; reference = quarter-voxel step in the same run)")
        rows = []
        for s in d["step_quality"]:
            for p in s["points"]:
                rows.append([s["dataset"], f"{s['dims']}³", f"{s['size']}²", f(p["step_voxels"]), f(p["seconds"], 3),
                             f(p["mean_abs_diff"], 3), f(p["class_diff_fraction"], 5), f(p["class_diff_of_line_pixels"], 4)])
        md.append("Mean abs diff is per pixel and channel in 8-bit units (0–255); class diff is the fraction of pixels whose "
                  "line class differs; the last column divides by the pixels that show a line in either frame.")
        md.append(table(["Data set", "Grid", "Image", "Step vox", "Frame s", "Mean abs diff", "Class diff", "Class diff of line px"],
                        rows))
        if plt:
            fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(13, 3.8))
            for i, s in enumerate(d["step_quality"]):
                xs = [p["step_voxels"] for p in s["points"]]
                c = f"C{i}"
                ax1.plot(xs, [p["mean_abs_diff"] for p in s["points"]], "o-", color=c, label=s["dataset"])
                ax2.plot(xs, [100 * p["class_diff_fraction"] for p in s["points"]], "o-", color=c, label=s["dataset"])
                ax3.plot(xs, [p["seconds"] for p in s["points"]], "o-", color=c, label=s["dataset"])
            for ax, yl in ((ax1, "mean abs diff vs 0.25-voxel reference (0–255)"),
                           (ax2, "pixels with a different line class (%)"), (ax3, "seconds per frame (hdda)")):
                ax.set_xscale("log", base=2)
                ax.set_xlabel("ray step (voxels)")
                ax.set_ylabel(yl)
                ax.grid(alpha=0.3)
                ax.legend(fontsize=8)
            fig.tight_layout()
            fig.savefig(os.path.join(out, "quality_vs_step.png"), dpi=110)
            plt.close(fig)
            md.append("![quality vs step](quality_vs_step.png)")
    return "\n\n".join(md)


def section_foundation(d):
    rows = [[r["dataset"], "×".join(str(x) for x in r["dims"]), f(r["mask_seconds"], 3), f(r["active_fraction"], 4),
             f(r["extract_seconds"], 3), f(r["lines"]), f"{r['render_size'][0]}²", f(r["render_filter_on_seconds"], 3),
             f(r["render_filter_off_seconds"], 3), f(r["filter_speedup"])] for r in d["results"]]
    return "## Foundation benchmark (hdda vs none, every data set)\n\n" + table(
        ["Data set", "Grid", "Mask s", "Active", "Extract s", "Lines", "Image", "hdda s", "none s", "hdda/none"], rows)


def section_convert(d):
    rows = [[f"{r['dims']}³", f(r["input_mb"], 1), f(r["seconds"], 2), f(r["input_mb_per_s"], 1), f(r["peak_rss_mb"], 1),
             f(r["active_cell_fraction"], 4), f(r["compression_ratio"], 2), f(r["pvb_mb"], 1)] for r in d["results"]]
    return f"## Converter ({d['dataset']}, raw float32 → .pvb)\n\n" + table(
        ["Grid", "Input MB", "Seconds", "MB/s", "Peak RSS MB", "Active cells", "Compression", ".pvb MB"], rows)


def section_outofcore(d):
    frame0 = {r["dims"]: r["frame_seconds"] for r in d["runs"] if r.get("pool_mib") is None}
    rows = [[f"{r['dims']}³", f(r["container_mib"], 1), "in-core" if r.get("pool_mib") is None else f"{r['pool_mib']:g} MiB",
             f(r["bricks"]), f(r["slots"]), f(r["passes"]), f(r["bricks_loaded"]), f(r["reload_factor"], 3),
             f(r["seconds"], 2), f(r["ratio_to_in_core"], 2), f(r["frame_seconds"], 2),
             f(r["frame_seconds"] / frame0[r["dims"]], 2) if r["dims"] in frame0 else "–", f(r["peak_rss_mib"], 0),
             "yes" if r["identical_to_in_core"] else "**no**"] for r in d["runs"]]
    return (f"## Out-of-core ({d['data_set']}, {d['width']}×{d['height']}, {d['backend']} backend, far view, hdda)\n\n"
            "Each frame runs in its own `pvcast render` process: *seconds* is its wall time, including the in-core "
            "frame's decoding of every brick; *frame* is the ray-casting time alone (for paged frames it includes "
            "their decoding). Peak RSS from wait4; the budget passed is the pool plus the frame's other buffers. "
            "Ratios are against the in-core frame of the same grid in the same run."
            + (f" {d['note']}." if d.get("note") else "") + "\n\n" + table(
                ["Grid", ".pvb MiB", "Pool", "Bricks", "Slots", "Passes", "Loaded", "Reload", "Seconds", "× in-core",
                 "Frame s", "Frame × in-core", "Peak RSS MiB", "Same bytes"], rows))


def write_markdown(out, runs, quick, total, note=None):
    plots = []
    md = ["# pvcast benchmark results", machine_line(runs),
          f"Mode: {'--quick (reduced sizes; see each section)' if quick else 'full'}."
          + (f" Suite wall time {total / 60:.1f} min." if total else "") + (f" {note}" if note else ""),
          "Every speed-up is a ratio of fastest frames measured side by side in one run, configurations interleaved. "
          f"Figures labelled *{PAPER_LABEL}*."]
    failed = [(n, e) for n, (e, dd) in runs.items() if dd is None]
    if failed:
        md.append("**Failed:** " + "; ".join(f"{n} ({e.get('error', 'exit ' + str(e['exit']))})" for n, e in failed))
    builders = [("table1", lambda d: section_table1(d, plots, out)), ("peer_vtk", section_peer),
                ("adaptive", lambda d: section_adaptive(d, plots, out)), ("foundation", section_foundation),
                ("convert", section_convert), ("outofcore", section_outofcore)]
    for name, build in builders:
        if name in runs and runs[name][1] is not None:
            try:
                md.append(build(runs[name][1]))
            except (KeyError, TypeError, IndexError, ValueError) as e:  # one odd file must not lose the others
                md.append(f"## {name}\n\nCould not summarise {name}.json: {e!r}")
    rows = [[n, " ".join(os.path.basename(a) if i == 0 else a for i, a in enumerate(e["argv"])), e["exit"],
             f(e["wall_seconds"], 1)] for n, (e, _) in runs.items() if e["argv"]]
    if rows:
        md.append("## Runs\n\n" + table(["Benchmark", "Command", "Exit", "Wall s"], rows))
    if not plt:
        md.append("Plots were not drawn: matplotlib is not installed (apt-get install python3-matplotlib).")
    path = os.path.join(out, "results.md")
    with open(path, "w") as fh:
        fh.write("\n\n".join(md) + "\n")
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default="build", help="the CMake build directory (default: build)")
    ap.add_argument("--quick", action="store_true", help="small sizes: a few minutes on two cores")
    ap.add_argument("--out", help="output directory (default: bench/results/<YYYY-MM-DD>-<host>)")
    ap.add_argument("--only", help="comma list of benchmarks: table1,adaptive,peer_vtk,foundation,convert")
    ap.add_argument("--no-run", action="store_true", help="only rebuild results.md and plots from the JSON in --out")
    ap.add_argument("--note", help="a sentence for the top of results.md (e.g. what a partial run left out)")
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    out = args.out or os.path.join(HERE, "results", time.strftime("%Y-%m-%d", time.gmtime()) + "-" + socket.gethostname())
    os.makedirs(out, exist_ok=True)
    t0 = time.time()
    runs = {}
    if args.no_run:
        load_existing(out, runs)
        quick = False
        meta = os.path.join(out, "suite.json")
        if os.path.exists(meta):
            with open(meta) as fh:
                m = json.load(fh)
            quick, total = m.get("quick", False), m.get("wall_seconds")
            args.note = args.note or m.get("note")
            for n, e in m.get("runs", {}).items():
                if n in runs:
                    runs[n] = (e, runs[n][1])
        else:
            total = None
    else:
        quick = args.quick
        runs = run_all(build, quick, out, set(args.only.split(",")) if args.only else None)
        total = time.time() - t0
        if not args.only:
            with open(os.path.join(out, "suite.json"), "w") as fh:
                json.dump({"quick": quick, "wall_seconds": round(total, 1), "note": args.note,
                           "runs": {n: e for n, (e, _) in runs.items()}}, fh, indent=1)
        else:
            # A partial run refreshes its own files; the summary still shows the others already in the directory.
            for name, entry in load_existing(out, {}).items():
                runs.setdefault(name, entry)
            total = None
    path = write_markdown(out, runs, quick, total, args.note)
    print(path)
    return 0 if all(dd is not None for _, dd in runs.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
