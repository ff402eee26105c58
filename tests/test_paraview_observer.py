#!/usr/bin/python3
"""ParaView test of PVLines' Observer, ObserverRadius and W = liutex against the CLI: the tornado at four values of
its time parameter as a file series of .vti (ParaView times it 0 .. 3 by index; the CLI takes it with --series --dt
1), PVLines with Observer = optimal and ObserverRadius = 3 at a central and a one-sided step gives the lines of
`pvcast extract --series --observer optimal --observer-radius 3 --time t` point for point, and they are not the plain
(--w a) ones; W = liutex on the Burgers vortex gives `extract --w liutex`'s; Observer on a single image, which has no
dv/dt, is refused in one line. Exits 77 (skipped) without pvbatch or the plugin.

Usage: test_paraview_observer.py (PVCAST_CLI and PVCAST_PLUGIN from the environment); pvbatch runs this file again
with --pvbatch PLUGIN WORKDIR.
"""
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "paraview"))
RADIUS = 3
TIMES = (0, 2)  # step indices checked: one-sided and central dv/dt


def pvbatch_side(plugin, work):
    """Runs under pvbatch: the PVLines outputs as .vtp, the refusal's text in refused.json."""
    from paraview import servermanager
    from paraview.simple import XMLImageDataReader
    from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
    from pvcast_vtk import load_plugin, write_vtp
    load_plugin(plugin, globals())  # PVLines, below, is the plugin's, in this module's globals
    with open(os.path.join(work, "cases.json")) as f:
        c = json.load(f)
    reader = XMLImageDataReader(FileName=c["frames"])
    reader.PointArrayStatus = ["v"]
    src = PVLines(  # noqa: F821
        Input=reader)
    src.Vectors = ["POINTS", "v"]
    src.Observer = "optimal"
    src.ObserverRadius = RADIUS
    for k in TIMES:
        src.UpdatePipeline(float(k))
        write_vtp(servermanager.Fetch(src), os.path.join(work, "observer-t%d.vtp" % k))
    burgers = XMLImageDataReader(FileName=[c["burgers"]])
    burgers.PointArrayStatus = ["v"]
    liutex = PVLines(  # noqa: F821
        Input=burgers)
    liutex.Vectors = ["POINTS", "v"]
    liutex.W = "liutex"
    liutex.MinStrength = 0.0
    liutex.UpdatePipeline()
    write_vtp(servermanager.Fetch(liutex), os.path.join(work, "liutex.vtp"))
    single = PVLines(  # noqa: F821
        Input=burgers)
    single.Vectors = ["POINTS", "v"]
    single.Observer = "optimal"
    terminal = vtkOutputWindow.GetInstance()
    errors = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(errors)
    single.UpdatePipeline()
    vtkOutputWindow.SetInstance(terminal)
    with open(os.path.join(work, "refused.json"), "w") as f:
        json.dump({"single": errors.GetOutput()}, f)


def main():
    from test_python_common import cli, paraview_or_skip, read_vtk_lines, skip, workdir
    pvbatch, plugin = paraview_or_skip()
    try:
        import numpy as np
        from pvcast_vtk import nrrd_lattice, write_vti
        from test_paraview_run import read_vtp
    except ImportError:
        skip("/usr/bin/python3 cannot import vtk (apt-get install python3-paraview)")

    d = workdir("paraview-observer")

    def vti_of(generator, name, *flags):
        nhdr = os.path.join(d, name + ".nhdr")
        cli("generate", generator, "--dims", 20, 20, 20, *flags, "-o", nhdr)
        dims, spacing, origin = nrrd_lattice(nhdr)
        v = np.fromfile(os.path.join(d, name + ".raw"), dtype="<f4").reshape(dims[2], dims[1], dims[0], 3)
        write_vti(os.path.join(d, name + ".vti"), dims, spacing, origin, {"v": v})
        return os.path.join(d, name + ".vti")

    frames = [vti_of("tornado", "t%d" % k, "--time", 2 * k) for k in range(4)]
    burgers = vti_of("burgers", "burgers")
    with open(os.path.join(d, "cases.json"), "w") as f:
        json.dump({"frames": frames, "burgers": burgers}, f)
    p = subprocess.run([pvbatch, "--force-offscreen-rendering", os.path.abspath(__file__), "--pvbatch", plugin, d],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("pvbatch failed:\n" + p.stdout + p.stderr)

    series = os.path.join(d, "t*.vti")
    for k in TIMES:
        ref, plain = os.path.join(d, "cli-t%d.vtk" % k), os.path.join(d, "plain-t%d.vtk" % k)
        cli("extract", series, "--series", "--dt", 1, "--time", k, "--array", "v", "--observer", "optimal",
            "--observer-radius", RADIUS, "-o", ref)
        cli("extract", series, "--series", "--dt", 1, "--time", k, "--array", "v", "-o", plain)
        mine, want = read_vtp(os.path.join(d, "observer-t%d.vtp" % k))[0], read_vtk_lines(ref)
        assert want.cells, "the observed tornado at step %d has no lines" % k
        assert mine.canonical() == want.canonical(), "Observer optimal at step %d: PVLines' %d lines, the CLI's %d" % (
            k, len(mine.cells), len(want.cells))
        assert mine.canonical() != read_vtk_lines(plain).canonical(), "step %d: the observed lines are the plain ones" % k
        print("ok Observer optimal, ObserverRadius %d at step %d: %d lines, %d points, as extract" % (
            RADIUS, k, len(want.cells), len(want.points)))
    ref = os.path.join(d, "liutex.vtk")
    cli("extract", burgers, "--array", "v", "--w", "liutex", "--min-strength", 0, "-o", ref)
    mine, want = read_vtp(os.path.join(d, "liutex.vtp"))[0], read_vtk_lines(ref)
    assert want.cells, "the Burgers vortex has no Liutex line"
    assert mine.canonical() == want.canonical(), "W = liutex: PVLines' %d lines, the CLI's %d" % (len(mine.cells), len(want.cells))
    print("ok W = liutex on the Burgers vortex: %d lines, as extract" % len(want.cells))
    with open(os.path.join(d, "refused.json")) as f:
        refused = json.load(f)["single"]
    assert "PVLines: Observer optimal needs time-varying input (at least 2 time steps, for dv/dt); this input has" in refused, refused
    print("ok Observer on a single image is refused")
    shutil.rmtree(d)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--pvbatch":
        pvbatch_side(sys.argv[2], sys.argv[3])
    else:
        sys.path.insert(0, HERE)
        main()
