// Validation of a container's NanoVDB Mask grid before anything walks it: the CRC catches accidents, not intent.
#pragma once
#include <cstdint>
#include <string>

#include "core/grid.h"

namespace pv {

// What a valid grid holds: its leaf count and its active voxels (mask-active cells).
struct MaskFacts {
    std::uint64_t leaves = 0;
    std::uint64_t activeVoxels = 0;
};

// Checks, with every read bounds-checked, that the `size` bytes at `grid` (32-byte aligned) are one NanoVDB Mask
// grid of this NanoVDB major version, exactly `size` bytes long, whose tree is laid out as NanoVDB writes it (grid,
// tree, root, upper, lower and leaf nodes in order, each child reached exactly once from a parent, at a node
// boundary of the next level's array), whose node origins agree with the path that reaches them, whose leaves and
// active voxels lie inside the lattice's cells, and whose index-to-world map is the lattice's. Only then does
// NanoVDB's own GridValidator (checksum included) run, since it trusts the offsets it follows. Throws
// pv::Error("'<path>' is corrupt: its mask grid ...").
MaskFacts checkMaskGrid(const std::uint8_t* grid, std::uint64_t size, const Lattice& lattice, const std::string& path);

}  // namespace pv
