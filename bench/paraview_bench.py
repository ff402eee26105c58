#!/usr/bin/python3
"""Side by side in one pvbatch run: pvcast's PVLines (ParaView plugin), ParaView's VortexCores and VTK's
vtkParallelVectors on the same image data, with seconds, line counts and distances to the exact lines.

Every data set is exported by pvcast-export-fields (v and pvcast's w = a) into a .vti holding both; PVLines
derives its own w = a from v (fourth-order differences, as the CLI does), VortexCores derives its own from VTK's
gradients, vtkParallelVectors is given pvcast's w on hexahedra (DESIGN.md section 4). Distances are in voxels to
the exact lines of Stuart and the moving center (the other data sets have none in closed form). With --ranks N,
PVLines runs again under `mpirun -np N pvbatch`. Writes paraview.json (with the machine block) and paraview.md.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "paraview"))
from peer_vtk import EXACT, errors, machine  # noqa: E402  (the VTK peer's exact lines and error measures)
from pvcast_vtk import nrrd_lattice, write_vti  # noqa: E402

import numpy as np  # noqa: E402
import vtk  # noqa: E402
from vtk.util import numpy_support  # noqa: E402

# Full sizes take hours with Debian's ParaView, whose VTK filters are built without optimisation (see the README).
FULL = [("stuart", 128), ("moving-center", 64), ("tornado", 128), ("abc", 64), ("borromean", 64)]
QUICK = [("stuart", 64), ("moving-center", 32), ("tornado", 48), ("abc", 32), ("borromean", 32)]
METHODS = ("pvlines", "vortexcores", "parallelvectors")


def export_vti(meta, path):
    """v and w as pvcast-export-fields wrote them, into one .vti (the raw files are removed)."""
    n = meta["dims"][0] * meta["dims"][1] * meta["dims"][2]
    arrays = {name: np.fromfile(meta[name + "_file"], dtype="<f4").reshape(n, 3) for name in ("v", "w")}
    write_vti(path, meta["dims"], meta["spacing"], meta["origin"], arrays)
    for name in ("v", "w"):
        os.remove(meta[name + "_file"])


def read_lines(path):
    """Points (world coordinates), the number of polylines and of all cells of a method's output."""
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    pts = numpy_support.vtk_to_numpy(pd.GetPoints().GetData()).astype(np.float64) if pd.GetNumberOfPoints() else \
        np.zeros((0, 3))
    return pts, pd.GetNumberOfLines(), pd.GetNumberOfCells()


def run_pvbatch(plugin, work, ranks):
    cmd = ["pvbatch", "--force-offscreen-rendering", os.path.join(HERE, "paraview_side_by_side.py"), plugin, work]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit("paraview_bench: pvbatch failed:\n" + p.stdout[-2000:] + p.stderr[-2000:])
    print("pvbatch on %d rank(s): %.1f s wall" % (ranks, time.perf_counter() - t0), file=sys.stderr)
    with open(os.path.join(work, "timings-%d.json" % ranks)) as f:
        return {c["name"]: c for c in json.load(f)}


def fmt(x, nd=3):
    return "–" if x is None else ("%.*g" % (nd, x))


def markdown(res):
    m = res["machine"]
    out = ["# PVLines against ParaView's VortexCores and VTK's vtkParallelVectors", "",
           "%s, %d threads, %s; ParaView %s (VTK %s), %s. `%s`" % (m["cpu"], m["threads"], m["date"], res["paraview"],
                                                                  m["vtk"], res["note"], res["command"]), "",
           "| Data set | Grid | PVLines s | VortexCores s | ParallelVectors s | Lines PVLines / VortexCores / "
           "ParallelVectors | Max dist PVLines / VC / PV (voxels) | Mean dist PVLines / VC / PV |" +
           (" PVLines %d ranks s |" % res["ranks"] if res["ranks"] > 1 else ""),
           "|---|---|---|---|---|---|---|---|" + ("---|" if res["ranks"] > 1 else "")]
    for c in res["cases"]:
        g = lambda k, f: c[k].get(f) if k in c else None
        row = "| %s | %d³ | %s | %s | %s | %s / %s / %s | %s / %s / %s | %s / %s / %s |" % (
            c["dataset"], c["dims"][0], fmt(g("pvlines", "seconds")), fmt(g("vortexcores", "seconds")),
            fmt(g("parallelvectors", "seconds")), g("pvlines", "polylines"), g("vortexcores", "polylines"),
            g("parallelvectors", "polylines"),
            *[fmt(g(k, "max_distance_voxels"), 2) for k in METHODS], *[fmt(g(k, "mean_distance_voxels"), 2) for k in METHODS])
        if res["ranks"] > 1:
            row += " %s |" % fmt(c.get("pvlines_ranks", {}).get("seconds"))
        out.append(row)
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default="build")
    ap.add_argument("--quick", action="store_true", help="small grids (32-64^3)")
    ap.add_argument("--ranks", type=int, default=2, help="also time PVLines under mpirun -np N (1: skip)")
    ap.add_argument("--repeat-peers", type=int, default=1,
                    help="runs of each VTK filter (default 1: they take minutes, and vary less than 10%%)")
    ap.add_argument("--out", default=None, help="directory for paraview.json and paraview.md (default: print)")
    args = ap.parse_args()
    plugin = os.path.join(args.build, "paraview", "PVCast", "PVCast.so")
    exporter = os.path.join(args.build, "bin", "pvcast-export-fields")
    for need in (plugin, exporter):
        if not os.path.exists(need):
            raise SystemExit("paraview_bench: %s not found; build first (./run build, with paraview-dev)" % need)
    if not shutil.which("pvbatch"):
        raise SystemExit("paraview_bench: pvbatch not found (apt-get install paraview)")
    work = tempfile.mkdtemp(prefix="pvcast-paraview-bench-")
    sets = QUICK if args.quick else FULL
    cases, metas = [], {}
    cli = os.path.join(args.build, "bin", "pvcast")
    for name, n in sets:
        meta = json.loads(subprocess.run([exporter, "--dataset", name, "--dims", str(n), "--out", work], check=True,
                                         capture_output=True, text=True).stdout)
        # The exporter prints the lattice to 6 digits; the generator's own header has it exactly.
        nhdr = os.path.join(work, name + ".nhdr")
        subprocess.run([cli, "generate", name, "--dims", str(n), str(n), str(n), "-o", nhdr, "-q"], check=True)
        meta["dims"], meta["spacing"], meta["origin"] = nrrd_lattice(nhdr)
        for f in (nhdr, os.path.join(work, name + ".raw")):
            os.remove(f)
        vti = os.path.join(work, "%s-%d.vti" % (name, n))
        export_vti(meta, vti)
        metas[name] = meta
        cases.append({"name": name, "vti": vti, "repeat": 3, "repeat_peers": args.repeat_peers, "methods": list(METHODS)})
    with open(os.path.join(work, "cases.json"), "w") as f:
        json.dump(cases, f)
    serial = run_pvbatch(os.path.abspath(plugin), work, 1)
    distributed = {}
    if args.ranks > 1 and shutil.which("mpirun"):
        for c in cases:
            c["methods"] = ["pvlines"]
        with open(os.path.join(work, "cases.json"), "w") as f:
            json.dump(cases, f)
        distributed = run_pvbatch(os.path.abspath(plugin), work, args.ranks)

    version = subprocess.run(["pvbatch", "--version"], capture_output=True, text=True).stdout.strip().split()[-1]
    res = {"benchmark": "paraview-side-by-side", "machine": machine(), "paraview": version, "ranks": args.ranks,
           "command": "python3 bench/paraview_bench.py" + (" --quick" if args.quick else ""),
           "note": "one pvbatch process (PVLines on TBB threads, the VTK filters serial); fastest of 3 (PVLines) "
                   "and of %d (VTK filters) runs, each on a fresh filter" % args.repeat_peers, "cases": []}
    for name, n in sets:
        meta, t = metas[name], serial[name]
        c = {"dataset": name, "dims": meta["dims"], "spacing": meta["spacing"], "origin": meta["origin"]}
        for k in METHODS:
            if k not in t:
                continue
            pts, polylines, cells = read_lines(os.path.join(work, "%s-%s.vtp" % (name, k + ("-1" if k == "pvlines" else ""))))
            e = dict(t[k], polylines=polylines, cells=cells, points=int(len(pts)))
            if name in EXACT:
                e.update(errors(name, meta, pts))
            c[k] = e
        if name in distributed:
            c["pvlines_ranks"] = distributed[name]["pvlines"]
        res["cases"].append(c)
    text = json.dumps(res, indent=1)
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, "paraview.json"), "w") as f:
            f.write(text + "\n")
        with open(os.path.join(args.out, "paraview.md"), "w") as f:
            f.write(markdown(res))
        print(markdown(res))
    else:
        print(text)
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
