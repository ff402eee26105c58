#!/usr/bin/python3
"""ParaView tests: PVLines under pvbatch, serial or under `mpirun -np N`, and the .pvb reader, against the CLI.

Every case's lines, the ranks' outputs taken together, are the CLI's lines point for point (order, direction and
where a loop starts aside): whole, each on one rank, the rank whose cells hold its first point, on Stuart (w = a)
and the moving center (w = b, and w = a second point array: its exact acceleration), whose lines run along z and
so cross every rank boundary of the Z-slab split; on Borromean rings with the default strength criterion and with
none; on Stuart times 1e30 (the ranks normalise by the whole lattice's unit); on a moving center two cells deep (more ranks than z-slabs from 3 ranks on; at 4 ParaView's translator
splits y too); and for the .pvb reader. Each rank
read only its slab plus the ghost planes PVLines asked for, and every point of the analytic cases lies within
0.01 voxel of the exact line (Stuart: STUART_MAX_VOXELS, its corner cells). The per-line cell arrays hold each line's id, closed flag, length and coreline
share. What the CLI refuses (nz = 1, 1x1x1, spacing 0, 1e300 or negative, a tolerance below float32's) PVLines
refuses in its words, and cell-data vectors with a clear one. W's dropdown, the defaults, the Filters category and
the class colour map are what a GUI user gets. Time: PVLines with W = Da on a file series of the unsteady
moving center (v = (-y + t/2 - 1, x + t/2 - 1, 1) at t = 0 .. 4, one .vti per t, which ParaView's file series
reader times 0 .. 4) asks for the neighbouring steps and finds the exact line x = 3/2 - t/2, y = t/2 - 1/2 at every
step, as `pvcast extract --series --w Da --time t` does; the reader of a series index advertises its times and
gives each step's lines with the track ids of `extract --all-times`, on any number of ranks. Exits 77 (skipped) without pvbatch, mpirun or the plugin.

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
from test_python_common import (MOVING_CENTER, STUART, STUART_MAX_VOXELS, Lines, cli, cli_error,  # noqa: E402
                                max_voxel_distance, moving_center_acceleration, paraview_or_skip, read_vtk_lines, skip,
                                workdir)

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "paraview"))

HERE = os.path.dirname(os.path.abspath(__file__))
# kLineMargin (3 cells: kPartMargin and one for the strength criterion) + the derivatives' reach (2 nodes for a,
# 4 for b, 0 for an array).
GHOSTS = {"a": 5, "b": 7}
GHOSTS_ARRAY = 3


def read_vtp(path):
    """A rank's output: its lines, the pvcast_piece field array (owned and input point extents), the polydata."""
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
    track = data("track_id") if pd.GetPointData().GetArray("track_id") is not None else None
    return Lines(pts, cells, closed, data("class"), data("swirling_strength"), data("residual"), track), info, pd


def merge(parts):
    """All ranks' lines in one Lines (point indices offset)."""
    points, cells, closed, cls, swirl, res, track, base = [], [], [], [], [], [], [], 0
    for p in parts:
        if p.track is not None:
            track.append(p.track)
        points.append(p.points)
        cells += [[i + base for i in c] for c in p.cells]
        closed += p.closed
        cls.append(p.cls)
        swirl.append(p.swirl)
        res.append(p.residual)
        base += len(p.points)
    tracked = track and sum(len(t) for t in track) == sum(len(p.points) for p in parts)
    return Lines(np.concatenate(points), cells, closed, np.concatenate(cls), np.concatenate(swirl),
                 np.concatenate(res), np.concatenate(track) if tracked else None)


def check_cell_data(lines, pd, case):
    """The per-line cell arrays: the line's index, closed flag, length and share of coreline, from its points."""
    from vtk.util import numpy_support
    if not lines.cells:  # an empty output (a rank with no line) may come back without arrays
        return
    cd = pd.GetCellData()
    got = {n: numpy_support.vtk_to_numpy(cd.GetArray(n)) for n in ("line_id", "closed", "length", "coreline_share")}
    assert all(len(v) == len(lines.cells) for v in got.values()), case
    assert sorted(got["line_id"].tolist()) == list(range(len(lines.cells))), case
    for c, cell in enumerate(lines.cells):
        pts = np.array([pd.GetPoint(i) for i in cell])
        ring = np.vstack([pts, pts[:1]]) if lines.closed[c] else pts
        seg = np.linalg.norm(np.diff(ring, axis=0), axis=1)
        core = (lines.cls[cell + cell[:1]] if lines.closed[c] else lines.cls[cell]) == 1
        share = (0.5 * seg * (core[:-1].astype(float) + core[1:])).sum() / seg.sum() if seg.sum() > 0 else float(core[0])
        assert got["closed"][c] == lines.closed[c], (case, c)
        assert abs(got["length"][c] - seg.sum()) <= 1e-9 * max(1.0, seg.sum()), (case, c, got["length"][c], seg.sum())
        assert abs(got["coreline_share"][c] - share) < 1e-9, (case, c)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ranks", type=int, default=1)
    args = ap.parse_args()
    pvbatch, plugin = paraview_or_skip()
    if args.ranks > 1 and not shutil.which("mpirun"):
        skip("mpirun is not installed (apt-get install openmpi-bin)")
    try:
        global write_vti, nrrd_lattice
        from pvcast_vtk import nrrd_lattice, write_vti
    except ImportError:
        skip("/usr/bin/python3 cannot import vtk (apt-get install python3-paraview)")

    d = workdir("paraview-np%d" % args.ranks)
    cases, lattices = [], {}
    fields = (("stuart", (40, 24, 36)), ("moving-center", (24, 24, 30)), ("borromean", (24, 24, 24)),
              ("mc-thin", (24, 24, 3)), ("stuart-1e30", (40, 24, 36)))
    generator = {"mc-thin": "moving-center", "stuart-1e30": "stuart"}
    for name, dims in fields:
        nhdr = os.path.join(d, name + ".nhdr")
        cli("generate", generator.get(name, name), "--dims", *dims, "-o", nhdr)
        dims, spacing, origin = nrrd_lattice(nhdr)
        v = np.fromfile(os.path.join(d, name + ".raw"), dtype="<f4").reshape(dims[2], dims[1], dims[0], 3)
        if name == "stuart-1e30":  # every rank must normalise by the whole lattice's unit, not its piece's
            v = (v * np.float32(1e30)).astype(np.float32)
        arrays = {"v": v}
        if name == "moving-center":
            arrays["u"] = moving_center_acceleration(dims, spacing, origin)
            arrays["u"].tofile(os.path.join(d, "u.raw"))
        write_vti(os.path.join(d, name + ".vti"), dims, spacing, origin, arrays)
        lattices[name] = (dims, spacing, origin)
    # case, field, w, arrays, exact lines (or None), PVLines properties and the CLI's flags for them
    specs = [("stuart-a", "stuart", "a", ["v"], STUART, {}, []),
             ("mc-b", "moving-center", "b", ["v"], MOVING_CENTER, {}, []),
             ("mc-array", "moving-center", "u", ["v", "u"], MOVING_CENTER, {}, []),
             ("borromean", "borromean", "a", ["v"], None, {}, []),
             ("borromean-s0", "borromean", "a", ["v"], None, {"MinStrength": 0.0}, ["--min-strength", 0]),
             ("mc-thin", "mc-thin", "a", ["v"], MOVING_CENTER, {}, []),
             ("stuart-1e30", "stuart-1e30", "a", ["v"], STUART, {}, [])]
    refs = {}
    for case, field, w, arrays, exact, props, flags in specs:
        vti = os.path.join(d, field + ".vti")
        ref = os.path.join(d, case + "-cli.vtk")
        cli("extract", vti, "--array", "v", "--w", os.path.join(d, "u.raw") if w == "u" else w, *flags, "-o", ref)
        refs[case] = (read_vtk_lines(ref), field, w, exact)
        cases.append({"kind": "filter", "name": case, "vti": vti, "arrays": arrays, "w": w, "props": props})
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
        frames.append(os.path.join(d, "mcseries-%d.vti" % k))
        write_vti(frames[-1], mc_dims, mc_spacing, mc_origin, {"v": v})
    glob = os.path.join(d, "mcseries-*.vti")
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

    # What PVLines must refuse, each with the words the CLI prints for the same .vti (less its "'path': ").
    v8 = np.zeros((8, 8, 8, 3), np.float32)
    v8[..., 0] = 1
    refusals = {}
    for name, dims, spacing, flags in (("nz1", (8, 8, 1), (1, 1, 1), []), ("one", (1, 1, 1), (1, 1, 1), []),
                                       ("spacing0", (8, 8, 8), (1, 0, 1), []),
                                       ("spacing1e300", (8, 8, 8), (1, 1, 1e300), []),
                                       ("negative", (8, 8, 8), (-0.5, 1, 1), []),
                                       ("tolerance", (8, 8, 8), (1, 1, 1), ["--tolerance", 1e-9])):
        vti = os.path.join(d, name + ".vti")
        write_vti(vti, dims, spacing, (0, 0, 0), {"v": v8.reshape(-1, 3)[:dims[0] * dims[1] * dims[2]]})
        msg = cli_error("extract", vti, "--array", "v", *flags, "-o", os.path.join(d, "x.vtk"))
        refusals[name] = msg[len("'%s': " % vti):] if msg.startswith("'%s': " % vti) else msg
        props = {"Tolerance": 1e-9} if flags else {}
        cases.append({"kind": "refuse", "name": name, "vti": vti, "arrays": ["v"], "props": props})
    vti = os.path.join(d, "cells.vti")
    write_vti(vti, (32, 32, 4), (1, 1, 1), (0, 0, 0), {"v": v8.reshape(-1, 3)[:1].repeat(32 * 32 * 4, 0)},
              {"vc": np.ones((31 * 31 * 3, 3), np.float32)})
    refusals["cells"] = "PVLines: the vectors 'vc' are cell data; PVLines needs them on the points"
    cases.append({"kind": "refuse", "name": "cells", "vti": vti, "arrays": ["v"], "cell_arrays": ["vc"],
                  "vectors": ["CELLS", "vc"]})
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

    for case, (ref, field, w, exact) in refs.items():
        dims, spacing, origin = lattices[field]
        outs = [read_vtp(os.path.join(d, "%s-rank%d.vtp" % (case, r))) for r in range(ranks)]
        union = merge([o[0] for o in outs])
        # Whole lines, the CLI's, point for point: nothing left to join.
        assert union.canonical() == ref.canonical(), "%s: the ranks' lines differ from the CLI's (%d lines, CLI %d)" % (
            case, len(union.cells), len(ref.cells))
        if exact:
            dist = max_voxel_distance(union.points, spacing, exact)
            limit = STUART_MAX_VOXELS if exact is STUART else 0.01
            assert dist < limit, "%s: %.4g voxel from the exact lines" % (case, dist)
        crossing = 0
        for r, (lines, info, pd) in enumerate(outs):
            check_cell_data(lines, pd, "%s rank %d" % (case, r))
            if case == "reader":
                continue
            owned, got = info[:6], info[6:]
            if any(owned[2 * a + 1] <= owned[2 * a] for a in range(3)):  # no cells (more ranks than cell layers)
                assert len(lines.cells) == 0, "%s: rank %d owns no cells but holds lines" % (case, r)
                continue
            for c in lines.cells:  # each line on the rank whose cells hold its first point; some reach beyond
                q = (lines.points[c].astype(np.float64) - origin) / spacing  # voxels
                lo, hi = np.array(owned[0::2]), np.array(owned[1::2])
                assert (q[0] >= lo - 0.05).all() and (q[0] <= hi + 0.05).all(), \
                    "%s: rank %d holds a line starting at voxel %s, owns %s" % (case, r, q[0], owned)
                crossing += bool((q < lo - 0.05).any() or (q > hi + 0.05).any())
            # It read its owned extent and the ghost planes PVLines asked for, clipped at the lattice: in z, and in
            # y too where ParaView's translator, given more pieces than z layers, splits y as well.
            g = GHOSTS.get(w, GHOSTS_ARRAY)
            want = [x for a in range(3) for x in (max(0, owned[2 * a] - g), min(dims[a] - 1, owned[2 * a + 1] + g))]
            assert got == want, "%s: rank %d read %s for owned %s" % (case, r, got, owned)
        if ranks > 1 and case in ("stuart-a", "mc-b", "mc-array", "mc-thin"):  # lines along z: joined across ranks
            assert crossing > 0, "%s: no line reaches beyond its rank's slab" % case
        print("ok %s: %d lines on %d rank(s)%s" % (case, len(ref.cells), ranks,
                                                  "" if case == "reader" else ", %d reaching beyond their rank's slab" % crossing))
    for k, t in enumerate(mc_times):
        exact = [((1.5 - t / 2, t / 2 - 0.5, 0.0), (0.0, 0.0, 1.0))]
        union = merge([read_vtp(os.path.join(d, "mc-da-t%d-rank%d.vtp" % (k, r)))[0] for r in range(ranks)])
        ref = series_refs[k]
        assert union.canonical() == ref.canonical(), "mc-da at t = %g: the ranks' lines differ from the CLI's" % t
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
        assert mine.canonical() == theirs.canonical(), "series reader at step %d" % k
        assert mine.track is not None, "no track_id at step %d" % k
        # Each rank tracks the step's every line (gathered), so each line has the CLI's id on any number of ranks.
        assert mine.tracks() == theirs.tracks(), "series reader at step %d: track ids differ from the CLI's" % k
    print("ok series reader: %d steps advertised and read, with track ids" % len(mc_times))
    _, _, outline = read_vtp(os.path.join(d, "reader-outline.vtp"))
    assert outline.GetNumberOfPoints() == 8 and outline.GetNumberOfCells() == 12
    b = outline.GetBounds()
    assert abs(b[0] + 6) < 1e-6 and abs(b[1] - 3) < 1e-6 and abs(b[4] - 1) < 1e-6 and abs(b[5] - 3) < 1e-6, b
    print("ok reader outline")

    got = json.load(open(os.path.join(d, "refused.json")))
    for name, words in refusals.items():
        assert words in got.get(name, ""), "%s: PVLines said %r, not %r" % (name, got.get(name), words)
    print("ok refusals: %s" % ", ".join(sorted(refusals)))
    ui = json.load(open(os.path.join(d, "ui.json")))
    assert ui["w_choices"][:3] == ["a", "b", "liutex"] and sorted(ui["w_choices"][3:]) == ["u", "v"], ui["w_choices"]
    assert ui["w_choices_series"] == ["a", "b", "liutex", "Da", "v"], ui["w_choices_series"]  # time-varying input offers Da
    assert ui["defaults"] == {"W": "a", "MinStrength": 0.1, "MinSwirl": 0.0, "Tolerance": 1e-05}, ui["defaults"]
    assert ui["menus"] == ["Flow"], ui["menus"]
    assert ui["class_lut"] == {"categorical": 1, "annotations": ["0", "bifurcation line", "1", "vortex coreline"],
                               "colors": [0.95, 0.8, 0.1, 0.15, 0.75, 0.2]}, ui["class_lut"]
    print("ok W choices, defaults, menu, class colour map")


if __name__ == "__main__":
    main()
