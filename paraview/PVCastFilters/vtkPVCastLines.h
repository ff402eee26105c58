// Extracted lines as vtkPolyData, the output of both the PVLines filter and the .pvb reader.
#pragma once
#include <vector>

#include "core/extract.h"

class vtkPolyData;

// Polylines (a closed line repeats its first point index), lone points as vertices, and the point arrays
// `class` (int), `swirling_strength` and `residual` (float) that `pvcast extract` writes, and `track_id` (int,
// the line's on each of its points) when the lines carry tracks; points in double.
void pvcastLinesToPolyData(const std::vector<pv::PolyLine>& lines, vtkPolyData* out);
