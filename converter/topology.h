// Builds NanoVDB grids with OpenVDB: the container's Mask topology and the standard-NanoVDB export.
// OpenVDB's headers are slow to compile, so only this unit's .cpp and vdb_reader.cpp include them.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/grid.h"

namespace pv {

struct Brick;

// Collects active cells and halo leaves, then hands out the serialized NanoVDB Mask grid.
class TopologyBuilder {
public:
    explicit TopologyBuilder(const Lattice& lattice);
    ~TopologyBuilder();
    void activate(int i, int j, int k);   // a cell where Newton may be seeded
    void touchLeaf(int i, int j, int k);  // make sure the leaf holding cell (i,j,k) exists, without activating it
    // Activates cells of the leaf at origin (i,j,k) (multiples of 8) at once: bit (y * 8 + z) of words[x] is
    // cell (i+x, j+y, k+z), OpenVDB's own leaf order, so a leaf costs 8 word ORs instead of 512 tree walks.
    void activateLeaf(int i, int j, int k, const std::uint64_t words[8]);
    // The NanoVDB Mask grid "mask" (index-to-world transform from the lattice), as its raw buffer.
    std::vector<std::uint8_t> finish();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Writes v, w, vorticity, swirl (values at each leaf voxel's lowest node) and the mask as standard NanoVDB
// grids of one .nvdb file, readable by nanovdb::io::readGrid. `brick(i)` returns leaf i's decoded brick, whose
// fields are normalised (core/fields.h): the grids get v and the scalars times vUnit, w times wUnit, the input's
// own values (exactly: the units are powers of two).
void exportNanoVdb(const std::string& path, const std::vector<std::uint8_t>& maskBuffer, const Lattice& lattice,
                   const std::function<Brick(std::size_t)>& brick, double vUnit = 1, double wUnit = 1);

}  // namespace pv
