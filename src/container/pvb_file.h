// Reading and writing .pvb containers: header checks, the resident Mask grid, and random access to bricks.
#pragma once
#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridHandle.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/atomic_file.h"
#include "core/files.h"
#include "container/brick_codec.h"
#include "core/grid.h"
#include "container/pvb_format.h"

namespace pv {

// Everything about a container except its bricks.
struct PvbInfo {
    Lattice lattice;
    int wKind = 0;  // 0 = a, 1 = b, 2 = file, 3 = Da
    double radius = 0, wander = 0, fScale = 1, contextMax = 1;
    double vScale = 1, minStrength = 0;  // rms|v| and the strength criterion the mask was built with
    double vUnit = 1, wUnit = 1;  // the stored fields are normalised: the input's v and w are the stored ones times these
    double contextHigh = 1;              // the context scalar's default top (FieldSet::contextHigh)
    double contextFill = 0;              // FieldSet::contextFill
    std::string provenance;  // "key: value" lines: input, w, radius, pvcast version, ...
};

// Streams bricks into a temporary file; finish() appends mask, table and provenance and publishes atomically.
class PvbWriter {
public:
    PvbWriter(const std::string& path, std::size_t leafCount);
    // Thread-safe: bricks may arrive in any order from several threads.
    void writeBrick(std::size_t leaf, const std::string& frame);
    void finish(const PvbInfo& info, const std::vector<std::uint8_t>& maskBuffer, std::uint64_t activeVoxels);

private:
    AtomicFile file_;
    std::vector<BrickEntry> table_;
    std::vector<bool> written_;
    std::uint64_t offset_;
    std::mutex mutex_;
};

// An open container. The Mask grid is resident; bricks are read with pread and verified on demand.
class PvbFile {
public:
    explicit PvbFile(const std::string& path);  // throws pv::Error naming what is wrong
    ~PvbFile();
    PvbFile(const PvbFile&) = delete;
    PvbFile& operator=(const PvbFile&) = delete;

    const PvbInfo& info() const { return info_; }
    const PvbHeader& header() const { return header_; }
    const nanovdb::NanoGrid<nanovdb::ValueMask>& mask() const { return *mask_; }
    std::vector<std::uint8_t> maskBytes() const {
        const auto* p = reinterpret_cast<const std::uint8_t*>(handle_.data());
        return std::vector<std::uint8_t>(p, p + handle_.size());
    }
    std::size_t leafCount() const { return table_.size(); }
    const BrickEntry& entry(std::size_t leaf) const { return table_[leaf]; }
    std::uint64_t compressedBytes() const;
    std::uint64_t fileBytes() const { return fileSize_; }

    // Reads, checks (CRC) and decodes brick `leaf`; thread-safe. A brick read ahead by prefetch() is handed out from
    // memory, once.
    void readBrick(std::size_t leaf, Brick& out) const;
    // Reads ahead: decodes `leaves` in order into memory (at most maxBytes of them) for later readBrick calls, the
    // next step of a series while the viewer shows this one. Stops early when *stop becomes true; thread-safe.
    void prefetch(const std::vector<std::size_t>& leaves, std::uint64_t maxBytes, const std::atomic<bool>* stop) const;
    std::size_t prefetchedBricks() const;
    // Bricks read so far: what tells a caller (and the frame API's tests) whether a frame re-read its data.
    std::uint64_t bricksRead() const { return bricksRead_.load(std::memory_order_relaxed); }

private:
    std::string path_;
    InputFd fd_;  // closed even when the constructor throws
    std::uint64_t fileSize_ = 0;
    PvbHeader header_{};
    PvbInfo info_;
    nanovdb::GridHandle<nanovdb::HostBuffer> handle_;
    const nanovdb::NanoGrid<nanovdb::ValueMask>* mask_ = nullptr;
    std::vector<BrickEntry> table_;
    mutable std::atomic<std::uint64_t> bricksRead_{0};
    mutable std::mutex aheadMutex_;
    mutable std::unordered_map<std::size_t, Brick> ahead_;  // prefetched bricks not yet read
};

// True when the path is a regular file that starts with the .pvb magic (never blocks on a FIFO).
bool isPvbFile(const std::string& path);

}  // namespace pv
