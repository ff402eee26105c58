// The hostile-container catalogue: mutations of a real container, each with the message its refusal must carry.
// Used by the container, CLI and Vulkan tests; every crafted file gets all its checksums recomputed (pvb_craft.h).
#pragma once
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "cli_run.h"
#include "container/pvb_file.h"
#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "pvb_craft.h"

namespace pvcraft {

using pvtest::Scratch;

// A real container (moving center, 24^3: 27 leaves, leaves on the lattice's upper faces) as bytes.
inline std::string baseContainer(const Scratch& s) {
    const std::string path = s / "base.pvb";
    pv::convertToPvb([] { return pv::openGenerator("moving-center", {24, 24, 24}, 0.0); }, path, pv::ConvertOptions{});
    return pvtest::slurp(path);
}

struct Craft {
    const char* what;
    std::function<void(std::string&)> mutate;
    const char* message;  // what the one line must say
    bool inBricks = false;  // only a decoded brick shows it: info, which decodes none, describes the container
};

inline pv::PvbHeader header(const std::string& b) { return get<pv::PvbHeader>(b, 0); }
inline void editHeader(std::string& b, const std::function<void(pv::PvbHeader&)>& f) {
    pv::PvbHeader h = header(b);
    f(h);
    put(b, 0, h);
}

// Byte offset of leaf n's origin (its bbox minimum).
inline std::size_t leafAt(const std::string& b, std::size_t n) { return pvcraft::Layout(b).leaf + n * sizeof(pvcraft::LeafData); }

// A leaf whose cells reach the lattice's last cell plane in x (origin 16 of 23 cells), found by its origin.
inline std::size_t leafOnUpperX(const std::string& b) {
    for (std::size_t n = 0; n < header(b).leafCount; ++n)
        if (get<nanovdb::Coord>(b, leafAt(b, n))[0] == 16) return n;
    FAIL("no leaf at x = 16");
    return 0;
}

inline std::vector<Craft> crafts() {
    using nanovdb::GridData;
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    return {
        {"grid index", [](std::string& b) { put<std::uint32_t>(b, pvcraft::Layout(b).grid + offsetof(GridData, mGridIndex), 3); },
         "claims to be grid 3 of 1"},
        {"grid count", [](std::string& b) { put<std::uint32_t>(b, pvcraft::Layout(b).grid + offsetof(GridData, mGridCount), 2); },
         "claims to be grid 0 of 2"},
        {"grid size", [](std::string& b) { put<std::uint64_t>(b, pvcraft::Layout(b).grid + offsetof(GridData, mGridSize), 1 << 30); },
         "claims 1073741824 bytes"},
        {"grid type", [](std::string& b) { put(b, pvcraft::Layout(b).grid + offsetof(GridData, mGridType), nanovdb::GridType::Float); },
         "is not a Mask grid"},
        {"magic", [](std::string& b) { b[pvcraft::Layout(b).grid] ^= 1; }, "lacks the NanoVDB magic number"},
        {"map", [](std::string& b) {
             const std::size_t at = pvcraft::Layout(b).grid + offsetof(GridData, mMap) + offsetof(nanovdb::Map, mMatD);
             put<double>(b, at, 2 * get<double>(b, at));
         }, "maps index space onto a different lattice"},
        {"leaf offset", [](std::string& b) { put<std::uint64_t>(b, pvcraft::Layout(b).tree, std::uint64_t(1) << 40); },
         "leaf nodes outside their part"},
        {"leaf count", [](std::string& b) {
             const std::size_t at = pvcraft::Layout(b).tree + offsetof(pvcraft::TreeData, mNodeCount);
             put<std::uint32_t>(b, at, get<std::uint32_t>(b, at) + 1000);
         }, "leaf nodes outside their part"},
        {"lower count", [](std::string& b) {
             const std::size_t at = pvcraft::Layout(b).tree + offsetof(pvcraft::TreeData, mNodeCount) + 4;
             put<std::uint32_t>(b, at, 0);
         }, "an upper node pointing outside the lower nodes"},
        {"root table size", [](std::string& b) {
             put<std::uint32_t>(b, pvcraft::Layout(b).root + offsetof(pvcraft::RootData, mTableSize), 0x7fffffff);
         }, "root claims 2147483647 tiles"},
        {"root tile child", [](std::string& b) {
             const std::size_t at = pvcraft::Layout(b).tiles + offsetof(pvcraft::RootData::Tile, child);
             put<std::int64_t>(b, at, get<std::int64_t>(b, at) + 32);
         }, "root tile 0 points outside the upper nodes"},
        {"root tile key", [](std::string& b) {
             put<std::uint64_t>(b, pvcraft::Layout(b).tiles, std::uint64_t(5) << 42);
         }, "root tile outside the lattice"},
        {"upper child", [](std::string& b) {
             const pvcraft::Layout l(b);
             put<std::int64_t>(b, pvcraft::Layout::firstChildSlot<pvcraft::UpperData>(b, l.upper), -(std::int64_t(1) << 50));
         }, "pointing outside the lower nodes"},
        {"lower child", [](std::string& b) {
             const pvcraft::Layout l(b);
             put<std::int64_t>(b, pvcraft::Layout::firstChildSlot<pvcraft::LowerData>(b, l.lower),
                               std::int64_t(l.leaf + sizeof(pvcraft::LeafData)) - std::int64_t(l.lower));
         }, "twice"},
        {"leaf origin", [](std::string& b) {
             const std::size_t at = leafAt(b, 0);
             put<std::int32_t>(b, at, get<std::int32_t>(b, at) + 8);
         }, "origin is not where its parent puts it"},
        // NanoVDB stores each node's active bounds (empty for a node of halo leaves only); they must be the cells'.
        {"leaf bounds", [](std::string& b) {
             const std::size_t at = leafAt(b, 0) + offsetof(pvcraft::LeafData, mBBoxDif);
             put<std::uint8_t>(b, at, std::uint8_t(get<std::uint8_t>(b, at) + 1));
         }, "a leaf whose bounding box is not that of its active cells"},
        {"lower bounds", [](std::string& b) {
             const std::size_t at = pvcraft::Layout(b).lower + offsetof(pvcraft::LowerData, mBBox) + sizeof(nanovdb::Coord);
             put<std::int32_t>(b, at, get<std::int32_t>(b, at) + 1);  // max x, past the last active cell
         }, "a lower node whose bounding box is not that of its active cells"},
        {"lower bounds emptied", [](std::string& b) {
             put(b, pvcraft::Layout(b).lower + offsetof(pvcraft::LowerData, mBBox), nanovdb::CoordBBox());
         }, "a lower node whose bounding box is not that of its active cells"},
        {"lower origin", [](std::string& b) {
             // The bounds moved by a whole node in x: what they say of the node's origin is wrong.
             const std::size_t at = pvcraft::Layout(b).lower + offsetof(pvcraft::LowerData, mBBox);
             for (std::size_t x : {at, at + sizeof(nanovdb::Coord)}) put<std::int32_t>(b, x, get<std::int32_t>(b, x) + 128);
         }, "a lower node whose origin is not where its parent puts it"},
        {"upper bounds", [](std::string& b) {
             const std::size_t at = pvcraft::Layout(b).upper + offsetof(pvcraft::UpperData, mBBox) + sizeof(nanovdb::Coord) + 8;
             put<std::int32_t>(b, at, get<std::int32_t>(b, at) - 1);  // max z, short of the last active cell
         }, "an upper node whose bounding box is not that of its active cells"},
        {"root bounds", [](std::string& b) {
             const std::size_t at = pvcraft::Layout(b).root + offsetof(pvcraft::RootData, mBBox);
             put<std::int32_t>(b, at, get<std::int32_t>(b, at) - 1);
         }, "a root whose bounding box is not that of its active cells"},
        {"active cell outside", [](std::string& b) {
             // Bit (x << 6) | (y << 3) | z with x = 7: cell 23 in x, one past the last of 23 cells.
             const std::size_t at = leafAt(b, leafOnUpperX(b)) + offsetof(pvcraft::LeafData, mValueMask) + 7 * 8;
             put<std::uint64_t>(b, at, get<std::uint64_t>(b, at) | 1);
         }, "active cells outside the lattice"},
        {"active voxel count", [](std::string& b) { editHeader(b, [](pv::PvbHeader& h) { h.activeVoxels += 1; }); },
         "active cells but the mask holds"},
        {"dims below 2", [](std::string& b) { editHeader(b, [](pv::PvbHeader& h) { h.dims[1] = 1; }); }, "at least 2"},
        {"dims beyond 2^48 nodes", [](std::string& b) {
             editHeader(b, [](pv::PvbHeader& h) { h.dims[0] = h.dims[1] = h.dims[2] = 0x7fffffff; });
         }, "more than 2^48 nodes"},
        {"spacing 0", [](std::string& b) { editHeader(b, [](pv::PvbHeader& h) { h.spacing[2] = 0; }); }, "spacing 0 is not"},
        {"spacing NaN", [nan](std::string& b) { editHeader(b, [nan](pv::PvbHeader& h) { h.spacing[0] = nan; }); }, "spacing nan"},
        {"origin Inf", [inf](std::string& b) { editHeader(b, [inf](pv::PvbHeader& h) { h.origin[1] = inf; }); },
         "bounding box is not finite"},
        {"radius NaN", [nan](std::string& b) { editHeader(b, [nan](pv::PvbHeader& h) { h.radius = nan; }); }, "mask radius nan"},
        {"radius huge", [](std::string& b) { editHeader(b, [](pv::PvbHeader& h) { h.radius = 1e12; }); }, "mask radius 1e+12"},
        {"wander", [](std::string& b) { editHeader(b, [](pv::PvbHeader& h) { h.wander *= 0.5; }); }, "halo was sized for a wander"},
        {"fScale 0", [](std::string& b) { editHeader(b, [](pv::PvbHeader& h) { h.fScale = 0; }); }, "residual scale 0"},
        {"contextMax Inf", [inf](std::string& b) { editHeader(b, [inf](pv::PvbHeader& h) { h.contextMax = inf; }); },
         "context maximum inf"},
        {"w kind", [](std::string& b) { editHeader(b, [](pv::PvbHeader& h) { h.wKind = 9; }); }, "w kind 9"},
        {"raw brick bytes", [](std::string& b) { editHeader(b, [](pv::PvbHeader& h) { h.rawBrickBytes *= 2; }); },
         "decoded size does not match"},
        {"brick inside the mask", [](std::string& b) {
             const std::size_t at = std::size_t(header(b).tableOffset);
             pv::BrickEntry e = get<pv::BrickEntry>(b, at);
             e.offset = header(b).maskOffset;
             put(b, at, e);
         }, "a brick's offset or size is out of range"},
        {"empty brick", [](std::string& b) {
             const std::size_t at = std::size_t(header(b).tableOffset);
             pv::BrickEntry e = get<pv::BrickEntry>(b, at);
             e.size = 0;
             put(b, at, e);
         }, "a brick's offset or size is out of range"},
        {"NaN brick", [nan](std::string& b) {
             // A well-formed zstd frame of NaNs in place of brick 0 (it compresses to far less than the original).
             pv::Brick bad;
             std::fill(bad.data.begin(), bad.data.end(), float(nan));
             const std::string frame = pv::encodeBrick(bad);
             const std::size_t at = std::size_t(header(b).tableOffset);
             pv::BrickEntry e = get<pv::BrickEntry>(b, at);
             REQUIRE(frame.size() <= e.size);
             b.replace(std::size_t(e.offset), frame.size(), frame);
             e.size = std::uint32_t(frame.size());
             put(b, at, e);
         }, "holds NaN or Inf", true},
    };
}

// The crafted container, written with every checksum recomputed.
inline std::string craftFile(const Scratch& s, const std::string& base, const Craft& c) {
    std::string b = base;
    c.mutate(b);
    pvcraft::fixChecksums(b);
    const std::string path = s / "crafted.pvb";
    std::ofstream(path, std::ios::binary).write(b.data(), std::streamsize(b.size()));
    return path;
}

}  // namespace pvcraft
