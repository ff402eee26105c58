// Parses Gerris OutputLocation files: the velocity at the points of a regular 2D or 3D grid, a line per point per step.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "converter/volume_reader.h"

namespace pv {

// Every time step of one file, on one lattice.
struct GerrisLocation {
    Lattice lattice;            // the grid of the points: NX NY 1 for 2D points (z origin 0, z spacing 1), else 3D
    int components = 2;         // (u, v) for 2D points, (u, v, w) for 3D ones (gerris3D writes a W column)
    std::vector<double> times;  // one per frame, strictly increasing
    std::vector<float> values;  // frames x NZ x NY x NX x components, x fastest
    std::size_t filled = 0;     // grid points per frame that the file lacks because they lie inside a solid
    std::vector<std::uint8_t> fluid;  // per node: 0 where the file lacks the point (inside the solid), else 1
    std::string header;         // the column names, for descriptions
};

// True when the file's first bytes are an OutputLocation header ("# 1:t 2:x 3:y 4:z ...", any case).
bool looksLikeGerrisLocation(const std::string& firstBytes);

// Reads and validates the whole file. The points are 3D when the header names a W column and they span more
// than one z; then the grid is 3D and so are the velocities. The grid is opts' --dims / --origin / --spacing when
// given (NX NY 1 for 2D points), otherwise the regular lattice the points of the first step span. Lines map to grid nodes by rounding,
// since Gerris prints coordinates with a few significant digits, and in any order (MPI ranks write in
// groups). Points the file lacks in every step, away from the grid's border, lie inside a solid: Gerris
// skips them; their velocity reads as zero, and `fluid` marks them, so that they are left out as no fluid. Throws pv::Error with one line for a wrong
// header, missing U/V columns, non-numeric or NaN fields, off-grid, duplicated or missing points, ragged
// steps and time out of order.
GerrisLocation readGerrisLocation(const std::string& path, const ReaderOptions& opts);

}  // namespace pv
