// Extracted lines as vtkPolyData, the output of both the PVLines filter and the .pvb reader.
#pragma once
#include <vector>

#include "core/extract.h"

class vtkPolyData;

// Polylines (a closed line repeats its first point index), lone points as vertices, the point arrays `class`
// (int), `swirling_strength` and `residual` (float) that `pvcast extract` writes, and `track_id` (int, the line's
// on each of its points) when the lines carry tracks; per line (cell) its `line_id` (its index in `lines`),
// `closed` (0/1), `length` and `coreline_share` (core/line_stats.h); points in double. Python's Lines.to_vtk builds
// the same arrays (but track_id, which Python keeps per line).
void pvcastLinesToPolyData(const std::vector<pv::PolyLine>& lines, vtkPolyData* out);
