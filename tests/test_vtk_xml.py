#!/usr/bin/python3
"""The VTK XML files pvcast writes, read by ParaView's VTK (python3-paraview's `import vtk`).

`extract -o x.vtp` gives vtkXMLPolyDataReader the polydata that vtkPolyDataReader reads from `extract -o x.vtk`:
the same points, vertices, lines (closed ones included) and point arrays, value for value. `generate -o x.vti`
gives vtkXMLImageDataReader the lattice and the samples of `generate -o x.raw`. Exits 77 (skipped) without vtk.

Usage: test_vtk_xml.py   (PVCAST_CLI from the environment)
"""
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_python_common import cli, skip, workdir  # noqa: E402

try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError as e:
    skip("no VTK for Python (python3-paraview): %s" % e)

import numpy as np  # noqa: E402


def read(reader, path):
    r = reader()
    r.SetFileName(path)
    if hasattr(r, "ReadAllScalarsOn"):
        r.ReadAllScalarsOn()  # as ParaView's legacy reader does: every SCALARS section, not the first only
    r.Update()
    return r.GetOutput()


def cells(array):
    """A vtkCellArray as a list of point id lists."""
    ids, out = vtk.vtkIdList(), []
    array.InitTraversal()
    while array.GetNextCell(ids):
        out.append([ids.GetId(i) for i in range(ids.GetNumberOfIds())])
    return out


def check_lines(d):
    # Tornado at 32^3 without the strength criterion: isolated points (vertices) and closed loops among its lines.
    vtp, legacy = os.path.join(d, "t.vtp"), os.path.join(d, "t.vtk")
    for out in (vtp, legacy):
        cli("extract", "tornado", "--dims", "32", "32", "32", "--min-strength", "0", "-o", out)
    x, l = read(vtk.vtkXMLPolyDataReader, vtp), read(vtk.vtkPolyDataReader, legacy)
    assert x.GetNumberOfPoints() > 0 and x.GetNumberOfVerts() > 0, "the case should have lines and vertices"
    assert np.array_equal(vtk_to_numpy(x.GetPoints().GetData()), vtk_to_numpy(l.GetPoints().GetData()))
    for name in ("Verts", "Lines"):
        cx, cl = cells(getattr(x, "Get" + name)()), cells(getattr(l, "Get" + name)())
        assert cx == cl, "%s differ: %d and %d cells" % (name, len(cx), len(cl))
    assert any(c[0] == c[-1] and len(c) > 2 for c in cells(x.GetLines())), "the case should have a closed line"
    for name in ("class", "swirling_strength", "residual"):
        ax, al = x.GetPointData().GetArray(name), l.GetPointData().GetArray(name)
        assert ax is not None and al is not None, "point array %s missing" % name
        assert ax.GetDataTypeAsString() == al.GetDataTypeAsString(), name
        assert np.array_equal(vtk_to_numpy(ax), vtk_to_numpy(al)), name
    print("lines: %d points, %d lines, %d vertices agree" % (x.GetNumberOfPoints(), x.GetNumberOfLines(),
                                                           x.GetNumberOfVerts()))


def check_image(d):
    vti, raw = os.path.join(d, "s.vti"), os.path.join(d, "s.raw")
    for out in (vti, raw):
        cli("generate", "stuart", "--dims", "20", "16", "12", "-o", out)
    img = read(vtk.vtkXMLImageDataReader, vti)
    assert img.GetDimensions() == (20, 16, 12), img.GetDimensions()
    assert img.GetOrigin() == (-6.0, -2.0, 1.0), img.GetOrigin()
    assert np.allclose(img.GetSpacing(), (9 / 19, 4 / 15, 2 / 11), rtol=1e-15, atol=0), img.GetSpacing()
    v = img.GetPointData().GetVectors()
    assert v is not None and v.GetName() == "velocity" and v.GetNumberOfComponents() == 3
    assert np.array_equal(vtk_to_numpy(v).ravel(), np.fromfile(raw, "<f4"))
    print("image: 20x16x12 velocity agrees with the raw samples")


if __name__ == "__main__":
    d = workdir("vtkxml")
    try:
        check_lines(d)
        check_image(d)
    finally:
        shutil.rmtree(d)
