// Parses Gerris OutputLocation files: (U, V) sampled at the points of a regular 2D grid, one line per point per step.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "converter/volume_reader.h"

namespace pv {

// Every time step of one file, on one lattice.
struct GerrisLocation {
    Lattice lattice;            // NX NY 1: the grid of the points (z origin 0, z spacing 1)
    std::vector<double> times;  // one per frame, strictly increasing
    std::vector<float> uv;      // frames x NY x NX x (u, v), x fastest
    std::size_t filled = 0;     // grid points per frame that the file lacks because they lie inside a solid
    std::string header;         // the column names, for descriptions
};

// True when the file's first bytes are an OutputLocation header ("# 1:t 2:x 3:y 4:z ...", any case).
bool looksLikeGerrisLocation(const std::string& firstBytes);

// Reads and validates the whole file. The grid is opts' --dims NX NY 1 / --origin / --spacing when given,
// otherwise the regular lattice the points of the first step span. Lines map to grid nodes by rounding,
// since Gerris prints coordinates with a few significant digits, and in any order (MPI ranks write in
// groups). Points the file lacks in every step, away from the grid's border, lie inside a solid: Gerris
// skips them, and they get zero velocity, the no-slip value. Throws pv::Error with one line for a wrong
// header, missing U/V columns, non-numeric or NaN fields, off-grid, duplicated or missing points, ragged
// steps and time out of order.
GerrisLocation readGerrisLocation(const std::string& path, const ReaderOptions& opts);

}  // namespace pv
