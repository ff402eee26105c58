// Crafted .pvb containers: a real container's bytes with fields changed at named places, and every checksum
// recomputed afterwards (bricks, mask, table, provenance, NanoVDB's own, header), the way an attacker would.
// Shared by the hostile-container tests and the .pvb fuzzer's checksum-fixing mutator; header-only, no binaries.
#pragma once
#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridChecksum.h>

#include <cstddef>
#include <cstring>
#include <string>

#include "container/brick_codec.h"
#include "container/pvb_format.h"

namespace pvcraft {

using RootData = nanovdb::NanoRoot<nanovdb::ValueMask>::DataType;
using UpperData = nanovdb::NanoUpper<nanovdb::ValueMask>::DataType;
using LowerData = nanovdb::NanoLower<nanovdb::ValueMask>::DataType;
using LeafData = nanovdb::NanoLeaf<nanovdb::ValueMask>::DataType;
using TreeData = nanovdb::NanoTree<nanovdb::ValueMask>::DataType;
constexpr std::size_t kGridBytes = sizeof(nanovdb::GridData);

template <class T>
T get(const std::string& b, std::size_t at) {
    T v{};
    if (at <= b.size() && sizeof(T) <= b.size() - at) std::memcpy(&v, b.data() + at, sizeof(T));
    return v;
}

template <class T>
void put(std::string& b, std::size_t at, const T& v) {
    if (at <= b.size() && sizeof(T) <= b.size() - at) std::memcpy(&b[at], &v, sizeof(T));
}

inline bool inside(const std::string& b, std::uint64_t off, std::uint64_t size) {
    return off <= b.size() && size <= b.size() - off;
}

// Recomputes every checksum whose range lies inside the bytes; safe on any input (the fuzzer's mutations).
inline void fixChecksums(std::string& b) {
    if (b.size() < sizeof(pv::PvbHeader)) return;
    pv::PvbHeader h = get<pv::PvbHeader>(b, 0);
    // NanoVDB's partial checksum: CRC-32 of the grid, tree and root (tiles included) from byte 16 on.
    if (inside(b, h.maskOffset, h.maskSize) && h.maskSize >= kGridBytes + sizeof(TreeData) + sizeof(RootData)) {
        const std::size_t g = std::size_t(h.maskOffset);
        const std::uint64_t tiles = get<std::uint32_t>(b, g + kGridBytes + sizeof(TreeData) + offsetof(RootData, mTableSize));
        const std::uint64_t end = kGridBytes + sizeof(TreeData) + sizeof(RootData) + tiles * sizeof(RootData::Tile);
        if (end <= h.maskSize) {
            const std::uint64_t crc = nanovdb::crc32(b.data() + g + 16, std::size_t(end - 16));
            put<std::uint64_t>(b, g + offsetof(nanovdb::GridData, mChecksum), crc | (std::uint64_t(0xffffffffu) << 32));
        }
    }
    if (inside(b, h.maskOffset, h.maskSize)) h.maskCrc = pv::checksum(b.data() + h.maskOffset, std::size_t(h.maskSize));
    if (h.leafCount < b.size() / sizeof(pv::BrickEntry) && inside(b, h.tableOffset, h.leafCount * sizeof(pv::BrickEntry))) {
        for (std::uint64_t i = 0; i < h.leafCount; ++i) {
            const std::size_t at = std::size_t(h.tableOffset + i * sizeof(pv::BrickEntry));
            pv::BrickEntry e = get<pv::BrickEntry>(b, at);
            if (inside(b, e.offset, e.size)) e.crc = pv::checksum(b.data() + e.offset, e.size);
            put(b, at, e);
        }
        h.tableCrc = pv::checksum(b.data() + h.tableOffset, std::size_t(h.leafCount * sizeof(pv::BrickEntry)));
    }
    if (inside(b, h.provOffset, h.provSize)) h.provCrc = pv::checksum(b.data() + h.provOffset, std::size_t(h.provSize));
    h.headerCrc = pv::checksum(&h, offsetof(pv::PvbHeader, headerCrc));
    put(b, 0, h);
}

// Where the parts of a container's mask grid are, for a container as the converter writes it.
struct Layout {
    std::size_t grid, tree, root, tiles, upper, lower, leaf;
    explicit Layout(const std::string& b) {
        const pv::PvbHeader h = get<pv::PvbHeader>(b, 0);
        grid = std::size_t(h.maskOffset);
        tree = grid + kGridBytes;
        root = tree + sizeof(TreeData);
        tiles = root + sizeof(RootData);
        const TreeData t = get<TreeData>(b, tree);
        leaf = tree + std::size_t(t.mNodeOffset[0]);
        lower = tree + std::size_t(t.mNodeOffset[1]);
        upper = tree + std::size_t(t.mNodeOffset[2]);
    }
    // The byte offset of the child pointer of the first child bit of an internal node at `node` (read bytewise:
    // the grid sits at any offset of the file, so its words are not aligned in the string).
    template <class NodeData>
    static std::size_t firstChildSlot(const std::string& b, std::size_t node) {
        const std::size_t mask = node + offsetof(NodeData, mChildMask);
        for (std::size_t w = 0; w * 64 < sizeof(NodeData::mChildMask) * 8; ++w)
            if (const std::uint64_t word = get<std::uint64_t>(b, mask + 8 * w))
                for (int bit = 0; bit < 64; ++bit)
                    if ((word >> bit) & 1) return node + offsetof(NodeData, mTable) + (64 * w + std::size_t(bit)) * 8;
        return 0;
    }
};

}  // namespace pvcraft
