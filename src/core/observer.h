// Objective vortex cores: the optimal local reference frame of an unsteady flow (Günther, Gross and Theisel,
// "Generic objective vortices for flow visualization", SIGGRAPH 2017), node by node, and the flow it sees.
//
// At each node x the observer is a rigid motion linearised about x: a frame velocity u(z) = c + w × z and its rate
// u_t(z) = ċ + ẇ × z (z = position relative to x), 12 unknowns. Seen from it, the flow's time derivative is
//   r(z) = v_t + J u − (∇u) v − u_t,
// which is zero where the observer makes the flow steady. The optimal observer minimises the sum of |r|² over the
// cube U of (2R+1)³ nodes about x (clipped at the lattice) — a 12 × 12 linear least-squares problem per node whose
// sums are box sums of per-node products, so the cost per node does not grow with R. The observer sees
//   ṽ = v − u(x),  J̃ = J − [w]×,  ṽ_t = r(x),
// and its vortex cores are the PV lines of ṽ and w̃ = ṽ_t + J̃ ṽ (the observed material acceleration): objective,
// the same for every observer the input came from. A steady flow needs no correction (u = 0): w̃ = J v = a, and the
// cores are Sujudi–Haimes' again.
#pragma once
#include <functional>

#include "core/grid.h"

namespace pv {

struct ObservedFlow {
    Grid v;  // ṽ
    Grid w;  // w̃ = ṽ_t + J̃ ṽ
};

// The flow the optimal observer sees, from v and its time derivative vt (3 components each, on one lattice) with
// neighbourhood radius `radius` nodes (>= 1). Throws pv::Error on mismatched grids or a bad radius.
ObservedFlow observeOptimal(const Grid& v, const Grid& vt, int radius);

// Every node's normal equations (A row-major 12 × 12, b 12; unknowns c, w, ċ, ẇ) from the box sums, plane by plane;
// `visit` is called from several threads at once. J is jacobian(v).
using ObserverSystemVisitor = std::function<void(int i, int j, int k, const double* A, const double* b)>;
void forEachObserverSystem(const Grid& v, const Grid& vt, int radius, const Grid& J, const ObserverSystemVisitor& visit);

// The normal equations of one node by direct summation over its neighbourhood (unknowns c, w, ċ, ẇ; A row-major
// 12 × 12, b 12), the reference the box-summed assembly is tested against. J is jacobian(v).
void observerNormalEquations(const Grid& v, const Grid& J, const Grid& vt, int radius, int i, int j, int k,
                             double A[144], double b[12]);

// The same from the box sums of the product channels (summed directly, not by running sums): the assembly under test.
void observerNormalEquationsFromChannels(const Grid& v, const Grid& J, const Grid& vt, int radius, int i, int j, int k,
                                         double A[144], double b[12]);

// The observed ṽ and w̃ of one node from those direct sums: the reference observeOptimal is tested against.
void observeNodeDirect(const Grid& v, const Grid& J, const Grid& vt, int radius, int i, int j, int k, float ov[3],
                       float ow[3]);

}  // namespace pv
