// Derived fields on a box of a larger lattice, equal to the whole lattice's there: for pieces of distributed data.
#pragma once
#include "core/fields.h"
#include "core/grid.h"

namespace pv {

// Nodes [lo, lo + size) of a lattice.
struct NodeBox {
    Dims lo{0, 0, 0}, size{0, 0, 0};
    std::size_t nodeCount() const { return std::size_t(size[0]) * size[1] * size[2]; }
    bool contains(const NodeBox& o) const;
};

// How many nodes beyond a node the derivation of its w reads: the fourth-order central differences of J reach 2
// nodes (w = Da too, its dv/dt read as is), w = b differentiates a = Jv once more (4), a second field is read as is (0). The one-sided border
// stencils reach further inward, but only at the lattice's own border, where nothing lies beyond.
int derivativeReach(WChoice::Kind kind);

// `box` grown by `n` nodes on every side, clipped to the lattice of dims `whole`.
NodeBox grow(const NodeBox& box, int n, const Dims& whole);

// The field set of box `out` of lattice `whole` (v, w and, with `context`, vorticity magnitude; fScale and
// contextMax are left at 1, being statistics of the whole lattice) from v given on box `in`, 3 floats per node,
// x fastest; `userW` (w = file, or dv/dt for w = Da) on `in` too. The stencils take their one-sided forms from whole-lattice indices
// only, so every value equals a derivation over the whole lattice. Throws pv::Error unless `in` holds every node
// the stencils read (the vorticity needs J, 2 nodes, even for w = file). v and userW are normalised by the whole
// lattice's units (fields.h unitOf of their rms), which a part cannot know itself: with those, every value equals
// deriveFields' over the whole lattice; with 1 and 1 the part is derived as given.
FieldSet derivePart(const Lattice& whole, const float* v, const NodeBox& in, const NodeBox& out, WChoice::Kind kind,
                    const float* userW, bool context, double vUnit = 1, double wUnit = 1);

}  // namespace pv
