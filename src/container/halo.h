// The container's halo contract: how far a Newton descent may wander from its seed, which sizes the halo leaves.
#pragma once
#include <algorithm>

#include "core/grid.h"

namespace pv {

// The tube radius plus two voxels (the largest spacing). The converter keeps every leaf a descent seeded in an
// active cell can reach within this bound and records it in the header; renders of a container never use a
// larger one, so a sparse render reads exactly the data a dense render reads.
inline double newtonWander(double radius, const Lattice& L) {
    return radius + 2.0 * std::max({L.spacing[0], L.spacing[1], L.spacing[2]});
}

// The tricubic polish reads one node beyond the cell it evaluates in (its 4^3 stencil), so with it the descents keep
// one voxel inside the halo's wander: every cell either reconstruction reads then lies in the halo.
inline double descentWander(double wander, const Lattice& L, bool cubic) {
    return wander - (cubic ? std::max({L.spacing[0], L.spacing[1], L.spacing[2]}) : 0.0);
}

// How far from its seed a sample's descents read data: their wander bound plus the cubic stencil's voxel. A paged
// sample requests the bricks of this reach (pv_require_reach), and the pool is sized for it.
inline double descentReach(double descentWander, const Lattice& L, bool cubic) {
    return descentWander + (cubic ? std::max({L.spacing[0], L.spacing[1], L.spacing[2]}) : 0.0);
}

}  // namespace pv
