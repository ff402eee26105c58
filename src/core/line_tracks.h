// Lines over time: each line of a step gets the track id of the line it continues in the step before.
#pragma once
#include <vector>

#include "core/extract.h"
#include "core/grid.h"

namespace pv {

// The largest mean distance, in cells of the lattice (its largest spacing), at which a line continues one of the
// step before: in cells, so the correspondence does not change when the domain is measured in other units.
constexpr double kDefaultTrackCells = 3.0;

// Nearest-line correspondence. The distance of a line A of `next` to a line B of `prev` is the mean, over A's points,
// of each point's distance to B's polyline (capped at twice the bound, so a line that only touches B is far from it).
// Pairs within `boundCells` cells are taken nearest first, each line of either step at most once: A gets B's track
// id. Lines left over get new ids from `nextId`, which is advanced. The first step of a series passes an empty prev.
void assignTracks(const std::vector<PolyLine>& prev, std::vector<PolyLine>& next, const Lattice& L, long long& nextId,
                  double boundCells = kDefaultTrackCells);

}  // namespace pv
