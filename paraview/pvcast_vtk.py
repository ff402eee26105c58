"""Small VTK file helpers for pvcast's ParaView scripts (tests, bench): image data from NumPy arrays as .vti, and
polydata as .vtp. Imports VTK only (ParaView's, from python3-paraview), so both pvbatch and /usr/bin/python3 use it.

Both write inline binary data, not VTK's default appended data: Debian 12's expat (2.5.0-1+deb12u5, with the
reparse-deferral change backported) makes VTK 9.2's XML readers fail on appended data, raw or base64 alike
("Error parsing XML ... not well-formed (invalid token)"), while inline binary reads back.
"""
import re

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter, vtkXMLPolyDataWriter


def write_vti(path, dims, spacing, origin, arrays, cell_arrays=None):
    """arrays: name -> (nz, ny, nx, 3) (or (n, 3)) values, stored as float32 point arrays; cell_arrays likewise
    per cell."""
    img = vtkImageData()
    img.SetDimensions(*dims)
    img.SetSpacing(*spacing)
    img.SetOrigin(*origin)
    for data, named in ((img.GetPointData(), arrays), (img.GetCellData(), cell_arrays or {})):
        for name, a in named.items():
            arr = numpy_support.numpy_to_vtk(np.ascontiguousarray(a, dtype=np.float32).reshape(-1, 3), deep=True)
            arr.SetName(name)
            data.AddArray(arr)
    w = vtkXMLImageDataWriter()
    w.SetInputData(img)
    w.SetFileName(path)
    w.SetDataModeToBinary()
    w.SetCompressorTypeToNone()
    if not w.Write():
        raise RuntimeError("cannot write " + path)


def write_vtp(data, path):
    w = vtkXMLPolyDataWriter()
    w.SetInputData(data)
    w.SetFileName(path)
    w.SetDataModeToBinary()
    if not w.Write():
        raise RuntimeError("cannot write " + path)


def load_plugin(path, ns):
    """LoadPlugin into `ns` and the number of ranks pvbatch runs on."""
    from paraview import servermanager
    from paraview.simple import LoadPlugin
    LoadPlugin(path, ns=ns)
    return servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()


def nrrd_lattice(path):
    """dims, spacing, origin of a NRRD header `pvcast generate` wrote (its numbers round-trip exactly)."""
    h = open(path).read()
    dims = [int(x) for x in re.search(r"sizes: 3 (\d+) (\d+) (\d+)", h).groups()]
    origin = [float(x) for x in re.search(r"space origin: \(([^)]*)\)", h).group(1).split(",")]
    dirs = re.findall(r"\(([^)]*)\)", h.split("space directions:")[1].splitlines()[0])
    spacing = [float(d.split(",")[a]) for a, d in enumerate(dirs)]
    return dims, spacing, origin
