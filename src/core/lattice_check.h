// The geometry every reader and every extraction accepts: nodes per axis, a finite origin, a float32-sized spacing.
#pragma once
#include "core/grid.h"

namespace pv {

// The spacing pvcast computes with (in float32, as does its kernel): 1e-30 .. 1e30 per axis. Beyond it the
// derivatives (v / spacing) leave float32's range and every line is lost.
constexpr double kMinSpacing = 1e-30, kMaxSpacing = 1e30;

// Throws pv::Error unless the origin is finite and the spacing within [kMinSpacing, kMaxSpacing] per axis.
void checkSpacing(const Lattice& l);
// checkSpacing and at least 2 nodes per axis: what every reader of volumes and every extraction checks.
void checkGeometry(const Lattice& l);

}  // namespace pv
