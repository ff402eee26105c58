#!/usr/bin/python3
"""One answer from every door: the same field and settings give the same polylines, point for point, whichever front
end asks. For every analytic data set at 64^3 and five settings (the defaults, --min-strength 0, --min-strength 0.3,
--min-swirl 0.5, --w b), the lines of `pvcast extract` on the dense input are the reference; the others must equal
them (as sets of lines: order, direction and a loop's first point aside):

  --part python:   the CLI on the container `pvcast convert` made with the same settings, and the Python module on
                   the array, on the data set's name and on the opened container;
  --part paraview: PVLines on the data set as .vti under pvbatch on 1, 2 and 3 MPI ranks, and the .pvb reader.

Every case's settings are spelled once, as CLI flags, and reach the other front ends through the parameter table's
rule (Python: the flag with '_' for '-'; ParaView: CamelCase). Exits 77 (skipped) when the module, pvbatch, mpirun
or the plugin is missing.

Usage: test_consistency.py --part python|paraview [--dims N] [--datasets a,b]   (PVCAST_CLI, PVCAST_PLUGIN, PYTHONPATH)
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "paraview"))
from test_python_common import Lines, cli, paraview_or_skip, read_vtk_lines, skip, workdir  # noqa: E402

import numpy as np  # noqa: E402

DATASETS = ["stuart", "moving-center", "tornado", "abc", "borromean"]
# Each case's settings as `pvcast extract` flags; convert gets those it takes (w, the criterion).
SETTINGS = {"defaults": [], "strength0": ["--min-strength", "0"], "strength0.3": ["--min-strength", "0.3"],
            "swirl0.5": ["--min-swirl", "0.5"], "w-b": ["--w", "b"]}
CONVERT_FLAGS = ("--w", "--min-strength")


def pairs(flags):
    """[('--w', 'b'), ...] from a flag list whose flags take one value each."""
    return [(flags[i], flags[i + 1]) for i in range(0, len(flags), 2)]


def python_keywords(flags):
    return {f[2:].replace("-", "_"): (float(v) if f != "--w" else v) for f, v in pairs(flags)}


def paraview_properties(flags):
    return {"".join(w.capitalize() for w in f[2:].split("-")) if f != "--w" else "W": (float(v) if f != "--w" else v)
            for f, v in pairs(flags)}


def compare(label, got, ref):
    g, r = got.canonical(), ref.canonical()
    if g != r:
        missing = len(set(r) - set(g))
        extra = len(set(g) - set(r))
        raise AssertionError("%s: %d lines, the CLI's %d (%d of the CLI's missing, %d not the CLI's)" %
                             (label, len(g), len(r), missing, extra))


def prepare(d, dims, datasets):
    """The reference lines and each case's container; returns the case list."""
    cases = []
    for ds in datasets:
        for name, flags in SETTINGS.items():
            case = "%s-%s" % (ds, name)
            ref = os.path.join(d, case + "-cli.vtk")
            cli("extract", ds, "--dims", dims, dims, dims, *flags, "-o", ref)
            pvb = os.path.join(d, case + ".pvb")
            conv = [x for f, v in pairs(flags) if f in CONVERT_FLAGS for x in (f, v)]
            cli("convert", ds, "--dims", dims, dims, dims, *conv, "-o", pvb)
            cases.append({"case": case, "dataset": ds, "flags": flags, "ref": ref, "pvb": pvb})
    return cases


def part_python(d, dims, cases):
    try:
        import pvcast
    except ImportError as e:
        skip("the pvcast module is not importable (%s)" % e)
    arrays = {}
    for c in cases:
        ref = read_vtk_lines(c["ref"])
        kw = python_keywords(c["flags"])
        got = os.path.join(d, c["case"] + "-container.vtk")
        cli("extract", c["pvb"], *c["flags"], "-o", got)
        compare(c["case"] + ": CLI on its container", read_vtk_lines(got), ref)
        if c["dataset"] not in arrays:
            arrays[c["dataset"]] = pvcast.generate(c["dataset"], dims=(dims, dims, dims))
        v, spacing, origin = arrays[c["dataset"]]
        compare(c["case"] + ": Python on the array",
                Lines.from_module(pvcast.extract(v, spacing=spacing, origin=origin, **kw)), ref)
        compare(c["case"] + ": Python on the name",
                Lines.from_module(pvcast.extract(c["dataset"], dims=(dims, dims, dims), **kw)), ref)
        kw_container = {k: x for k, x in kw.items() if k != "w"}  # a container holds its own w
        compare(c["case"] + ": Python on the opened container",
                Lines.from_module(pvcast.extract(pvcast.open(c["pvb"]), **kw_container)), ref)
        print("ok %s: %d lines from the CLI (dense, container) and Python (array, name, container)" %
              (c["case"], len(ref.cells)))


def part_paraview(d, dims, cases):
    pvbatch, plugin = paraview_or_skip()
    if not shutil.which("mpirun"):
        skip("mpirun is not installed (apt-get install openmpi-bin)")
    try:
        from pvcast_vtk import write_vti
    except ImportError:
        skip("/usr/bin/python3 cannot import vtk (apt-get install python3-paraview)")
    from test_paraview_run import merge, read_vtp
    written = set()
    jobs = []
    for c in cases:
        vti = os.path.join(d, c["dataset"] + ".vti")
        if vti not in written:
            nhdr = os.path.join(d, c["dataset"] + ".nhdr")
            cli("generate", c["dataset"], "--dims", dims, dims, dims, "-o", nhdr)
            from pvcast_vtk import nrrd_lattice
            lat = nrrd_lattice(nhdr)
            v = np.fromfile(os.path.join(d, c["dataset"] + ".raw"), dtype="<f4")
            write_vti(vti, lat[0], lat[1], lat[2], {"v": v.reshape(-1, 3)})
            written.add(vti)
        props = paraview_properties(c["flags"])
        jobs.append({"kind": "filter", "name": c["case"] + "-filter", "vti": vti, "arrays": ["v"], "props": props})
        reader_props = {k: x for k, x in props.items() if k != "W"}
        jobs.append({"kind": "reader", "name": c["case"] + "-reader", "pvb": c["pvb"], "props": reader_props})
    with open(os.path.join(d, "cases.json"), "w") as f:
        json.dump(jobs, f)
    for ranks in (1, 2, 3):
        for j in jobs:
            for r in range(ranks):
                p = os.path.join(d, "%s-rank%d.vtp" % (j["name"], r))
                if os.path.exists(p):
                    os.remove(p)
        cmd = [pvbatch, "--force-offscreen-rendering", os.path.join(HERE, "test_paraview.py"), plugin, d]
        if ranks > 1:
            cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit("pvbatch on %d rank(s) failed (%d):\n%s\n%s" % (ranks, p.returncode, p.stdout[-3000:],
                                                                     p.stderr[-3000:]))
        for c in cases:
            ref = read_vtk_lines(c["ref"])
            for kind in ("filter", "reader"):
                outs = [read_vtp(os.path.join(d, "%s-%s-rank%d.vtp" % (c["case"], kind, r)))[0] for r in range(ranks)]
                compare("%s: PVLines %s on %d rank(s)" % (c["case"], kind, ranks), merge(outs), ref)
        print("ok %d cases: PVLines and the .pvb reader on %d rank(s) give the CLI's lines (%.1f s)" %
              (len(cases), ranks, time.perf_counter() - t0))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--part", choices=["python", "paraview"], required=True)
    ap.add_argument("--dims", type=int, default=64)
    ap.add_argument("--datasets", default=",".join(DATASETS))
    args = ap.parse_args()
    d = workdir("consistency-" + args.part)
    t0 = time.perf_counter()
    cases = prepare(d, args.dims, args.datasets.split(","))
    print("prepared %d cases (%.1f s)" % (len(cases), time.perf_counter() - t0))
    (part_python if args.part == "python" else part_paraview)(d, args.dims, cases)


if __name__ == "__main__":
    main()
