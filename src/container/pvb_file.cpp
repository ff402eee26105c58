// .pvb container I/O: the writer streams bricks then appends the index; the reader validates every section.
#include "container/pvb_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zstd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "container/halo.h"
#include "container/mask_check.h"
#include "core/error.h"
#include "core/files.h"
#include "core/printable.h"

namespace pv {

namespace {

void preadAll(int fd, void* dst, std::size_t size, std::uint64_t offset, const std::string& path, const char* what) {
    auto* p = static_cast<char*>(dst);
    while (size > 0) {
        ssize_t n = ::pread(fd, p, size, off_t(offset));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw Error("cannot read '" + path + "': " + std::strerror(errno));
        if (n == 0) throw Error("'" + path + "' is truncated: its " + what + " is cut off");
        p += n;
        size -= std::size_t(n);
        offset += std::uint64_t(n);
    }
}

std::uint32_t headerChecksum(const PvbHeader& h) { return checksum(&h, offsetof(PvbHeader, headerCrc)); }

// The header fields a PvbInfo carries, named once: `copy(headerField, infoField)` for each; the writer copies them
// into the header, the reader out of it.
template <class Header, class Info, class Copy>
void eachInfoField(Header& h, Info& info, Copy copy) {
    for (int a = 0; a < 3; ++a) {
        copy(h.dims[a], info.lattice.dims[a]);
        copy(h.origin[a], info.lattice.origin[a]);
        copy(h.spacing[a], info.lattice.spacing[a]);
    }
    copy(h.wKind, info.wKind);
    copy(h.radius, info.radius);
    copy(h.wander, info.wander);
    copy(h.fScale, info.fScale);
    copy(h.contextMax, info.contextMax);
    copy(h.vScale, info.vScale);
    copy(h.minStrength, info.minStrength);
    copy(h.vUnit, info.vUnit);
    copy(h.wUnit, info.wUnit);
    copy(h.contextHigh, info.contextHigh);
    copy(h.contextFill, info.contextFill);
}

}  // namespace

// ---------------------------------------------------------------- writer

PvbWriter::PvbWriter(const std::string& path, std::size_t leafCount)
    : file_(path), table_(leafCount), written_(leafCount, false), offset_(sizeof(PvbHeader)) {
    // The header goes in last, over a placeholder, and the container is read back: neither works on a pipe.
    if (file_.direct()) throw Error("cannot write '" + path + "': a .pvb container must be a regular file");
    PvbHeader placeholder{};
    file_.write(&placeholder, sizeof placeholder);
}

void PvbWriter::writeBrick(std::size_t leaf, const std::string& frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (leaf >= table_.size() || written_[leaf]) throw Error("brick " + std::to_string(leaf) + " written twice or out of range");
    table_[leaf] = BrickEntry{offset_, std::uint32_t(frame.size()), checksum(frame.data(), frame.size())};
    written_[leaf] = true;
    file_.write(frame.data(), frame.size());
    offset_ += frame.size();
}

void PvbWriter::finish(const PvbInfo& info, const std::vector<std::uint8_t>& maskBuffer, std::uint64_t activeVoxels) {
    for (std::size_t i = 0; i < written_.size(); ++i)
        if (!written_[i]) throw Error("internal: brick " + std::to_string(i) + " was never written");
    PvbHeader h{};
    std::memcpy(h.magic, kPvbMagic, sizeof h.magic);
    h.version = kPvbVersion;
    h.headerBytes = sizeof(PvbHeader);
    eachInfoField(h, info, [](auto& to, const auto& from) { to = from; });
    h.activeVoxels = activeVoxels;
    h.rawBrickBytes = std::uint64_t(table_.size()) * kBrickFloats * sizeof(float);
    h.maskOffset = offset_;
    h.maskSize = maskBuffer.size();
    h.maskCrc = checksum(maskBuffer.data(), maskBuffer.size());
    file_.write(maskBuffer.data(), maskBuffer.size());
    h.tableOffset = h.maskOffset + h.maskSize;
    h.leafCount = table_.size();
    h.tableCrc = checksum(table_.data(), table_.size() * sizeof(BrickEntry));
    file_.write(table_.data(), table_.size() * sizeof(BrickEntry));
    h.provOffset = h.tableOffset + table_.size() * sizeof(BrickEntry);
    h.provSize = info.provenance.size();
    h.provCrc = checksum(info.provenance.data(), info.provenance.size());
    file_.write(info.provenance.data(), info.provenance.size());
    h.headerCrc = headerChecksum(h);
    // The real header goes over the placeholder last, so an interrupted write never looks complete.
    if (std::fflush(file_.file()) != 0 || std::fseek(file_.file(), 0, SEEK_SET) != 0)
        throw Error("cannot write '" + file_.path() + "': " + std::strerror(errno));
    file_.write(&h, sizeof h);
    file_.commit();
}

// ---------------------------------------------------------------- reader

bool isPvbFile(const std::string& path) {
    // Only a regular file can be a container; anything else (a FIFO would block) is left to the readers to refuse.
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return false;
    char magic[8] = {0};
    bool ok = ::pread(fd, magic, sizeof magic, 0) == ssize_t(sizeof magic) && std::memcmp(magic, kPvbMagic, 8) == 0;
    ::close(fd);
    return ok;
}

namespace {

// The header's geometry and scales: finite, positive where they must be, and representable as the floats the
// kernel computes in. Returns what is wrong, or an empty string.
std::string headerProblem(const PvbHeader& h, const Lattice& L) {
    double nodes = 1;
    for (int a = 0; a < 3; ++a) {
        if (h.dims[a] < 2) return "its dims must be at least 2 per axis";
        nodes *= double(h.dims[a]);
        if (!(std::isfinite(h.spacing[a]) && h.spacing[a] >= 1e-30 && h.spacing[a] <= 1e30))
            return "its spacing " + formatted("%g", h.spacing[a]) + " is not a positive float";
        if (!(std::abs(h.origin[a]) <= 1e30 && std::abs(L.upper()[a]) <= 1e30)) return "its bounding box is not finite";
    }
    if (nodes > double(std::uint64_t(1) << 48)) return "its dims describe more than 2^48 nodes";
    double diagonal = 0;
    for (int a = 0; a < 3; ++a) diagonal += std::pow((h.dims[a] - 1) * h.spacing[a], 2);
    diagonal = std::sqrt(diagonal);
    if (!(std::isfinite(h.radius) && h.radius > 0 && h.radius <= diagonal))
        return "its mask radius " + formatted("%g", h.radius) + " is not between 0 and the domain's diagonal " + formatted("%g", diagonal);
    const double wander = newtonWander(h.radius, L);
    if (!(std::abs(h.wander - wander) <= 1e-9 * wander))
        return "its halo was sized for a wander of " + formatted("%g", h.wander) + ", not the " + formatted("%g", wander) + " its radius implies";
    if (!(std::isfinite(h.fScale) && h.fScale > 0 && h.fScale < 1e30)) return "its residual scale " + formatted("%g", h.fScale) + " is not positive";
    if (!(std::isfinite(h.contextMax) && h.contextMax > 0 && h.contextMax < 1e30))
        return "its context maximum " + formatted("%g", h.contextMax) + " is not positive";
    if (h.wKind < 0 || h.wKind > 3) return "its w kind " + std::to_string(h.wKind) + " is unknown";
    for (const double u : {h.vUnit, h.wUnit}) {
        int e = 0;
        if (!(std::isfinite(u) && u > 0 && std::frexp(u, &e) == 0.5))
            return std::string(u == h.vUnit ? "its v unit " : "its w unit ") + formatted("%g", u) + " is not a power of two";
    }
    return "";
}

}  // namespace

PvbFile::PvbFile(const std::string& path) : path_(path), fd_(path) {
    const std::string corrupt = "'" + path + "' is corrupt: ";
    struct stat st {};
    if (::fstat(fd_.get(), &st) != 0) throw Error("cannot stat '" + path + "': " + std::strerror(errno));
    fileSize_ = std::uint64_t(st.st_size);
    if (fileSize_ < sizeof(PvbHeader)) throw Error("'" + path + "' is too short to be a .pvb container");
    preadAll(fd_.get(), &header_, sizeof header_, 0, path, "header");
    const PvbHeader& h = header_;
    if (std::memcmp(h.magic, kPvbMagic, 8) != 0) throw Error("'" + path + "' is not a .pvb container (bad magic)");
    if (h.version != kPvbVersion || h.headerBytes != sizeof(PvbHeader))
        throw Error("'" + path + "' is a .pvb container of version " + std::to_string(h.version) + "; this pvcast reads version " +
                    std::to_string(kPvbVersion) + (h.version < kPvbVersion ? " (convert its input again)" : ""));
    if (h.headerCrc != headerChecksum(h)) throw Error(corrupt + "header checksum mismatch");
    // Sections must lie inside the file, in the writer's order, before anything is allocated from their sizes.
    auto inside = [&](std::uint64_t off, std::uint64_t size) { return off <= fileSize_ && size <= fileSize_ - off; };
    if (!inside(h.maskOffset, h.maskSize) || h.leafCount > fileSize_ / sizeof(BrickEntry) ||
        !inside(h.tableOffset, h.leafCount * sizeof(BrickEntry)) || !inside(h.provOffset, h.provSize))
        throw Error("'" + path + "' is truncated or corrupt: a section lies past the end of the file");
    if (h.maskOffset < sizeof(PvbHeader) || h.tableOffset < h.maskOffset + h.maskSize ||
        h.provOffset < h.tableOffset + h.leafCount * sizeof(BrickEntry))
        throw Error(corrupt + "its sections overlap");
    eachInfoField(h, info_, [](const auto& from, auto& to) { to = from; });
    const std::string bad = headerProblem(h, info_.lattice);
    if (!bad.empty()) throw Error(corrupt + bad);

    nanovdb::HostBuffer buf = nanovdb::HostBuffer::create(h.maskSize);
    preadAll(fd_.get(), buf.data(), h.maskSize, h.maskOffset, path, "mask grid");
    if (checksum(buf.data(), h.maskSize) != h.maskCrc) throw Error(corrupt + "mask grid checksum mismatch");
    const MaskFacts facts = checkMaskGrid(buf.data(), h.maskSize, info_.lattice, path);
    handle_ = nanovdb::GridHandle<nanovdb::HostBuffer>(std::move(buf));
    mask_ = handle_.grid<nanovdb::ValueMask>();
    if (!mask_) throw Error(corrupt + "its mask is not a NanoVDB Mask grid");
    if (facts.leaves != h.leafCount) throw Error(corrupt + "the brick table does not match the mask's leaves");
    if (facts.activeVoxels != h.activeVoxels)
        throw Error(corrupt + "the header counts " + std::to_string(h.activeVoxels) + " active cells but the mask holds " +
                    std::to_string(facts.activeVoxels));
    if (h.rawBrickBytes != h.leafCount * std::uint64_t(kBrickFloats) * sizeof(float))
        throw Error(corrupt + "its decoded size does not match its leaf count");

    table_.resize(h.leafCount);
    preadAll(fd_.get(), table_.data(), table_.size() * sizeof(BrickEntry), h.tableOffset, path, "brick table");
    if (checksum(table_.data(), table_.size() * sizeof(BrickEntry)) != h.tableCrc)
        throw Error(corrupt + "brick table checksum mismatch");
    // A brick is one zstd frame of at most compressBound(one brick) bytes, between the header and the mask.
    const std::uint64_t maxFrame = ZSTD_COMPRESSBOUND(std::uint64_t(kBrickFloats) * sizeof(float));
    for (const BrickEntry& e : table_) {
        if (!inside(e.offset, e.size)) throw Error("'" + path + "' is truncated: a brick lies past the end of the file");
        if (e.size == 0 || e.size > maxFrame || e.offset < sizeof(PvbHeader) || e.offset + e.size > h.maskOffset)
            throw Error(corrupt + "a brick's offset or size is out of range");
    }
    info_.provenance.resize(h.provSize);
    preadAll(fd_.get(), &info_.provenance[0], h.provSize, h.provOffset, path, "provenance");
    if (checksum(info_.provenance.data(), info_.provenance.size()) != h.provCrc)
        throw Error(corrupt + "provenance checksum mismatch");
}

PvbFile::~PvbFile() = default;

std::uint64_t PvbFile::compressedBytes() const {
    std::uint64_t n = 0;
    for (const BrickEntry& e : table_) n += e.size;
    return n;
}

void PvbFile::readBrick(std::size_t leaf, Brick& out) const {
    if (leaf >= table_.size()) throw Error("brick " + std::to_string(leaf) + " does not exist in '" + path_ + "'");
    {
        std::lock_guard<std::mutex> lock(aheadMutex_);
        auto it = ahead_.find(leaf);
        if (it != ahead_.end()) {
            out = std::move(it->second);
            ahead_.erase(it);
            return;
        }
    }
    const BrickEntry& e = table_[leaf];
    thread_local std::vector<char> frame;
    frame.resize(e.size);
    preadAll(fd_.get(), frame.data(), e.size, e.offset, path_, "brick");
    if (checksum(frame.data(), e.size) != e.crc)
        throw Error("'" + path_ + "' is corrupt: checksum mismatch in brick " + std::to_string(leaf));
    try {
        decodeBrick(frame.data(), e.size, out);
    } catch (const Error& err) {
        throw Error("'" + path_ + "' is corrupt: brick " + std::to_string(leaf) + ": " + err.what());
    }
    bricksRead_.fetch_add(1, std::memory_order_relaxed);
}

void PvbFile::prefetch(const std::vector<std::size_t>& leaves, std::uint64_t maxBytes, const std::atomic<bool>* stop) const {
    const std::uint64_t brickBytes = std::uint64_t(kBrickFloats) * sizeof(float);
    for (std::size_t leaf : leaves) {
        if (stop && stop->load(std::memory_order_relaxed)) return;
        {
            std::lock_guard<std::mutex> lock(aheadMutex_);
            if ((ahead_.size() + 1) * brickBytes > maxBytes) return;
            if (ahead_.count(leaf)) continue;
        }
        Brick b;
        readBrick(leaf, b);
        std::lock_guard<std::mutex> lock(aheadMutex_);
        ahead_.emplace(leaf, std::move(b));
    }
}

std::size_t PvbFile::prefetchedBricks() const {
    std::lock_guard<std::mutex> lock(aheadMutex_);
    return ahead_.size();
}

}  // namespace pv
