"""The pvbatch side of the ParaView tests: loads the plugin, runs each case test_paraview_run.py prepared (PVLines on
a .vti, the .pvb reader, inputs PVLines must refuse) and writes every rank's output as case-rankR.vtp, the error
text of each refused case to refused.json and what the GUI would show (W's choices, the class colour map, the
menu category, the defaults) to ui.json, for the driver to compare.

Usage: [mpirun -np N] pvbatch --force-offscreen-rendering test_paraview.py PLUGIN WORKDIR
"""
import json
import os
import sys

from paraview import servermanager
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "paraview"))
from pvcast_vtk import load_plugin, write_vtp as save  # noqa: E402

plugin, work = sys.argv[1], sys.argv[2]
ranks = load_plugin(plugin, globals())
# What vtkErrorMacro prints in a refused case goes to a string window; pvbatch's own window, which also carries
# Python's tracebacks, is back in place for everything else.
terminal = vtkOutputWindow.GetInstance()


def lines_filter(c):
    reader = XMLImageDataReader(FileName=[c["vti"]])
    reader.PointArrayStatus = c.get("arrays", [])
    if c.get("cell_arrays"):
        reader.CellArrayStatus = c["cell_arrays"]
    src = PVLines(Input=reader)
    src.Vectors = c.get("vectors", ["POINTS", "v"])
    if "w" in c:
        src.W = c["w"]
    return reader, src


with open(os.path.join(work, "cases.json")) as f:
    cases = json.load(f)


def save_ranks(src, name, time=None):
    if time is None:
        src.UpdatePipeline()
    else:
        src.UpdatePipeline(time)
    for r in range(ranks):
        save(servermanager.Fetch(src, r) if ranks > 1 else servermanager.Fetch(src), os.path.join(work, "%s-rank%d.vtp" % (name, r)))


refused, ui = {}, {}
for c in cases:
    if c["kind"] == "filter-da":  # time-varying image data: PVLines asks for the neighbouring steps itself
        reader = XMLImageDataReader(FileName=c["frames"])  # a file series, timed by its index
        reader.PointArrayStatus = ["v"]
        assert list(reader.TimestepValues) == c["times"], reader.TimestepValues
        src = PVLines(Input=reader)
        src.Vectors = ["POINTS", "v"]
        src.W = "Da"
        reader.UpdatePipeline()
        domain = src.GetProperty("W").SMProperty.FindDomain("vtkSMStringListDomain")
        domain.Update(None)
        ui["w_choices_series"] = [domain.GetString(i) for i in range(domain.GetNumberOfStrings())]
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
    if c["kind"] == "refuse":
        _, src = lines_filter(c)
        for prop, value in c.get("props", {}).items():
            setattr(src, prop, value)
        errors = vtkStringOutputWindow()
        vtkOutputWindow.SetInstance(errors)
        src.UpdatePipeline()
        vtkOutputWindow.SetInstance(terminal)
        refused[c["name"]] = errors.GetOutput()
        continue
    if c["kind"] == "filter":
        reader, src = lines_filter(c)
        if c["name"] == "mc-array":  # what the GUI shows: W's dropdown, the defaults, the menu, the colour map
            reader.UpdatePipeline()
            fresh = PVLines(Input=reader)
            domain = fresh.GetProperty("W").SMProperty.FindDomain("vtkSMStringListDomain")
            domain.Update(None)
            ui["w_choices"] = [domain.GetString(i) for i in range(domain.GetNumberOfStrings())]
            ui["defaults"] = {p: fresh.GetProperty(p).SMProperty.GetElement(0)
                              for p in ("W", "MinStrength", "MinSwirl", "Tolerance")}
            hints = fresh.SMProxy.GetHints()
            ui["menus"] = [hints.GetNestedElement(i).GetAttribute("category") for i in range(hints.GetNumberOfNestedElements())
                           if hints.GetNestedElement(i).GetName() == "ShowInMenu"]
            lut = GetColorTransferFunction("class")
            ui["class_lut"] = {"categorical": lut.InterpretValuesAsCategories, "annotations": list(lut.Annotations),
                               "colors": list(lut.IndexedColors)}
            Delete(fresh)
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
with open(os.path.join(work, "refused.json"), "w") as f:
    json.dump(refused, f)
with open(os.path.join(work, "ui.json"), "w") as f:
    json.dump(ui, f)
with open(os.path.join(work, "ranks.txt"), "w") as f:
    f.write("%d\n" % ranks)
