// One leaf's payload ("brick"): v, w and two scalars on its 9^3 nodes, and its zstd frame encoding.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "shaders/shared/bindings.h"

namespace pv {

// A leaf covers 8^3 cells; trilinear sampling of its cells needs the nodes up to offset 8, hence 9^3 nodes.
constexpr int kLeafDim = 8;
constexpr int kBrickDim = kLeafDim + 1;
constexpr int kBrickNodes = kBrickDim * kBrickDim * kBrickDim;
// Per node: v (3), w (3), vorticity magnitude, swirling strength (PV_CHANNEL_* in shaders/shared/bindings.h).
constexpr int kBrickChannels = PV_BRICK_CHANNELS;
constexpr int kBrickFloats = kBrickNodes * kBrickChannels;
static_assert(kBrickDim == PV_BRICK_DIM && kBrickNodes == PV_BRICK_NODES && kBrickFloats == PV_BRICK_FLOATS,
              "the shader's brick layout (shaders/shared/bindings.h) must match the host's");

// Decoded brick, structure of arrays: channel c of node n at [c * kBrickNodes + n], n = (k * 9 + j) * 9 + i.
struct Brick {
    std::vector<float> data = std::vector<float>(kBrickFloats, 0.f);
    float* channel(int c) { return data.data() + std::size_t(c) * kBrickNodes; }
    const float* channel(int c) const { return data.data() + std::size_t(c) * kBrickNodes; }
    static int node(int i, int j, int k) { return (k * kBrickDim + j) * kBrickDim + i; }
};

// Byte-shuffles each float plane (all first bytes, then all second bytes...) and compresses to one zstd frame.
// Shuffling groups the slowly varying sign and exponent bytes, which zstd compresses better than interleaved floats.
std::string encodeBrick(const Brick& b, int level = 3);

// Inverse of encodeBrick; throws pv::Error on a corrupt or wrong-sized frame, or one holding NaN or Inf.
void decodeBrick(const void* frame, std::size_t size, Brick& out);

// CRC-32 (zlib's) of a byte range: the container's checksum.
std::uint32_t checksum(const void* data, std::size_t size);

}  // namespace pv
