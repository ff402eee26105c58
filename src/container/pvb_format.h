// The on-disk layout of a .pvb container: fixed header, brick table entries, and what the header records.
//
// File layout (little-endian):
//   PvbHeader | brick frames (zstd, any order) | NanoVDB Mask grid buffer | BrickEntry[leafCount] | provenance text
// Leaf i of the Mask grid (NanoVDB leaf order) owns brick i. Its active voxels are the cells where Newton may
// be seeded (the dilated PV mask); inactive "halo" leaves around them carry the data a descent may wander into.
#pragma once
#include <cstddef>
#include <cstdint>

namespace pv {

constexpr char kPvbMagic[8] = {'P', 'V', 'B', 'R', 'I', 'C', 'K', '\0'};
constexpr std::uint32_t kPvbVersion = 4;  // 2: vScale and minStrength; 3: normalised fields and vUnit;
                                          // 4: contextHigh and contextFill, NaN marks of solids

struct PvbHeader {
    char magic[8];
    std::uint32_t version;
    std::uint32_t headerBytes;     // sizeof(PvbHeader): lets a reader reject foreign layouts
    std::int32_t dims[3];          // nodes of the lattice
    std::int32_t wKind;            // 0 = a, 1 = b, 2 = user file, 3 = Da (material derivative)
    double origin[3];
    double spacing[3];
    double radius;                 // mask dilation radius, world units
    double wander;                 // Newton wander bound the halo leaves were sized for, world units
    double fScale;                 // rms|v| rms|w|: unit of the relative residual
    double contextMax;             // largest vorticity magnitude
    double vScale;                 // rms|v|: with the extent, the unit of the strength criterion
    double minStrength;            // the strength criterion the mask was built with (0: none)
    double vUnit;                  // the bricks hold v / vUnit, a power of two (core/fields.h unitOf); so are the
                                   // scales above and the context: swirl and vorticity in the input's units are
                                   // the stored ones times vUnit
    double wUnit;                  // and w / wUnit (vUnit^2 for a, vUnit^3 for b, a file's own unit)
    double contextHigh;            // the vorticity magnitude's kContextQuantile quantile: the context's default top
    double contextFill;            // mean of min(vorticity / contextHigh, 1)^2: the default opacity's scale
    std::uint64_t activeVoxels;    // mask-active cells
    std::uint64_t maskOffset, maskSize;
    std::uint64_t tableOffset, leafCount;
    std::uint64_t provOffset, provSize;
    std::uint64_t rawBrickBytes;   // decoded payload size, for the compression ratio
    std::uint32_t maskCrc, tableCrc, provCrc;
    std::uint32_t headerCrc;       // CRC-32 of every byte before this field
};

struct BrickEntry {
    std::uint64_t offset;
    std::uint32_t size;
    std::uint32_t crc;
};

static_assert(sizeof(BrickEntry) == 16, "brick table entries are 16 bytes on disk");
static_assert(offsetof(PvbHeader, origin) == 32, "PvbHeader layout changed: bump kPvbVersion");
static_assert(sizeof(PvbHeader) == 240, "PvbHeader layout changed: bump kPvbVersion");

}  // namespace pv
