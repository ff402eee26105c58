// VTK polydata output of extracted PV lines, legacy (.vtk) or XML (.vtp), the formats ParaView opens directly.
#pragma once
#include <string>

#include "core/extract.h"

namespace pv {

// The lines as ASCII "# vtk DataFile Version 3.0" POLYDATA: POINTS float, LINES (a closed line repeats its first
// point index, never its coordinates), single-point lines as VERTICES, and POINT_DATA class (int), swirling_strength
// and residual (float), and track_id (int, the line's, on each of its points) when the lines carry tracks. Written
// atomically; throws pv::Error.
void writeVtkLines(const std::string& path, const ExtractResult& result);

// The same polydata as VTK XML PolyData (core/vtp_write.cpp): Float32 points, Verts and Lines as connectivity and
// offsets (Int64), point data class (Int32), swirling_strength and residual (Float32), raw appended.
void writeVtpLines(const std::string& path, const ExtractResult& result);

// Either, as extract's -o extension says (core/output_formats.h): .vtk legacy, .vtp XML.
void writeLines(const std::string& path, const ExtractResult& result);

}  // namespace pv
