// The Liutex vector (Liu et al.; core lines after Xu, Wang, Gao and Liu, arXiv 1904.10094): the local rigid rotation
// of the flow, along the real eigenvector of ∇v, and the field pair whose parallel vectors are its core lines.
#pragma once
#include "core/grid.h"

namespace pv {

// R per node from the Jacobian J (9 components, row-major J_ij = dv_i/dx_j): where ∇v has a complex eigenvalue
// pair λ_cr ± i λ_ci and a real eigenvalue with eigenvector r (oriented so that ω·r > 0, ω = curl v),
// R = (ω·r − sqrt((ω·r)² − 4 λ_ci²)) r; where every eigenvalue is real, R = 0. Scale-free: J is divided by its
// largest entry before the eigen-analysis, so c v gives c R.
Grid liutexVector(const Grid& J);

// The Liutex core lines are where R ∥ ∇|R|: the PV pair (R, ∇|R|) of v, ∇|R| by the fourth-order differences J uses.
// Where R = 0 (no rotation) there is no Liutex and no core: those nodes are NaN in both, the mark of nodes that are
// no fluid, so the mask, the extraction and the kernel leave them out (R ≡ 0 would make every w parallel to it).
struct LiutexPair {
    Grid R, gradMagnitude;
};
LiutexPair liutexPair(const Grid& v);

}  // namespace pv
