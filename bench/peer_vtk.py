#!/usr/bin/env python3
"""The extraction peer: VTK's vtkParallelVectors (python3-paraview's VTK 9.2) beside pvcast's subdivision on the same v and w, against exact lines."""
import argparse
import json
import os
import platform
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time

from pvbench_python import reexec_with_debian_python


try:
    import numpy as np
    import vtk
    from vtk.util import numpy_support
except ImportError:
    reexec_with_debian_python()
    raise

PI = 3.141592653589793

# The exact PV(v, a) lines as segments (world coordinates, from t = z0 to z1) and their class.
# Stuart: y = 0 with x - t in {0, -2 pi} (vortex cores) and x - t = -pi (saddle), t = z in [1, 3].
# Moving centre: x = 3/2 - t/2, y = t/2 - 1/2 on t in [0, 4].
EXACT = {
    "stuart": [
        {"p0": [1.0 + c, 0.0, 1.0], "p1": [3.0 + c, 0.0, 3.0], "cls": k}
        for c, k in ((0.0, "core"), (-2 * PI, "core"), (-PI, "bifurcation"))
    ],
    "moving-center": [{"p0": [1.5, -0.5, 0.0], "p1": [-0.5, 1.5, 4.0], "cls": "core"}],
}


def machine():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"host": socket.gethostname(), "cpu": cpu, "threads": os.cpu_count(), "device": "CPU",
            "date": time.strftime("%Y-%m-%d", time.gmtime()), "python": platform.python_version(),
            "vtk": vtk.vtkVersion.GetVTKVersion(), "numpy": np.__version__}


def image_data(meta):
    """The lattice as vtkImageData with v and w as point arrays, read from the exporter's raw float32 files."""
    dims, origin, spacing = meta["dims"], meta["origin"], meta["spacing"]
    img = vtk.vtkImageData()
    img.SetDimensions(*dims)
    img.SetOrigin(*origin)
    img.SetSpacing(*spacing)
    n = dims[0] * dims[1] * dims[2]
    for name in ("v", "w"):
        a = np.fromfile(meta[name + "_file"], dtype="<f4")
        if a.size != 3 * n:
            raise RuntimeError(f"{meta[name + '_file']}: {a.size} floats, expected {3 * n}")
        arr = numpy_support.numpy_to_vtk(a.reshape(n, 3), deep=True, array_type=vtk.VTK_FLOAT)
        arr.SetName(name)
        img.GetPointData().AddArray(arr)
    return img


def run_vtk(img, repeat):
    """vtkParallelVectors on hexahedra (vtkImageDataToPointSet first: its voxel-face handling is broken on image data)."""
    t0 = time.perf_counter()
    conv = vtk.vtkImageDataToPointSet()
    conv.SetInputData(img)
    conv.Update()
    hexes = conv.GetOutput()
    convert_s = time.perf_counter() - t0
    times, out = [], None
    for _ in range(repeat):
        pv = vtk.vtkParallelVectors()  # a fresh filter each run, so nothing is cached between timings
        pv.SetInputData(hexes)
        pv.SetFirstVectorFieldName("v")
        pv.SetSecondVectorFieldName("w")
        t0 = time.perf_counter()
        pv.Update()
        times.append(time.perf_counter() - t0)
        out = pv.GetOutput()
    pts = numpy_support.vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64) if out.GetNumberOfPoints() else np.zeros((0, 3))
    return {"seconds": statistics.median(times), "all_seconds": times, "to_pointset_seconds": convert_s,
            "polylines": out.GetNumberOfLines(), "cells": out.GetNumberOfCells(), "points": int(out.GetNumberOfPoints())}, pts


def segments_index_space(name, meta):
    """Exact segments in voxel-index coordinates, where distance is measured in voxels on any spacing."""
    o, h = np.array(meta["origin"]), np.array(meta["spacing"])
    return [((np.array(s["p0"]) - o) / h, (np.array(s["p1"]) - o) / h, s["cls"]) for s in EXACT[name]]


def dist_to_segments(q, segs):
    """Distance of each index-space point to the nearest exact segment, and that segment's index."""
    best = np.full(len(q), np.inf)
    which = np.zeros(len(q), dtype=int)
    for i, (a, b, _) in enumerate(segs):
        d = b - a
        t = np.clip(((q - a) @ d) / (d @ d), 0.0, 1.0)
        r = np.linalg.norm(q - (a + t[:, None] * d), axis=1)
        better = r < best
        best[better], which[better] = r[better], i
    return best, which


def errors(name, meta, pts):
    """Max/mean distance of the extracted points to the exact lines, and how much of the exact lines they cover."""
    o, h = np.array(meta["origin"]), np.array(meta["spacing"])
    segs = segments_index_space(name, meta)
    res = {"points": int(len(pts))}
    if len(pts) == 0:
        res.update(max_distance_voxels=None, mean_distance_voxels=None, coverage=0.0)
        return res
    q = (pts - o) / h
    dist, which = dist_to_segments(q, segs)
    res["max_distance_voxels"] = float(dist.max())
    res["mean_distance_voxels"] = float(dist.mean())
    res["median_distance_voxels"] = float(np.median(dist))
    res["points_beyond_1_voxel"] = int((dist > 1.0).sum())
    # Coverage: samples every quarter voxel along each exact line; a sample counts as found when an extracted
    # point lies within one voxel. A method that finds nothing gets 0, whatever its (empty) error says.
    found = total = 0
    per_line = []
    for a, b, cls in segs:
        m = max(2, int(np.ceil(np.linalg.norm(b - a) * 4)))
        s = a + np.linspace(0, 1, m)[:, None] * (b - a)
        near = np.zeros(m, dtype=bool)
        for k in range(0, len(q), 4096):
            c = q[k:k + 4096]
            d2 = ((s[:, None, :] - c[None, :, :]) ** 2).sum(axis=2)
            near |= d2.min(axis=1) <= 1.0
        per_line.append({"class": cls, "coverage": float(near.mean())})
        found += int(near.sum())
        total += m
    res["coverage"] = found / total
    res["coverage_per_line"] = per_line
    return res


def polyline_points(lines):
    return np.array([p for l in lines for p in l["points"]], dtype=np.float64).reshape(-1, 3)


def find_exe(build, name):
    p = os.path.join(build, "bin", name)
    if not os.path.exists(p):
        raise SystemExit(f"peer_vtk: {p} not found; build first (ninja -C {build})")
    return p


def bench_one(name, n, build, work, repeat):
    exporter = find_exe(build, "pvcast-export-fields")
    out = subprocess.run([exporter, "--dataset", name, "--dims", str(n), "--out", work, "--extract", "--repeat", str(repeat)],
                         check=True, capture_output=True, text=True).stdout
    meta = json.loads(out)
    with open(meta["pvcast_extract"]["lines_file"]) as f:
        lines = json.load(f)
    pvc = dict(meta["pvcast_extract"])
    pvc.update(errors(name, meta, polyline_points(lines)))
    pvc.pop("lines_file", None)
    # The CLI end to end as a user runs it (generate, derive, flags, subdivide, write .vtk), for reference.
    cli = find_exe(build, "pvcast")
    t0 = time.perf_counter()
    try:
        subprocess.run([cli, "extract", name, "--dims", str(n), str(n), str(n), "-o", os.path.join(work, f"{name}.vtk"),
                        "-q"], check=True)
        pvc["cli_end_to_end_seconds"] = time.perf_counter() - t0
    except (OSError, subprocess.CalledProcessError) as e:  # the in-process figure above is the one compared
        pvc["cli_end_to_end_seconds"] = None
        pvc["cli_error"] = str(e)

    img = image_data(meta)
    vt, pts = run_vtk(img, repeat)
    vt.update(errors(name, meta, pts))
    vt["method"] = "vtkParallelVectors (Peikert-Roth on triangulated faces of hexahedra), first = v, second = w = a"
    for f in (meta["v_file"], meta["w_file"]):
        os.remove(f)
    return {"dataset": name, "dims": meta["dims"], "origin": meta["origin"], "spacing": meta["spacing"],
            "exact_lines": EXACT[name], "pvcast": pvc, "vtk": vt,
            "vtk_over_pvcast_seconds": vt["seconds"] / pvc["seconds"] if pvc["seconds"] > 0 else None}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default="build", help="pvcast build directory (with bin/pvcast-export-fields)")
    ap.add_argument("--quick", action="store_true", help="Stuart at 64^3 and moving centre at 32^3")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--keep", help="keep the exported lines in this directory instead of a temp dir")
    args = ap.parse_args()
    sets = [("stuart", 64), ("moving-center", 32)] if args.quick else [("stuart", 128), ("moving-center", 64)]
    work = args.keep or tempfile.mkdtemp(prefix="pvcast-peer-")
    os.makedirs(work, exist_ok=True)
    try:
        results = []
        for name, n in sets:
            r = bench_one(name, n, args.build, work, args.repeat)
            results.append(r)
            print(f"peer_vtk: {name} {n}^3: pvcast {r['pvcast']['seconds']:.3f} s max {r['pvcast']['max_distance_voxels']}, "
                  f"vtk {r['vtk']['seconds']:.3f} s max {r['vtk']['max_distance_voxels']}", file=sys.stderr)
        doc = {"benchmark": "peer-vtk", "machine": machine(), "repeat": args.repeat,
               "settings": {"w": "a (pvcast's fourth-order finite differences, shared by both)",
                            "timing": "median of repeat; pvcast in process (face flags + subdivision), "
                                      "VTK filter Update() only (after vtkImageDataToPointSet)",
                            "distance": "in voxels (index space), to the nearest exact segment",
                            "coverage": "fraction of quarter-voxel samples on the exact lines with an extracted point within 1 voxel"},
               "results": results}
        print(json.dumps(doc, indent=1))
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
