#!/usr/bin/python3
"""ParaView tests: PVLines under pvbatch, serial or under `mpirun -np N`, and the .pvb reader, against the CLI.

On Stuart (w = a) and the moving center (w = b, and w = a second point array: its exact acceleration), whose lines
run along z and so cross every rank boundary of the Z-slab split: the union of the ranks' lines equals the CLI's
segment for segment, joined at the shared end points they are the CLI's lines, each rank read only its slab plus
the ghost planes PVLines asked for, and every point lies within 0.01 voxel of the exact line. The reader's lines
equal `pvcast extract` on the same container. Time: PVLines with W = Da on a file series of the unsteady moving center
(v = (-y + t/2 - 1, x + t/2 - 1, 1) at t = 0 .. 4, one .vti per t, which ParaView's file series reader times 0 .. 4) asks
for the neighbouring steps and finds the exact line x = 3/2 - t/2, y = t/2 - 1/2 at every step, as
`pvcast extract --series --w Da --time t` does; the reader of a series index
advertises its times and gives each step's lines with the track ids of `extract --all-times`. Exits 77 (skipped)
without pvbatch, mpirun or the plugin.

Usage: test_paraview_run.py --ranks N   (PVCAST_CLI and PVCAST_PLUGIN from the environment)
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_python_common import (MOVING_CENTER, STUART, Lines, cli, max_voxel_distance,  # noqa: E402
                                moving_center_acceleration, read_vtk_lines, skip, workdir)

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "paraview"))

HERE = os.path.dirname(os.path.abspath(__file__))
GHOSTS = {"a": 4, "b": 6}  # kPartMargin (2 cells) + the derivatives' reach (2 nodes for a, 4 for b); an array: 2


def read_vtp(path):
    """A rank's output: its lines, and the pvcast_piece field array (owned and input point extents), if any."""
    import vtk
    from vtk.util import numpy_support
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    pts = numpy_support.vtk_to_numpy(pd.GetPoints().GetData()) if pd.GetNumberOfPoints() else np.zeros((0, 3))
    cells, closed = [], []
    for cellArray in (pd.GetVerts(), pd.GetLines()):
        ids = vtk.vtkIdList()
        cellArray.InitTraversal()
        while cellArray.GetNextCell(ids):
            c = [ids.GetId(i) for i in range(ids.GetNumberOfIds())]
            loop = len(c) > 2 and c[0] == c[-1]
            cells.append(c[:-1] if loop else c)
            closed.append(loop)
    def data(name):
        a = pd.GetPointData().GetArray(name)
        return numpy_support.vtk_to_numpy(a) if a is not None and len(pts) else []
    piece = pd.GetFieldData().GetArray("pvcast_piece")
    info = [int(piece.GetValue(i)) for i in range(12)] if piece else None
    return Lines(pts, cells, closed, data("class"), data("swirling_strength"), data("residual")), info, pd


def merge(parts):
    """All ranks' lines in one Lines (point indices offset)."""
    points, cells, closed, cls, swirl, res, base = [], [], [], [], [], [], 0
    for p in parts:
        points.append(p.points)
        cells += [[i + base for i in c] for c in p.cells]
        closed += p.closed
        cls.append(p.cls)
        swirl.append(p.swirl)
        res.append(p.residual)
        base += len(p.points)
    return Lines(np.concatenate(points), cells, closed, np.concatenate(cls), np.concatenate(swirl),
                 np.concatenate(res))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ranks", type=int, default=1)
    args = ap.parse_args()
    pvbatch = shutil.which("pvbatch")
    if not pvbatch:
        skip("pvbatch is not installed (apt-get install paraview)")
    plugin = os.environ.get("PVCAST_PLUGIN", "")
    if not plugin or not os.path.exists(plugin):
        skip("the ParaView plugin was not built (no ParaView CMake package at configure time): '%s'" % plugin)
    if args.ranks > 1 and not shutil.which("mpirun"):
        skip("mpirun is not installed (apt-get install openmpi-bin)")
    try:
        global write_vti, nrrd_lattice
        from pvcast_vtk import nrrd_lattice, write_vti
    except ImportError:
        skip("/usr/bin/python3 cannot import vtk (apt-get install python3-paraview)")

    d = workdir("paraview-np%d" % args.ranks)
    cases, exact, lattices = [], {}, {}
    for name, dims in (("stuart", (40, 24, 36)), ("moving-center", (24, 24, 30))):
        nhdr = os.path.join(d, name + ".nhdr")
        cli("generate", name, "--dims", *dims, "-o", nhdr)
        dims, spacing, origin = nrrd_lattice(nhdr)
        v = np.fromfile(os.path.join(d, name + ".raw"), dtype="<f4").reshape(dims[2], dims[1], dims[0], 3)
        arrays = {"v": v}
        if name == "moving-center":
            arrays["u"] = moving_center_acceleration(dims, spacing, origin)
            arrays["u"].tofile(os.path.join(d, "u.raw"))
        vti = os.path.join(d, name + ".vti")
        write_vti(vti, dims, spacing, origin, arrays)
        lattices[name] = (dims, spacing)
    specs = [("stuart-a", "stuart", "a", ["v"], STUART), ("mc-b", "moving-center", "b", ["v"], MOVING_CENTER),
             ("mc-array", "moving-center", "u", ["v", "u"], MOVING_CENTER)]
    refs = {}
    for case, field, w, arrays, lines in specs:
        vti = os.path.join(d, field + ".vti")
        ref = os.path.join(d, case + "-cli.vtk")
        cli("extract", vti, "--array", "v", "--w", os.path.join(d, "u.raw") if w == "u" else w, "-o", ref)
        refs[case] = (read_vtk_lines(ref), field, w, lines)
        cases.append({"kind": "filter", "name": case, "vti": vti, "w": w, "arrays": arrays})
    pvb = os.path.join(d, "stuart.pvb")
    cli("convert", os.path.join(d, "stuart.vti"), "--array", "v", "-o", pvb)
    ref = os.path.join(d, "reader-cli.vtk")
    cli("extract", pvb, "-o", ref)
    refs["reader"] = (read_vtk_lines(ref), "stuart", None, STUART)
    cases.append({"kind": "reader", "name": "reader", "pvb": pvb})
    # A time series: the moving center seen as 3D snapshots, as .vti files in a .pvd, and as a series container.
    mc_dims, mc_spacing, mc_origin, mc_times = (20, 20, 9), (0.2, 0.2, 0.125), (-1.93, -1.91, 0.0), [0.0, 1.0, 2.0, 3.0, 4.0]
    frames = []
    for k, t in enumerate(mc_times):
        x = mc_origin[0] + mc_spacing[0] * np.arange(mc_dims[0])
        y = mc_origin[1] + mc_spacing[1] * np.arange(mc_dims[1])
        Z, Y, X = np.meshgrid(np.zeros(mc_dims[2]), y, x, indexing="ij")
        v = np.stack([-Y + t / 2 - 1, X + t / 2 - 1, np.ones_like(X)], axis=-1)
        frames.append(os.path.join(d, "mc-%d.vti" % k))
        write_vti(frames[-1], mc_dims, mc_spacing, mc_origin, {"v": v})
    glob = os.path.join(d, "mc-*.vti")
    series_refs = {}
    for k, t in enumerate(mc_times):
        ref = os.path.join(d, "mc-da-%d-cli.vtk" % k)
        cli("extract", glob, "--series", "--dt", 1, "--array", "v", "--w", "Da", "--time", t, "-o", ref)
        series_refs[k] = read_vtk_lines(ref)
    cases.append({"kind": "filter-da", "name": "mc-da", "frames": frames, "times": mc_times})
    series = os.path.join(d, "mcs.pvb")
    cli("convert", glob, "--series", "--dt", 1, "--array", "v", "--w", "Da", "-o", series)
    cli("extract", series, "--all-times", "-o", os.path.join(d, "mcs.vtk"))
    cases.append({"kind": "series-reader", "name": "mcs", "pvb": series, "times": mc_times})
    with open(os.path.join(d, "cases.json"), "w") as f:
        json.dump(cases, f)

    cmd = [pvbatch, "--force-offscreen-rendering", os.path.join(HERE, "test_paraview.py"), plugin, d]
    if args.ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(args.ranks)] + cmd
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    print("pvbatch on %d rank(s): %.1f s" % (args.ranks, time.perf_counter() - t0))
    if p.returncode != 0 or not os.path.exists(os.path.join(d, "ranks.txt")):
        sys.exit("pvbatch failed (%d):\n%s\n%s" % (p.returncode, p.stdout[-3000:], p.stderr[-3000:]))
    ranks = int(open(os.path.join(d, "ranks.txt")).read())
    assert ranks == args.ranks, "pvbatch ran %d partitions, not %d" % (ranks, args.ranks)

    for case, (ref, field, w, exactLines) in refs.items():
        dims, spacing = lattices[field]
        outs = [read_vtp(os.path.join(d, "%s-rank%d.vtp" % (case, r))) for r in range(ranks)]
        union = merge([o[0] for o in outs])
        assert union.segments() == ref.segments(), "%s: the ranks' segments differ from the CLI's" % case
        assert union.joined().canonical() == ref.canonical(), "%s: the joined lines differ from the CLI's" % case
        dist = max_voxel_distance(union.points, spacing, exactLines)
        assert dist < 0.01, "%s: %.4g voxel from the exact lines" % (case, dist)
        if ranks > 1:  # every line runs along z, across the slabs: split into more pieces than lines
            assert len(union.cells) > len(ref.cells), "%s: %d pieces for %d lines" % (case, len(union.cells), len(ref.cells))
        for r, (lines, info, _) in enumerate(outs):
            if case == "reader":
                continue
            assert len(lines.cells) > 0, "%s: rank %d found no line" % (case, r)
            owned, got = info[:6], info[6:]
            g = GHOSTS.get(w, 2)
            want_lo, want_hi = max(0, owned[4] - g), min(dims[2] - 1, owned[5] + g)
            assert (got[4], got[5]) == (want_lo, want_hi), "%s: rank %d read z %s for owned %s" % (case, r, got[4:], owned[4:])
            assert got[:4] == [0, dims[0] - 1, 0, dims[1] - 1] and owned[:4] == got[:4]
        print("ok %s: %d lines, %d pieces on %d rank(s), max %.2g voxel from the exact lines" %
              (case, len(ref.cells), len(union.cells), ranks, dist))
    for k, t in enumerate(mc_times):
        exact = [((1.5 - t / 2, t / 2 - 0.5, 0.0), (0.0, 0.0, 1.0))]
        union = merge([read_vtp(os.path.join(d, "mc-da-t%d-rank%d.vtp" % (k, r)))[0] for r in range(ranks)])
        ref = series_refs[k]
        assert union.segments() == ref.segments(), "mc-da at t = %g: the ranks' segments differ from the CLI's" % t
        dist = max_voxel_distance(union.points, mc_spacing, exact)
        assert len(union.points) >= mc_dims[2] and dist < 0.01, "mc-da at t = %g: %d points, %.3g voxel off" % (
            t, len(union.points), dist)
    print("ok mc-da: PVLines W = Da at %d times on %d rank(s), every step's line the exact one" % (len(mc_times), ranks))
    with open(os.path.join(d, "mcs-times.txt")) as f:
        advertised = [float(x) for x in f.read().split()]
    assert advertised == mc_times, advertised
    for k in range(len(mc_times)):
        mine = merge([read_vtp(os.path.join(d, "mcs-t%d-rank%d.vtp" % (k, r)))[0] for r in range(ranks)])
        theirs = read_vtk_lines(os.path.join(d, "mcs-%05d.vtk" % k))
        assert mine.segments() == theirs.segments(), "series reader at step %d" % k
        _, _, pd = read_vtp(os.path.join(d, "mcs-t%d-rank0.vtp" % k))
        assert pd.GetPointData().GetArray("track_id") is not None, "no track_id at step %d" % k
        if ranks == 1:  # one piece tracks the whole line: one id through the series, as the CLI's
            ids = set(pd.GetPointData().GetArray("track_id").GetValue(i) for i in range(pd.GetNumberOfPoints()))
            assert ids == set(int(x) for x in theirs.track), (k, ids)
    print("ok series reader: %d steps advertised and read, with track ids" % len(mc_times))
    _, _, outline = read_vtp(os.path.join(d, "reader-outline.vtp"))
    assert outline.GetNumberOfPoints() == 8 and outline.GetNumberOfCells() == 12
    dims, spacing = lattices["stuart"]
    b = outline.GetBounds()
    assert abs(b[0] + 6) < 1e-6 and abs(b[1] - 3) < 1e-6 and abs(b[4] - 1) < 1e-6 and abs(b[5] - 3) < 1e-6, b
    print("ok reader outline")


if __name__ == "__main__":
    main()
