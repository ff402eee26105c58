// The mask grid's structural checks: every offset, count, origin and active bit, then NanoVDB's GridValidator.
#include "container/mask_check.h"

#include <iostream>  // GridValidator.h uses std::cerr without including it

#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridValidator.h>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <vector>

#include "core/error.h"

namespace pv {

namespace {

using Grid = nanovdb::NanoGrid<nanovdb::ValueMask>;
using TreeData = nanovdb::NanoTree<nanovdb::ValueMask>::DataType;
using RootData = nanovdb::NanoRoot<nanovdb::ValueMask>::DataType;
using Tile = RootData::Tile;
using UpperData = nanovdb::NanoUpper<nanovdb::ValueMask>::DataType;
using LowerData = nanovdb::NanoLower<nanovdb::ValueMask>::DataType;
using LeafData = nanovdb::NanoLeaf<nanovdb::ValueMask>::DataType;

const char* article(const char* name) { return name[0] == 'u' ? "has an " : "has a "; }

constexpr std::uint64_t kGridBytes = sizeof(nanovdb::GridData);
constexpr std::uint64_t kTreeBytes = sizeof(TreeData);

// Active bounds as NanoVDB's GridStats computes them (inclusive; empty until something is added).
struct Bounds {
    nanovdb::Coord lo = nanovdb::Coord::max(), hi = nanovdb::Coord::min();
    bool empty() const { return lo[0] > hi[0]; }
    void add(const nanovdb::Coord& a, const nanovdb::Coord& b) {
        lo.minComponent(a);
        hi.maxComponent(b);
    }
    void add(const Bounds& o) {
        if (!o.empty()) add(o.lo, o.hi);
    }
    // GridStats stores a default (empty) box for a node without active values, so any empty box matches empty.
    bool matches(const nanovdb::CoordBBox& stored) const {
        if (empty()) return stored.empty();
        return stored.min() == lo && stored.max() == hi;
    }
};

// A node array: the byte range [begin, begin + count * stride) of the buffer.
struct Level {
    std::uint64_t begin = 0, count = 0, stride = 0;
    std::uint64_t end() const { return begin + count * stride; }
    // Index of the node at `addr`, or -1 when addr is not a node boundary inside the array.
    // Offsets are signed and relative to a node; unsigned arithmetic wraps a wild one out of range instead of into UB.
    std::int64_t indexOf(std::uint64_t from, std::int64_t offset) const {
        const std::uint64_t addr = from + std::uint64_t(offset);
        if (addr < begin || count == 0) return -1;
        const std::uint64_t rel = addr - begin;
        if (rel % stride != 0 || rel / stride >= count) return -1;
        return std::int64_t(rel / stride);
    }
};

class Checker {
public:
    Checker(const std::uint8_t* p, std::uint64_t size, const Lattice& L, const std::string& path)
        : p_(p), size_(size), L_(L), path_(path) {
        for (int a = 0; a < 3; ++a) cells_[a] = L.dims[a] - 1;
    }
    MaskFacts run();

private:
    [[noreturn]] void fail(const std::string& what) const {
        throw Error("'" + path_ + "' is corrupt: its mask grid " + what);
    }
    template <class T>
    const T& at(std::uint64_t offset) const { return *reinterpret_cast<const T*>(p_ + offset); }
    void checkGridHeader();
    void checkLayout();
    void checkRoot();
    template <class NodeData, int Log2Dim, int ChildTotal>
    void checkInternal(const Level& level, const Level& children, const std::vector<nanovdb::Coord>& origins,
                       std::vector<nanovdb::Coord>& childOrigins, std::vector<std::uint64_t>& childParents,
                       std::vector<Bounds>& bounds, const char* name, const char* childName);
    void checkLeaves();
    template <class NodeData, int Total>
    void checkBounds(const Level& level, const std::vector<nanovdb::Coord>& origins, const std::vector<Bounds>& bounds,
                     const std::vector<std::uint64_t>& parents, std::vector<Bounds>& parentBounds, const char* name);
    void checkRootBounds();

    const std::uint8_t* p_;
    std::uint64_t size_;
    const Lattice& L_;
    std::string path_;
    int cells_[3];
    Level upper_, lower_, leaf_;
    std::uint64_t rootAt_ = 0;
    std::vector<nanovdb::Coord> upperOrigin_, lowerOrigin_, leafOrigin_;  // as the paths from the root imply
    std::vector<std::uint64_t> lowerParent_, leafParent_;                // the node of the level above
    std::vector<Bounds> upperBounds_, lowerBounds_, leafBounds_;         // active bounds, recomputed
    MaskFacts facts_;
};

void Checker::checkGridHeader() {
    if (reinterpret_cast<std::uintptr_t>(p_) % NANOVDB_DATA_ALIGNMENT != 0) fail("is not 32-byte aligned in memory");
    if (size_ < kGridBytes + kTreeBytes + sizeof(RootData) || size_ % NANOVDB_DATA_ALIGNMENT != 0)
        fail("section has " + std::to_string(size_) + " bytes, not a NanoVDB grid's size");
    const auto& g = at<nanovdb::GridData>(0);
    if (g.mMagic != NANOVDB_MAGIC_NUMBER) fail("lacks the NanoVDB magic number");
    if (g.mVersion.getMajor() != NANOVDB_MAJOR_VERSION_NUMBER)
        fail("is NanoVDB version " + std::to_string(g.mVersion.getMajor()) + ", not " +
             std::to_string(NANOVDB_MAJOR_VERSION_NUMBER));
    if (g.mGridType != nanovdb::GridType::Mask) fail("is not a Mask grid");
    if (g.mGridClass >= nanovdb::GridClass::End) fail("has an unknown grid class");
    if (g.mGridIndex != 0 || g.mGridCount != 1)
        fail("claims to be grid " + std::to_string(g.mGridIndex) + " of " + std::to_string(g.mGridCount) + ", not the only one");
    if (g.mGridSize != size_)
        fail("claims " + std::to_string(g.mGridSize) + " bytes but its section holds " + std::to_string(size_));
    if (g.mBlindMetadataCount != 0) fail("carries blind data, which a container's mask never has");
    // The index-to-world map must be the lattice's: index (i, j, k) is the cell whose lowest node is (i, j, k).
    for (int a = 0; a < 3; ++a) {
        const double h = L_.spacing[a], scale = g.mMap.mMatD[4 * a], shift = g.mMap.mVecD[a];
        const double tol = 1e-9 * (std::abs(L_.origin[a]) + h * L_.dims[a]);
        if (!(std::abs(scale - h) <= 1e-9 * h) || !(std::abs(shift - L_.origin[a]) <= tol))
            fail("maps index space onto a different lattice than the header's (axis " + std::to_string(a) + ")");
        for (int b = 0; b < 3; ++b)
            if (b != a && g.mMap.mMatD[3 * a + b] != 0) fail("has a rotated or sheared map");
    }
}

void Checker::checkLayout() {
    const auto& t = at<TreeData>(kGridBytes);
    // NanoVDB lays a grid out as grid | tree | root | tiles | upper nodes | lower nodes | leaves.
    if (t.mNodeOffset[3] != kTreeBytes) fail("does not have its root right after its tree");
    rootAt_ = kGridBytes + kTreeBytes;
    const std::uint64_t maxTiles = (size_ - rootAt_ - sizeof(RootData)) / sizeof(Tile);
    const std::uint32_t tiles = at<RootData>(rootAt_).mTableSize;
    if (tiles > maxTiles) fail("root claims " + std::to_string(tiles) + " tiles, more than its section holds");
    std::uint64_t next = rootAt_ + sizeof(RootData) + std::uint64_t(tiles) * sizeof(Tile);
    Level* levels[3] = {&leaf_, &lower_, &upper_};
    const std::uint64_t strides[3] = {sizeof(LeafData), sizeof(LowerData), sizeof(UpperData)};
    static const char* const names[3] = {"leaf", "lower", "upper"};
    for (int l = 2; l >= 0; --l) {
        Level& v = *levels[l];
        v.stride = strides[l];
        v.count = t.mNodeCount[l];
        v.begin = kGridBytes + t.mNodeOffset[l];
        if (v.count == 0) {
            v.begin = next;
            continue;
        }
        if (t.mNodeOffset[l] > size_ || v.begin < next || v.count > (size_ - std::min(size_, v.begin)) / v.stride)
            fail("places its " + std::to_string(v.count) + " " + names[l] + " nodes outside their part of the section");
        next = v.end();
    }
    if (upper_.count == 0 && (lower_.count || leaf_.count)) fail("has nodes that no root tile can reach");
    facts_.leaves = leaf_.count;
}

void Checker::checkRoot() {
    const auto& root = at<RootData>(rootAt_);
    std::vector<std::uint64_t> keys;
    std::vector<char> used(upper_.count, 0);
    upperOrigin_.resize(upper_.count);
    const Tile* tiles = reinterpret_cast<const Tile*>(p_ + rootAt_ + sizeof(RootData));
    for (std::uint32_t i = 0; i < root.mTableSize; ++i) {
        const Tile& t = tiles[i];
        if (!t.isChild()) continue;  // a constant tile: the lookups report it empty, which it is for a converter
        const std::int64_t u = upper_.indexOf(rootAt_, t.child);
        if (u < 0) fail("root tile " + std::to_string(i) + " points outside the upper nodes");
        if (used[std::size_t(u)]++) fail("reaches upper node " + std::to_string(u) + " twice");
        const nanovdb::Coord o = t.origin();
        for (int a = 0; a < 3; ++a)
            if (o[a] < 0 || o[a] >= cells_[a]) fail("has a root tile outside the lattice's cells");
        upperOrigin_[std::size_t(u)] = o;
        keys.push_back(t.key);
    }
    std::sort(keys.begin(), keys.end());
    if (std::adjacent_find(keys.begin(), keys.end()) != keys.end()) fail("has two root tiles with the same key");
    if (keys.size() != upper_.count) fail("has upper nodes that no root tile reaches");
}

// Upper (Log2Dim 5) and lower (4) nodes alike: every child bit points at a node of the next level that nothing
// else points at, whose origin the path gives; `bounds` starts as the cubes of the node's active tiles.
template <class NodeData, int Log2Dim, int ChildTotal>
void Checker::checkInternal(const Level& level, const Level& children, const std::vector<nanovdb::Coord>& origins,
                            std::vector<nanovdb::Coord>& childOrigins, std::vector<std::uint64_t>& childParents,
                            std::vector<Bounds>& bounds, const char* name, const char* childName) {
    constexpr std::uint32_t kChildren = 1u << (3 * Log2Dim);
    std::vector<char> used(children.count, 0);
    childOrigins.resize(children.count);
    childParents.resize(children.count);
    bounds.assign(level.count, Bounds{});
    std::uint64_t reached = 0;
    for (std::uint64_t n = 0; n < level.count; ++n) {
        const std::uint64_t addr = level.begin + n * level.stride;
        const auto& node = at<NodeData>(addr);
        const nanovdb::Coord o = origins[std::size_t(n)];
        auto childOrigin = [&](std::uint32_t c) {
            const std::uint32_t m = c & ((1u << 2 * Log2Dim) - 1);
            return o + nanovdb::Coord(int(c >> 2 * Log2Dim) << ChildTotal, int(m >> Log2Dim) << ChildTotal,
                                      int(m & ((1u << Log2Dim) - 1)) << ChildTotal);
        };
        for (auto it = node.mValueMask.beginOn(); it; ++it) {
            if (*it >= kChildren) fail(std::string("has a corrupt ") + name + " value mask");
            const nanovdb::Coord t = childOrigin(*it);
            bounds[std::size_t(n)].add(t, t + nanovdb::Coord((1 << ChildTotal) - 1));
        }
        for (auto it = node.mChildMask.beginOn(); it; ++it) {
            const std::uint32_t c = *it;
            if (c >= kChildren) fail(std::string("has a corrupt ") + name + " child mask");
            const std::int64_t k = children.indexOf(addr, node.mTable[c].child);
            if (k < 0) fail(std::string(article(name)) + name + " node pointing outside the " + childName + " nodes");
            if (used[std::size_t(k)]++) fail(std::string("reaches ") + childName + " node " + std::to_string(k) + " twice");
            childOrigins[std::size_t(k)] = childOrigin(c);
            childParents[std::size_t(k)] = n;
            ++reached;
        }
    }
    if (reached != children.count) fail(std::string("has ") + childName + " nodes that no " + name + " node reaches");
}

// An internal node stores its origin only as the minimum of its active bounds, which NanoVDB leaves empty for a
// node without active cells (one holding only halo leaves): such a node is checked by its empty bounds, every other
// by its origin and by bounds equal to what its children and tiles hold. Passes the bounds up to the parents.
template <class NodeData, int Total>
void Checker::checkBounds(const Level& level, const std::vector<nanovdb::Coord>& origins, const std::vector<Bounds>& bounds,
                          const std::vector<std::uint64_t>& parents, std::vector<Bounds>& parentBounds, const char* name) {
    constexpr int kMask = (1 << Total) - 1;
    for (std::uint64_t n = 0; n < level.count; ++n) {
        const auto& node = at<NodeData>(level.begin + n * level.stride);
        const Bounds& b = bounds[std::size_t(n)];
        const nanovdb::Coord o = origins[std::size_t(n)];
        if (!node.mBBox.empty() && (node.mBBox.min() & ~kMask) != o)
            fail(std::string(article(name)) + name + " node whose origin is not where its parent puts it");
        if (!b.matches(node.mBBox))
            fail(std::string(article(name)) + name + " node whose bounding box is not that of its active cells");
        if (!parents.empty()) parentBounds[std::size_t(parents[std::size_t(n)])].add(b);
    }
}

void Checker::checkLeaves() {
    leafBounds_.assign(leaf_.count, Bounds{});
    for (std::uint64_t n = 0; n < leaf_.count; ++n) {
        const auto& leaf = at<LeafData>(leaf_.begin + n * leaf_.stride);
        const nanovdb::Coord o = leafOrigin_[std::size_t(n)];
        if ((leaf.mBBoxMin & ~7) != o) fail("has a leaf whose origin is not where its parent puts it");
        for (int a = 0; a < 3; ++a)
            if (o[a] < 0 || o[a] >= cells_[a]) fail("has a leaf outside the lattice's cells");
        // Bit (x << 6) | (y << 3) | z is cell o + (x, y, z): no active cell may lie past the lattice's last cell.
        Bounds& bounds = leafBounds_[std::size_t(n)];
        for (int x = 0; x < 8; ++x) {
            const std::uint64_t word = leaf.mValueMask.template getWord<std::uint64_t>(x);
            facts_.activeVoxels += std::bitset<64>(word).count();
            if (!word) continue;
            for (int b = 0; b < 64; ++b)
                if ((word >> b) & 1) {
                    const nanovdb::Coord c = o + nanovdb::Coord(x, b >> 3, b & 7);
                    if (c[0] >= cells_[0] || c[1] >= cells_[1] || c[2] >= cells_[2])
                        fail("has active cells outside the lattice");
                    bounds.add(c, c);
                }
        }
        // A leaf with active cells stores their bounds; one without (a halo leaf) keeps its origin and no extent.
        const nanovdb::Coord extent(leaf.mBBoxDif[0], leaf.mBBoxDif[1], leaf.mBBoxDif[2]);
        const bool same = bounds.empty() ? leaf.mBBoxMin == o && extent == nanovdb::Coord(0)
                                         : leaf.mBBoxMin == bounds.lo && leaf.mBBoxMin + extent == bounds.hi;
        if (!same) fail("has a leaf whose bounding box is not that of its active cells");
        lowerBounds_[std::size_t(leafParent_[std::size_t(n)])].add(bounds);
    }
}

void Checker::checkRootBounds() {
    const auto& root = at<RootData>(rootAt_);
    Bounds all;
    for (const Bounds& b : upperBounds_) all.add(b);
    const Tile* tiles = reinterpret_cast<const Tile*>(p_ + rootAt_ + sizeof(RootData));
    for (std::uint32_t i = 0; i < root.mTableSize; ++i)
        if (!tiles[i].isChild() && tiles[i].state) all.add(tiles[i].origin(), tiles[i].origin() + nanovdb::Coord(4095));
    if (!all.matches(root.mBBox)) fail("has a root whose bounding box is not that of its active cells");
}

MaskFacts Checker::run() {
    checkGridHeader();
    checkLayout();
    checkRoot();
    std::vector<std::uint64_t> noParents;
    checkInternal<UpperData, 5, 7>(upper_, lower_, upperOrigin_, lowerOrigin_, lowerParent_, upperBounds_, "upper", "lower");
    checkInternal<LowerData, 4, 3>(lower_, leaf_, lowerOrigin_, leafOrigin_, leafParent_, lowerBounds_, "lower", "leaf");
    checkLeaves();
    checkBounds<LowerData, 7>(lower_, lowerOrigin_, lowerBounds_, lowerParent_, upperBounds_, "lower");
    checkBounds<UpperData, 12>(upper_, upperOrigin_, upperBounds_, noParents, upperBounds_, "upper");
    checkRootBounds();
    if (at<TreeData>(kGridBytes).mVoxelCount != facts_.activeVoxels)
        fail("counts " + std::to_string(at<TreeData>(kGridBytes).mVoxelCount) + " active voxels but holds " +
             std::to_string(facts_.activeVoxels));
    // Safe now: every offset NanoVDB's validator and checksum follow has been checked above.
    const std::string verdict = nanovdb::GridValidator<nanovdb::ValueMask>::check(*reinterpret_cast<const Grid*>(p_), true);
    if (!verdict.empty()) fail("fails NanoVDB's validation: " + verdict);
    return facts_;
}

}  // namespace

MaskFacts checkMaskGrid(const std::uint8_t* grid, std::uint64_t size, const Lattice& lattice, const std::string& path) {
    return Checker(grid, size, lattice, path).run();
}

}  // namespace pv
