"""pvbatch side of the ParaView bench: on each prepared .vti (v and pvcast's w = a), times PVLines, ParaView's
VortexCores and VTK's vtkParallelVectors (on hexahedra from vtkImageDataToPointSet) in one process, and writes
their lines as .vtp for the runner (paraview_bench.py) to measure.

Usage: [mpirun -np N] pvbatch --force-offscreen-rendering paraview_side_by_side.py PLUGIN WORKDIR
WORKDIR/cases.json lists {name, vti, repeat, methods}; WORKDIR/timings.json is written.
"""
import json
import os
import sys
import time

from paraview import servermanager
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkFiltersGeneral import vtkImageDataToPointSet
from vtkmodules.vtkFiltersFlowPaths import vtkParallelVectors
from vtkmodules.vtkIOXML import vtkXMLImageDataReader

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "paraview"))
from pvcast_vtk import load_plugin, write_vtp as save  # noqa: E402

plugin, work = sys.argv[1], sys.argv[2]
ranks = load_plugin(plugin, globals())


def timed(make, repeat):
    """Fastest of `repeat` runs, each on a fresh filter proxy made by `make` (the reader upstream stays
    up to date, so only the filter executes); returns (best, all, the last proxy)."""
    times, proxy = [], None
    for _ in range(repeat):
        if proxy is not None:
            Delete(proxy)
        proxy = make()
        t0 = time.perf_counter()
        proxy.UpdatePipeline()
        times.append(time.perf_counter() - t0)
    return min(times), times, proxy


with open(os.path.join(work, "cases.json")) as f:
    cases = json.load(f)
results = []
for c in cases:
    out = {"name": c["name"], "ranks": ranks}
    reader = XMLImageDataReader(FileName=[c["vti"]])
    reader.PointArrayStatus = ["v", "w"]
    reader.UpdatePipeline()
    if "pvlines" in c["methods"]:
        # No strength criterion: the VTK filters have none, and every line counts against theirs.
        best, times, lines = timed(lambda: PVLines(Input=reader, Vectors=["POINTS", "v"], W="a", MinStrength=0),
                                   c["repeat"])
        out["pvlines"] = {"seconds": best, "all_seconds": times}
        save(servermanager.Fetch(lines), os.path.join(work, "%s-pvlines-%d.vtp" % (c["name"], ranks)))
        Delete(lines)
    if ranks == 1 and "vortexcores" in c["methods"]:
        best, times, cores = timed(lambda: VortexCores(Input=reader, VectorField=["POINTS", "v"]), c["repeat_peers"])
        out["vortexcores"] = {"seconds": best, "all_seconds": times}
        save(servermanager.Fetch(cores), os.path.join(work, c["name"] + "-vortexcores.vtp"))
        Delete(cores)
    if ranks == 1 and "parallelvectors" in c["methods"]:
        # VTK's own filter, as DESIGN.md section 4 says to feed it: hexahedra, not voxels, with pvcast's w = a.
        r = vtkXMLImageDataReader()
        r.SetFileName(c["vti"])
        r.Update()
        t0 = time.perf_counter()
        hexes = vtkImageDataToPointSet()
        hexes.SetInputData(r.GetOutput())
        hexes.Update()
        convert = time.perf_counter() - t0
        times = []
        for _ in range(c["repeat_peers"]):
            pv = vtkParallelVectors()  # a fresh filter each run, so nothing is cached between timings
            pv.SetInputData(hexes.GetOutput())
            pv.SetFirstVectorFieldName("v")
            pv.SetSecondVectorFieldName("w")
            t0 = time.perf_counter()
            pv.Update()
            times.append(time.perf_counter() - t0)
        out["parallelvectors"] = {"seconds": min(times), "all_seconds": times, "to_pointset_seconds": convert}
        save(pv.GetOutput(), os.path.join(work, c["name"] + "-parallelvectors.vtp"))
    Delete(reader)
    results.append(out)
    print(json.dumps(out), flush=True)
with open(os.path.join(work, "timings-%d.json" % ranks), "w") as f:
    json.dump(results, f, indent=1)
