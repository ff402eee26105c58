// A VolumeReader over samples already in memory (a NumPy or VTK array), read in place: the converter and the dense
// loaders take slices out of it as they take them out of a file.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "converter/array_reader.h"
#include "converter/volume_reader.h"

namespace pv {

// Where the samples lie: node (i, j, k), component c at data + k * stride[0] + j * stride[1] + i * stride[2] +
// c * stride[3] bytes (a C-order (nz, ny, nx, components) array has the strides NumPy reports for it). Any strides
// work; C-order float32 slices are copied out in one piece, others element by element, float64 narrowed.
struct MemoryVolume {
    const void* data = nullptr;
    SampleType type = SampleType::Float32;
    Lattice lattice;
    int components = 3;
    std::array<std::int64_t, 4> strides{0, 0, 0, 0};
    std::string name;  // what messages call it, e.g. "v"
};

// The memory must outlive the reader and stay unchanged while it is read. Throws pv::Error on a bad lattice.
std::unique_ptr<VolumeReader> openMemoryVolume(const MemoryVolume& volume);

}  // namespace pv
