"""The pvbatch side of the ParaView tests: loads the plugin, runs each case test_paraview_run.py prepared (PVLines on
a .vti, the .pvb reader) and writes every rank's output as case-rankR.vtp for the driver to compare.

Usage: [mpirun -np N] pvbatch --force-offscreen-rendering test_paraview.py PLUGIN WORKDIR
"""
import json
import os
import sys

from paraview import servermanager
from paraview.simple import *  # noqa: F401,F403
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "paraview"))
from pvcast_vtk import load_plugin, write_vtp as save  # noqa: E402

plugin, work = sys.argv[1], sys.argv[2]
ranks = load_plugin(plugin, globals())


with open(os.path.join(work, "cases.json")) as f:
    cases = json.load(f)
def save_ranks(src, name, time=None):
    if time is None:
        src.UpdatePipeline()
    else:
        src.UpdatePipeline(time)
    for r in range(ranks):
        save(servermanager.Fetch(src, r) if ranks > 1 else servermanager.Fetch(src), os.path.join(work, "%s-rank%d.vtp" % (name, r)))


for c in cases:
    if c["kind"] == "filter-da":  # time-varying image data: PVLines asks for the neighbouring steps itself
        reader = XMLImageDataReader(FileName=c["frames"])  # a file series, timed by its index
        reader.PointArrayStatus = ["v"]
        assert list(reader.TimestepValues) == c["times"], reader.TimestepValues
        src = PVLines(Input=reader)
        src.Vectors = ["POINTS", "v"]
        src.W = "Da"
        for k, t in enumerate(c["times"]):
            save_ranks(src, "%s-t%d" % (c["name"], k), t)
        continue
    if c["kind"] == "series-reader":
        src = OpenDataFile(c["pvb"])
        assert src.GetXMLName() == "PVBReader", src.GetXMLName()
        with open(os.path.join(work, c["name"] + "-times.txt"), "w") as f:
            f.write(" ".join(repr(t) for t in src.TimestepValues) + "\n")
        for k, t in enumerate(c["times"]):
            save_ranks(src, "%s-t%d" % (c["name"], k), t)
        continue
    if c["kind"] == "filter":
        reader = XMLImageDataReader(FileName=[c["vti"]])
        reader.PointArrayStatus = c["arrays"]
        src = PVLines(Input=reader)
        src.Vectors = ["POINTS", "v"]
        if "w" in c:
            src.W = c["w"]
    else:
        src = OpenDataFile(c["pvb"])  # the reader factory picks PVBReader by the .pvb extension
        assert src.GetXMLName() == "PVBReader", src.GetXMLName()
        save(servermanager.Fetch(src, 0, None, 1), os.path.join(work, c["name"] + "-outline.vtp"))
    for prop, value in c.get("props", {}).items():  # the settings a case spells as ParaView properties
        setattr(src, prop, value)
    src.UpdatePipeline()
    for r in range(ranks):
        save(servermanager.Fetch(src, r) if ranks > 1 else servermanager.Fetch(src),
             os.path.join(work, "%s-rank%d.vtp" % (c["name"], r)))
with open(os.path.join(work, "ranks.txt"), "w") as f:
    f.write("%d\n" % ranks)
