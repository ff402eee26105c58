#!/usr/bin/python3
"""Writes the small VTK fixtures in tests/data/vti/ that tests/test_readers.cpp reads back.

Needs VTK under the system /usr/bin/python3 (python3-paraview provides it, ParaView's VTK 9.2); it is not a
build or CI dependency, since the output is committed. Every file holds the same 5x4x3 grid, origin
(1, 2, 3), spacing (0.5, 0.25, 2), with two 3-component point arrays whose values are short decimals,
exact in float32 and in any ASCII formatting VTK chooses:
    velocity (Float32) = (x + 2y, y z, 0.5 - x)
    other    (Float64) = (x y, z - y, x x + z)
Keep these formulas in step with the test.
"""
import os

import vtk

DIMS = (5, 4, 3)
ORIGIN = (1.0, 2.0, 3.0)
SPACING = (0.5, 0.25, 2.0)
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "vti")


def image():
    img = vtk.vtkImageData()
    img.SetDimensions(*DIMS)
    img.SetOrigin(*ORIGIN)
    img.SetSpacing(*SPACING)
    velocity = vtk.vtkFloatArray()
    velocity.SetName("velocity")
    velocity.SetNumberOfComponents(3)
    other = vtk.vtkDoubleArray()
    other.SetName("other")
    other.SetNumberOfComponents(3)
    for k in range(DIMS[2]):
        for j in range(DIMS[1]):
            for i in range(DIMS[0]):  # x fastest, as VTK stores points
                x = ORIGIN[0] + i * SPACING[0]
                y = ORIGIN[1] + j * SPACING[1]
                z = ORIGIN[2] + k * SPACING[2]
                velocity.InsertNextTuple3(x + 2 * y, y * z, 0.5 - x)
                other.InsertNextTuple3(x * y, z - y, x * x + z)
    img.GetPointData().AddArray(velocity)
    img.GetPointData().AddArray(other)
    return img


def write_vti(name, mode, compress=False, encode=False, header64=True, big_endian=False, block_size=None):
    w = vtk.vtkXMLImageDataWriter()
    w.SetFileName(os.path.join(OUT, name))
    w.SetInputData(image())
    {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended}[mode]()
    w.SetEncodeAppendedData(1 if encode else 0)
    if compress:
        w.SetCompressorTypeToZLib()
    else:
        w.SetCompressorTypeToNone()
    if header64:
        w.SetHeaderTypeToUInt64()
    else:
        w.SetHeaderTypeToUInt32()
    if big_endian:
        w.SetByteOrderToBigEndian()
    else:
        w.SetByteOrderToLittleEndian()
    if block_size:
        w.SetBlockSize(block_size)
    assert w.Write() == 1, name


def write_legacy(name, binary):
    img = image()
    img.GetPointData().SetActiveVectors("velocity")  # written as VECTORS; "other" goes into a FIELD block
    w = vtk.vtkStructuredPointsWriter()
    w.SetFileName(os.path.join(OUT, name))
    w.SetInputData(img)
    if binary:
        w.SetFileTypeToBinary()
    else:
        w.SetFileTypeToASCII()
    assert w.Write() == 1, name


def main():
    os.makedirs(OUT, exist_ok=True)
    write_vti("ascii.vti", "ascii")
    write_vti("binary.vti", "binary")
    write_vti("binary_u32.vti", "binary", header64=False)
    write_vti("binary_zlib.vti", "binary", compress=True)
    write_vti("binary_zlib_u32.vti", "binary", compress=True, header64=False)
    write_vti("appended_raw.vti", "appended")
    write_vti("appended_raw_u32_be.vti", "appended", header64=False, big_endian=True)
    write_vti("appended_raw_zlib.vti", "appended", compress=True)
    write_vti("appended_raw_zlib_blocks.vti", "appended", compress=True, header64=False, block_size=256)
    write_vti("appended_base64.vti", "appended", encode=True)
    write_vti("appended_base64_zlib.vti", "appended", compress=True, encode=True, header64=False)
    write_legacy("legacy_ascii.vtk", binary=False)
    write_legacy("legacy_binary.vtk", binary=True)


if __name__ == "__main__":
    main()
