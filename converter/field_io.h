// Reading and writing vector/scalar fields as raw float32, NRRD (detached .nhdr or attached .nrrd) and VTK XML .vti.
#pragma once
#include <string>

#include "core/grid.h"

namespace pv {

// What a headerless raw file cannot say about itself; filled from the command line.
struct RawOptions {
    Dims dims{0, 0, 0};
    Vec3d origin{0, 0, 0};
    Vec3d spacing{1, 1, 1};
    int components = 3;
    bool haveDims = false;
};

// Little-endian float32, components interleaved, x fastest; the size must match dims exactly.
Grid readRaw(const std::string& path, const RawOptions& opts);

// NRRD0001..NRRD0005, type float or double, raw or gzip encoding, either endianness, dimension 3 (scalar)
// or 4 (first axis = vector components), axis-aligned geometry only. Parsed by converter/nrrd_reader.cpp.
Grid readNrrd(const std::string& nhdrPath);

// A path ending in .nrrd gets one attached file; anything else a detached header plus "<stem>.raw".
void writeNrrd(const std::string& nhdrPath, const Grid& g);

// The same from a reader, a few slices at a time (the field is never whole in memory); a time the reader knows (a
// Gerris snapshot's) is kept as the key "time:=T", which the NRRD reader gives back as the reader's time.
class VolumeReader;
void writeNrrd(const std::string& nhdrPath, VolumeReader& reader);

// Plain little-endian float32, written atomically.
void writeRaw(const std::string& path, const Grid& g);

// VTK XML ImageData, raw appended Float32: one point array, "velocity" for vectors, "scalars" for one component;
// what pvcast's .vti reader and ParaView read. Written atomically.
void writeVti(const std::string& path, const Grid& g);

// Any input openVolume (converter/volume_reader.h) understands: raw, NRRD, .vtk, .vti, .vdb; refuses fields
// holding NaN or Inf.
Grid readField(const std::string& path, const RawOptions& opts);

}  // namespace pv
