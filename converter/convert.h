// The streaming converter: any input -> derived w, PV mask, NanoVDB topology and zstd bricks in a .pvb.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "converter/volume_reader.h"
#include "core/fields.h"

namespace pv {

using ReaderFactory = std::function<std::unique_ptr<VolumeReader>()>;

struct ConvertOptions {
    WChoice w;
    ReaderFactory openW;          // for w = file: the second field; for w = Da: dv/dt (both on v's lattice)
    double radius = 0;            // mask dilation, world units; 0 picks one voxel (the largest spacing)
    double minStrength = kDefaultMinStrength;  // the strength criterion cells must pass to be active (0: none)
    bool nanToZero = false;       // otherwise NaN/Inf refuse the input
    bool nanAsSolid = false;      // NaN/Inf mark nodes that are no fluid (README, "Solids")
    int zstdLevel = 3;
    bool progress = false;
    std::string provenance;       // extra "key: value" lines (input name, ...)
    // convertSeries: step k made of another pair than its snapshot and w (input/pair_source.h: the objective
    // observer's, Liutex's), setting v's reader, w and openW; stepPairName is the w the index and the steps' source
    // keys record, stepPairReadsNeighbours that a step reads the snapshots about it. Null: the snapshots as they are.
    std::function<void(std::size_t k, ReaderFactory& openV, WChoice& w, ReaderFactory& openW)> stepPair;
    std::string stepPairName;
    bool stepPairReadsNeighbours = false;
};

struct ConvertStats {
    double readSeconds = 0, deriveSeconds = 0, maskSeconds = 0, compressSeconds = 0, totalSeconds = 0;
    std::uint64_t inputBytes = 0;       // float32 payload of v (and w) read
    std::uint64_t nonFinite = 0;        // values replaced under nanToZero
    std::uint64_t solidNodes = 0;       // nodes that are no fluid (a solid, a --mask-array, NaN under nanAsSolid)
    std::uint64_t solidCells = 0;       // cells touching one: never active
    std::uint64_t droppedCells = 0;     // candidate cells of weak lines the strength hysteresis dropped
    std::uint64_t leaves = 0, activeLeaves = 0, totalLeaves = 0, activeCells = 0;
    std::uint64_t compressedBytes = 0, rawBytes = 0;
    double activeFraction = 0;
};

// Reads the input twice (mask, then bricks), one leaf row of z-planes at a time, so memory stays bounded by a few
// windows of whole xy planes (O(nx ny)) plus a byte per leaf: the cell mask is streamed into the topology a bit per
// cell. The factory opens a fresh reader for each pass.
ConvertStats convertToPvb(const ReaderFactory& openV, const std::string& outPath, const ConvertOptions& opts);

}  // namespace pv
