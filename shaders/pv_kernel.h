// The parallel-vectors kernel, written once for the GLSL shader, the C++ CPU backend and the tests.
//
// Written in the dialect of pv_dialect.h. Before including it, the includer defines the data access:
//   pv_field_t                                      an opaque handle (a uint in GLSL, a pointer in C++)
//   pv_cell pv_load_cell(pv_field_t f, ivec3 c)      v and w at the 8 corners of cell c
// All positions are in world units; cells are addressed by their lowest node. f = v x w throughout.
#ifndef PV_KERNEL_H
#define PV_KERNEL_H

const int PV_CLASS_NONE = 0;
const int PV_CLASS_CORE = 1;         // complex eigenvalues of J: a vortex coreline
const int PV_CLASS_BIFURCATION = 2;  // real eigenvalues of J: a bifurcation line

// Corner values of one cell; corner n has offset (n & 1, (n >> 1) & 1, (n >> 2) & 1).
// ok == 0 marks a cell whose data a sparse source does not hold: the descent treats it like the outside.
struct pv_cell {
    vec3 v[8];
    vec3 w[8];
    int ok;
};

// A scalar (the context field) at the 8 corners of a cell, in the same corner order.
struct pv_scalar_cell {
    float s[8];
};

// Where the lattice sits: node (i,j,k) is at origin + (i,j,k) * spacing.
struct pv_grid {
    vec3 origin;
    vec3 spacing;
    vec3 inv_spacing;
    ivec3 dims;
};

// v, w and their partial derivatives d/dx_i (world units) at one point.
struct pv_sample {
    vec3 v;
    vec3 w;
    vec3 dv[3];
    vec3 dw[3];
};

// f = v x w and the gradients of its three components, g[k] = grad f_k.
struct pv_fgrad {
    vec3 f;
    vec3 g[3];
};

// The includer's data access (see the top of this file); declared here so both languages see it before use.
PV_INLINE pv_cell pv_load_cell(pv_field_t f, ivec3 c);

// ---------------------------------------------------------------- trilinear sampling

// Trilinear interpolation inside a cell at local coordinates t (nominally in [0,1]^3) with exact derivatives.
PV_INLINE pv_sample pv_trilinear(pv_cell c, vec3 t, vec3 inv_spacing) {
    pv_sample s;
    s.v = vec3(0.0f); s.w = vec3(0.0f);
    for (int i = 0; i < 3; ++i) { s.dv[i] = vec3(0.0f); s.dw[i] = vec3(0.0f); }
    for (int n = 0; n < 8; ++n) {
        float bx = float(n & 1), by = float((n >> 1) & 1), bz = float((n >> 2) & 1);
        float wx = mix(1.0f - t.x, t.x, bx), wy = mix(1.0f - t.y, t.y, by), wz = mix(1.0f - t.z, t.z, bz);
        float sx = 2.0f * bx - 1.0f, sy = 2.0f * by - 1.0f, sz = 2.0f * bz - 1.0f;
        float wt = wx * wy * wz;
        s.v += c.v[n] * wt;
        s.w += c.w[n] * wt;
        s.dv[0] += c.v[n] * (sx * wy * wz); s.dw[0] += c.w[n] * (sx * wy * wz);
        s.dv[1] += c.v[n] * (wx * sy * wz); s.dw[1] += c.w[n] * (wx * sy * wz);
        s.dv[2] += c.v[n] * (wx * wy * sz); s.dw[2] += c.w[n] * (wx * wy * sz);
    }
    for (int i = 0; i < 3; ++i) { s.dv[i] *= inv_spacing[i]; s.dw[i] *= inv_spacing[i]; }
    return s;
}

// The cell that holds world point x (clamped to the lattice) and the local coordinates of x in it, which leave
// [0, 1] where x lies beyond the border cell. Returns false when x lies outside the lattice by more than `margin`
// (in cells along each axis).
PV_INLINE bool pv_locate_margin(pv_grid g, vec3 x, vec3 margin, PV_OUT(ivec3) cell, PV_OUT(vec3) t) {
    vec3 idx = (x - g.origin) * g.inv_spacing;
    vec3 hi = vec3(g.dims - ivec3(1));
    bool inside = idx.x >= -margin.x && idx.y >= -margin.y && idx.z >= -margin.z &&
                  idx.x <= hi.x + margin.x && idx.y <= hi.y + margin.y && idx.z <= hi.z + margin.z;
    cell = clamp(ivec3(floor(idx)), ivec3(0), g.dims - ivec3(2));
    t = idx - vec3(cell);
    return inside;
}

// Whether x lies in the lattice (up to a tiny margin).
PV_INLINE bool pv_locate(pv_grid g, vec3 x, PV_OUT(ivec3) cell, PV_OUT(vec3) t) {
    return pv_locate_margin(g, x, vec3(1e-4f), cell, t);
}

// How far a Newton evaluation may reach beyond the lattice, on the border cell's interpolant continued, in units of
// the largest spacing: a line that leaves the domain has its roots at the border, and a step across it would
// otherwise end the descent there and leave the tube's end without roots.
const float PV_EXTRAPOLATE = 0.5f;

// pv_locate, but true up to PV_EXTRAPOLATE voxels beyond the lattice.
PV_INLINE bool pv_locate_near(pv_grid g, vec3 x, PV_OUT(ivec3) cell, PV_OUT(vec3) t) {
    float reach = PV_EXTRAPOLATE * max(max(g.spacing.x, g.spacing.y), g.spacing.z);
    return pv_locate_margin(g, x, g.inv_spacing * reach + vec3(1e-4f), cell, t);
}

// ---------------------------------------------------------------- solids

// False for NaN and Inf, by the exponent bits: a compiler may assume x == x under relaxed float rules, not this.
PV_INLINE bool pv_finite(float x) { return (floatBitsToInt(x) & 0x7f800000) != 0x7f800000; }

// Whether every corner of the cell holds flow. The readers mark the nodes they know are no fluid (solids, blanked
// nodes, NaN under --nan-as-solid) by NaN in v and w (README, "Solids"), so a cell touching one has nothing to
// interpolate: the descent treats it like the outside, and no root, seed or tube lies in it.
PV_INLINE bool pv_cell_fluid(pv_cell c) {
    bool fluid = true;
    for (int n = 0; n < 8; ++n) fluid = fluid && pv_finite(c.v[n].x) && pv_finite(c.w[n].x);
    return fluid;
}

#include "pv_cubic.h"

// ---------------------------------------------------------------- f = v x w and its Jacobian

PV_INLINE pv_fgrad pv_cross_jacobian(pv_sample s) {
    pv_fgrad r;
    r.f = cross(s.v, s.w);
    vec3 d0 = cross(s.dv[0], s.w) + cross(s.v, s.dw[0]);  // df/dx
    vec3 d1 = cross(s.dv[1], s.w) + cross(s.v, s.dw[1]);  // df/dy
    vec3 d2 = cross(s.dv[2], s.w) + cross(s.v, s.dw[2]);  // df/dz
    r.g[0] = vec3(d0.x, d1.x, d2.x);
    r.g[1] = vec3(d0.y, d1.y, d2.y);
    r.g[2] = vec3(d0.z, d1.z, d2.z);
    return r;
}

// The component pair (k, l) with the largest |grad f_k x grad f_l|: the best-conditioned 2x2 system.
// Returns |grad f_k x grad f_l|^2, which is also det of their Gram matrix (Lagrange's identity).
PV_INLINE float pv_best_pair(pv_fgrad d, PV_OUT(int) k, PV_OUT(int) l) {
    float c01 = dot(cross(d.g[0], d.g[1]), cross(d.g[0], d.g[1]));
    float c02 = dot(cross(d.g[0], d.g[2]), cross(d.g[0], d.g[2]));
    float c12 = dot(cross(d.g[1], d.g[2]), cross(d.g[1], d.g[2]));
    k = 0; l = 1;
    float best = c01;
    if (c02 > best) { k = 0; l = 2; best = c02; }
    if (c12 > best) { k = 1; l = 2; best = c12; }
    return best;
}

// The PV line's direction at a root: the null direction of grad f, which is the feature-flow direction.
PV_INLINE vec3 pv_tangent(pv_fgrad d) {
    int k, l;
    float det = pv_best_pair(d, k, l);
    if (det <= 0.0f) return vec3(0.0f);
    return normalize(cross(d.g[k], d.g[l]));
}

// ---------------------------------------------------------------- Bernstein face test

// Control points of the bi-quadratic patch f = v x w on a face with bilinear v and w.
// Corner a + 2b sits at face coordinates (a, b); control point i + 3j holds all three components.
struct pv_face_bez {
    vec3 b[9];
};

// The nine control points of one component, i + 3j.
struct pv_bez9 {
    float c[9];
};

// Component k of a x b.
PV_INLINE float pv_cross_k(vec3 a, vec3 b, int k) {
    if (k == 0) return a.y * b.z - a.z * b.y;
    if (k == 1) return a.z * b.x - a.x * b.z;
    return a.x * b.y - a.y * b.x;
}

// The product of two degree-1 Bernstein polynomials is B_a1 B_a2 = (C(1,a1) C(1,a2) / C(2,a1+a2)) B_(a1+a2):
// corners take cr(v_ab, w_ab), edge midpoints the mean of two cross terms, the centre the mean of four.
// The five control points that are not corners (1, 3, 4, 5, 7); the corners are the cross products at the nodes.
PV_INLINE void pv_face_inner(vec3 v[4], vec3 w[4], int k, PV_INOUT(pv_bez9) p) {
    p.c[1] = 0.5f * (pv_cross_k(v[0], w[1], k) + pv_cross_k(v[1], w[0], k));
    p.c[3] = 0.5f * (pv_cross_k(v[0], w[2], k) + pv_cross_k(v[2], w[0], k));
    p.c[5] = 0.5f * (pv_cross_k(v[1], w[3], k) + pv_cross_k(v[3], w[1], k));
    p.c[7] = 0.5f * (pv_cross_k(v[2], w[3], k) + pv_cross_k(v[3], w[2], k));
    p.c[4] = 0.25f * ((pv_cross_k(v[0], w[3], k) + pv_cross_k(v[3], w[0], k)) +
                      (pv_cross_k(v[1], w[2], k) + pv_cross_k(v[2], w[1], k)));
}

PV_INLINE pv_bez9 pv_face_component(vec3 v[4], vec3 w[4], int k) {
    pv_bez9 p;
    p.c[0] = pv_cross_k(v[0], w[0], k);
    p.c[2] = pv_cross_k(v[1], w[1], k);
    p.c[6] = pv_cross_k(v[2], w[2], k);
    p.c[8] = pv_cross_k(v[3], w[3], k);
    pv_face_inner(v, w, k, p);
    return p;
}

// Whether inner control points 1, 3, 4, 5 and 7 of one component all have the sign s (1 or -1). Apart from
// pv_face_inner_signed, the CPU mask calls it on points that pv_face_inner computed for a whole row of faces at once
// (core/face_inner_row.cpp).
PV_INLINE bool pv_face_inner_points_signed(float c1, float c3, float c4, float c5, float c7, float s) {
    return s * c1 > 0.0f && s * c3 > 0.0f && s * c4 > 0.0f && s * c5 > 0.0f && s * c7 > 0.0f;
}

// For a component whose four corners all have the sign s (1 or -1): whether its inner control points have it too,
// which is then the whole hull test (pv_bez9_one_signed) without recomputing the corners.
PV_INLINE bool pv_face_inner_signed(vec3 v[4], vec3 w[4], int k, float s) {
    pv_bez9 p;
    pv_face_inner(v, w, k, p);
    return pv_face_inner_points_signed(p.c[1], p.c[3], p.c[4], p.c[5], p.c[7], s);
}

PV_INLINE pv_face_bez pv_face_control_points(vec3 v[4], vec3 w[4]) {
    pv_face_bez p;
    for (int k = 0; k < 3; ++k) {
        pv_bez9 c = pv_face_component(v, w, k);
        for (int n = 0; n < 9; ++n) p.b[n][k] = c.c[n];
    }
    return p;
}

// True when all nine control points are strictly of one sign: by the convex hull property the component
// cannot vanish on the face.
PV_INLINE bool pv_bez9_one_signed(pv_bez9 p) {
    bool allPos = true, allNeg = true;
    for (int n = 0; n < 9; ++n) {
        allPos = allPos && p.c[n] > 0.0f;
        allNeg = allNeg && p.c[n] < 0.0f;
    }
    return allPos || allNeg;
}

// False when some component is one-signed on the face, so f cannot vanish there.
PV_INLINE bool pv_face_may_vanish(pv_face_bez p) {
    for (int k = 0; k < 3; ++k) {
        pv_bez9 c;
        for (int n = 0; n < 9; ++n) c.c[n] = p.b[n][k];
        if (pv_bez9_one_signed(c)) return false;
    }
    return true;
}

// Sign code of f = v x w at one node: bit k when f_k > 0, bit 3 + k when f_k < 0. The AND of a face's four corner
// codes has bit k or bit 3 + k exactly when component k's corners share a strict sign; a mesh computes each node's
// code once instead of once per face corner.
PV_INLINE int pv_sign_code(vec3 v, vec3 w) {
    int code = 0;
    for (int k = 0; k < 3; ++k) {
        float c = pv_cross_k(v, w, k);
        if (c > 0.0f) code |= 1 << k;
        if (c < 0.0f) code |= 8 << k;
    }
    return code;
}

// pv_face_may_vanish_vw for a face whose four corner codes AND to `code`: only a component whose corners are
// one-signed can be one-signed on the face, so only those get the hull test, on their inner points (code 0: none).
// The components are spelled out so that k is a constant in each test: the C++ compiler then drops
// pv_cross_k's branches (a third off the face test's time on the CPU).
PV_INLINE bool pv_face_may_vanish_coded(int code, vec3 v[4], vec3 w[4]) {
    if ((code & 9) != 0 && pv_face_inner_signed(v, w, 0, (code & 1) != 0 ? 1.0f : -1.0f)) return false;
    if ((code & 18) != 0 && pv_face_inner_signed(v, w, 1, (code & 2) != 0 ? 1.0f : -1.0f)) return false;
    if ((code & 36) != 0 && pv_face_inner_signed(v, w, 2, (code & 4) != 0 ? 1.0f : -1.0f)) return false;
    return true;
}

// The same verdict as pv_face_may_vanish(pv_face_control_points(v, w)), but a component whose four corners
// already differ in sign is skipped without building its other control points: most faces are decided by
// the corners of their first one-signed component, which is what makes the mask cheap.
PV_INLINE bool pv_face_may_vanish_vw(vec3 v[4], vec3 w[4]) {
    int code = pv_sign_code(v[0], w[0]) & pv_sign_code(v[1], w[1]) & pv_sign_code(v[2], w[2]) & pv_sign_code(v[3], w[3]);
    return pv_face_may_vanish_coded(code, v, w);
}

// The face test over all six faces of one cell: false when every face is culled, so no PV line can cross the
// cell. Each face's corners are taken in mask.cpp's faceCorners order (normal axis a, in-face axes ua < va, corner
// c at offset (c & 1) along ua and (c >> 1) along va), so the verdict is bit for bit the mask's raw cell flag.
PV_INLINE bool pv_cell_may_hold_line(pv_cell c) {
    for (int a = 0; a < 3; ++a) {
        int ua = a == 0 ? 1 : 0;
        int va = a == 2 ? 1 : 2;
        for (int side = 0; side < 2; ++side) {
            vec3 v[4];
            vec3 w[4];
            for (int k = 0; k < 4; ++k) {
                ivec3 o = ivec3(0);
                o[a] = side;
                o[ua] = k & 1;
                o[va] = k >> 1;
                int n = o.x + 2 * o.y + 4 * o.z;
                v[k] = c.v[n];
                w[k] = c.w[n];
            }
            if (pv_face_may_vanish_vw(v, w)) return true;
        }
    }
    return false;
}

// Evaluates the patch at face coordinates (u, v) in [0,1]^2.
PV_INLINE vec3 pv_face_eval(pv_face_bez p, float u, float v) {
    float bu[3], bv[3];
    bu[0] = (1.0f - u) * (1.0f - u); bu[1] = 2.0f * u * (1.0f - u); bu[2] = u * u;
    bv[0] = (1.0f - v) * (1.0f - v); bv[1] = 2.0f * v * (1.0f - v); bv[2] = v * v;
    vec3 r = vec3(0.0f);
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) r += p.b[i + 3 * j] * (bu[i] * bv[j]);
    return r;
}

// ---------------------------------------------------------------- eigenvalues of J

// The class boundary's dead band: a root is a coreline where the characteristic cubic's discriminant, relative to
// the size of its two terms, exceeds this (see pv_classify). The ratio has no units and lies in [-1, 1], so the band
// is the same for v and c v and for fine and coarse grids; float noise in J moves a ratio near 0 by far less.
const float PV_CLASS_DEAD_BAND = 1e-3f;

// J's columns are dv/dx_j. Classifies by the discriminant of the characteristic cubic and returns the swirling
// strength |Im lambda| of the complex pair (0 when all eigenvalues are real). J is divided by its largest entry
// m first: the cubic's terms go with m^6, which for a field scaled by 1e-7 (or 1e7) leaves the float range and
// made every point a bifurcation; on J / m the test is the same for v and c v, and swirl scales back by m.
// The discriminant disc = q^2/4 + p^3/27 is compared relative to |q^2/4| + |p^3/27|: the class then changes where
// the discriminant changes sign (up to the dead band), a clean band along a line whose J varies continuously,
// instead of at an absolute threshold that depends on how large J's entries are against each other.
PV_INLINE int pv_classify(vec3 c0, vec3 c1, vec3 c2, PV_OUT(float) swirl) {
    float m = max(max(max(abs(c0.x), abs(c1.x)), max(abs(c2.x), abs(c0.y))),
                  max(max(abs(c1.y), abs(c2.y)), max(abs(c0.z), max(abs(c1.z), abs(c2.z)))));
    swirl = 0.0f;
    if (!(m > 0.0f)) return PV_CLASS_BIFURCATION;
    float im = 1.0f / m;
    float a = c0.x * im, b = c1.x * im, c = c2.x * im;
    float d = c0.y * im, e = c1.y * im, f = c2.y * im;
    float g = c0.z * im, h = c1.z * im, i = c2.z * im;
    float tr = a + e + i;
    float s2 = (a * e - b * d) + (a * i - c * g) + (e * i - f * h);
    float det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    // lambda = mu + tr/3 turns it into mu^3 + p mu + q = 0.
    float p = s2 - tr * tr / 3.0f;
    float q = -2.0f * tr * tr * tr / 27.0f + tr * s2 / 3.0f - det;
    float qq = 0.25f * q * q, pp = p * p * p / 27.0f;
    float disc = qq + pp;
    // A triple root (p = q = 0) has no sign to read: it is real.
    if (!(disc > PV_CLASS_DEAD_BAND * (qq + abs(pp)))) return PV_CLASS_BIFURCATION;
    float sd = sqrt(disc);
    float r1 = -0.5f * q + sd, r2 = -0.5f * q - sd;
    float u = sign(r1) * pow(abs(r1), 1.0f / 3.0f);
    float w = sign(r2) * pow(abs(r2), 1.0f / 3.0f);
    swirl = m * (0.8660254f * abs(u - w));
    return PV_CLASS_CORE;
}

// ---------------------------------------------------------------- strength criterion

// Whether the flow in cell c is strong enough to hold a feature: the Frobenius norm of J at the cell centre (the
// trilinear interpolant's derivative there, from the 8 corners) is at least min_rate, a rate (1 / time) that the
// host derives from the data's own scale as min-strength * rms|v| / L (README, "Strength"). In nearly uniform
// flow a = Jv almost vanishes and v || a holds by rounding alone; this is what removes those lines. The mask
// stores the same per-cell verdict, so every skip mode draws the same lines. min_rate 0 admits every cell.
PV_INLINE bool pv_cell_strong(pv_cell c, vec3 inv_spacing, float min_rate) {
    if (!(min_rate > 0.0f)) return true;
    pv_sample s = pv_trilinear(c, vec3(0.5f), inv_spacing);
    float j2 = dot(s.dv[0], s.dv[0]) + dot(s.dv[1], s.dv[1]) + dot(s.dv[2], s.dv[2]);
    return j2 >= min_rate * min_rate;
}

// ---------------------------------------------------------------- sectional Newton descent

// Every tolerance is relative to the data's own scale, so v and c v give the same roots for any c the float range
// holds: w is multiplied by w_unit, a power of two near 1 / (rms|v| rms|w|), as each cell is loaded. Then
// f = v x w and its gradient are near unit size whatever the units of v (|f|^2 of a field scaled by 1e-6 with
// w = b underflowed to 0, so every seed "converged"), and since the factor is a power of two, every sign the face
// test reads is bit for bit the sign of the unscaled product that the mask was built from.
struct pv_newton_params {
    int iterations;    // the paper uses 10
    float tol;         // stop once |f| <= tol * f_scale
    float accept;      // accept a root with |f| <= accept * f_scale
    float f_scale;     // rms|v| rms|w| of the data set times w_unit: the unit of the relative residual
    float max_wander;  // give up once an iterate is further than this from the seed (world units)
    float w_unit;      // the power of two that w is scaled by (see above)
    float min_rate;    // the strength criterion: a root counts only in a cell where |J| >= min_rate (pv_cell_strong)
    int cubic;         // 1: polish every root on the tricubic Catmull-Rom reconstruction (pv_cubic.h); 0: trilinear
};

// Newton steps of the cubic polish: it starts on the trilinear root, within a small fraction of a voxel of the cubic
// one, where Newton converges quadratically; two steps reach the float noise floor.
const int PV_CUBIC_STEPS = 2;

struct pv_root {
    vec3 x;
    vec3 tangent;
    float residual;    // |f| / f_scale at x
    int ok;
    int cls;
    float swirl;
    vec3 x_lin;        // the trilinear root that the face test and the strength criterion admitted: what the mask saw
    vec3 to_critical;  // -J^-1 v at x: the Newton step onto the nearest zero of v (a critical point); 1e30 when J is singular
    float w_to_zero;   // |(grad w)^-1 w| at x: how far the nearest zero of w is, to first order (1e30: none)
    float rank;        // grad f's relative second singular value at x (pv_line_rank), 0 until computed
    int unreached;     // 1 when the descent could not be evaluated where it had to be (beyond the wander bound, outside
                       // the lattice, or where the source holds no data): no verdict on whether a line is there
    int converged;     // 1 when |f| <= accept and the Newton step left is under PV_ROOT_SETTLED voxel (pv_newton_from)
};

// The minimum-norm Newton step on the best pair of components, or the single-equation step when the pair's
// Gram determinant vanishes (the case v3 = w3 = 0, where f1 and f2 vanish identically).
PV_INLINE vec3 pv_newton_step(pv_fgrad d) {
    int k, l;
    float det = pv_best_pair(d, k, l);
    float nk = dot(d.g[k], d.g[k]), nl = dot(d.g[l], d.g[l]);
    if (det > 1e-8f * nk * nl && det > 0.0f) {
        float kl = dot(d.g[k], d.g[l]);
        float s = (nl * d.f[k] - kl * d.f[l]) / det;
        float t = (nk * d.f[l] - kl * d.f[k]) / det;
        return -(d.g[k] * s + d.g[l] * t);
    }
    int m = 0;
    float best = dot(d.g[0], d.g[0]);
    for (int j = 1; j < 3; ++j) {
        float nj = dot(d.g[j], d.g[j]);
        if (nj > best) { best = nj; m = j; }
    }
    if (best <= 0.0f) return vec3(0.0f);
    return -d.g[m] * (d.f[m] / best);
}

// -J^-1 v for J's columns c0, c1, c2 (dv/dx_j): where v would vanish to first order, relative to the point. Its length
// is a distance, so it does not change when v is scaled. 1e30 where J is singular to float precision.
PV_INLINE vec3 pv_to_critical(vec3 v, vec3 c0, vec3 c1, vec3 c2) {
    vec3 r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1);
    float det = dot(c0, r0);
    float m = length(c0) * length(c1) * length(c2);
    if (!(abs(det) > 1e-6f * m)) return vec3(1e30f);
    return -vec3(dot(r0, v), dot(r1, v), dot(r2, v)) / det;
}

// A PV line is where grad f has rank 2 (v . f = 0 takes the third). Where f vanishes over a surface or a region
// (v3 = w3 = 0, the paper's special case, as in the planar part of the tornado; v or w vanishing identically),
// grad f has rank 1 or 0 and a root is wherever rounding put it: a sheet of roots with random tangents, drawn as a
// saw blade or a ball of shards. The rank is read relative to what the product rule lets grad f be,
// |grad v| |w| + |v| |grad w|, so the test has no units and does not change when v or w is scaled.
const float PV_LINE_RANK = 1e-4f;
// Above that but below this, grad f is so near rank 1 that its null direction, the tangent, is noise: where lines
// cross or branch, and on lines through nearly planar flow (the tornado's bifurcation ring, where v_z is a
// thousandth of |v|), whose tubes were drawn as cylinders pointing every way, the saw blade. The tube is then the
// sphere of the radius about the root (pv_try_seed), which needs no tangent and lies within the radius of the line.
const float PV_TANGENT_RANK = 3e-2f;

// sigma2 / (|grad v|_F |w| + |v| |grad w|_F) up to a factor of at most sqrt 3: |grad f_k x grad f_l| of the best pair
// over the largest |grad f_k| estimates grad f's second singular value.
PV_INLINE float pv_line_rank(pv_sample s, pv_fgrad d) {
    int k, l;
    float det = pv_best_pair(d, k, l);
    float g1 = max(max(length(d.g[0]), length(d.g[1])), length(d.g[2]));
    float dv = sqrt(dot(s.dv[0], s.dv[0]) + dot(s.dv[1], s.dv[1]) + dot(s.dv[2], s.dv[2]));
    float dw = sqrt(dot(s.dw[0], s.dw[0]) + dot(s.dw[1], s.dw[1]) + dot(s.dw[2], s.dw[2]));
    float scale = dv * length(s.w) + length(s.v) * dw;
    if (!(g1 > 0.0f && scale > 0.0f)) return 0.0f;
    return sqrt(det) / (g1 * scale);
}

// A small |f| alone does not put a root on a line: where v and w are tiny (the Borromean far field) or v x w nearly
// vanishes over a sheet (the planar flow about the tornado's bifurcation ring, where v_z and a_z are tiny, so only
// f3 = 0 is a surface), points voxels away from any line pass the residual test, and tubes were drawn about them.
// So a root must also be converged in position: the Newton step still left there, the linearised distance to the
// line, under this many voxels. On a line Newton converges quadratically and that step is at the float noise (1e-5
// voxel and less on the analytic sets); it is a distance, so the test has no units.
const float PV_ROOT_SETTLED = 1e-2f;

// f + grad f . step: f a step away, to first order.
PV_INLINE vec3 pv_linear_f(pv_fgrad d, vec3 step) {
    return d.f + vec3(dot(d.g[0], step), dot(d.g[1], step), dot(d.g[2], step));
}

PV_INLINE bool pv_settled(pv_fgrad d, pv_grid g) {
    return length(pv_newton_step(d) * g.inv_spacing) <= PV_ROOT_SETTLED;
}

// Descends from x0 onto a nearby PV line, all evaluations within the wander bound of `anchor` (the ray sample
// that seeded this work: the paged reach and the container's halo are sized around it). Classifies the root by the
// eigenvalues of J there.
//
// Newton iterations with step halving: a full step can overshoot where f is far from linear, so up to four
// steps (1, 1/2, 1/4, 1/8) are tried until one lowers |f|; none doing so ends the descent. The wander bound keeps
// every sample near the seed, so a sparse source that holds the leaves around the active ones gives exactly the
// dense answer. With np.cubic the root found on the trilinear interpolant is then polished on the tricubic one:
// the face test and the strength criterion judge the trilinear root (that is what the mask's Bernstein test is exact
// for), and the polish is a function of that root alone, so every skip mode still draws the same lines. The polish
// reads one node beyond each point it evaluates: the host keeps the wander bound a voxel inside the container's halo
// for it and pages in the reach with that voxel added (descentWander and descentReach, container/halo.h).
//
// Every evaluation (the seed, each trial step, the final root, the polish) goes through the one cell load of a single
// flat loop: lavapipe runs each call site's cell load (48 reads) once per pass whether or not any lane needs it,
// and GPU lanes at different iterations stay in step.
PV_INLINE pv_root pv_newton_from(pv_field_t field, pv_grid g, pv_newton_params np, vec3 x0, vec3 anchor) {
    pv_root r;
    r.x = x0; r.tangent = vec3(0.0f); r.residual = 1e30f; r.ok = 0; r.cls = PV_CLASS_NONE; r.swirl = 0.0f;
    r.x_lin = x0; r.to_critical = vec3(1e30f); r.w_to_zero = 1e30f; r.rank = 0.0f; r.unreached = 0; r.converged = 0;
    ivec3 cell = ivec3(-1);
    pv_cell cd;
    pv_sample s;
    pv_fgrad d;
    float inv_scale = 1.0f / np.f_scale;
    float res = 1e30f;
    vec3 x = x0;
    vec3 xn = x0;        // the point this pass evaluates
    vec3 step = vec3(0.0f);
    int it = 0;          // Newton steps taken
    int tries = 0;       // trial steps of the current iteration that failed to lower |f|
    // 0: the start; 1: a trial step; 2: the root's own cell, for the face test; 3: the cubic polish's start (the
    // trilinear root); 4: a cubic trial step
    int phase = 0;
    while (true) {
        // v, w and grad f at xn: on the trilinear cell (loaded again only when xn left it; its w scaled by w_unit) or,
        // polishing, on the cubic stencil of 8 cells. Both load through the one call of one loop, which runs once
        // per pass when no lane polishes: lavapipe, which skips no branch, ran the stencil's 8 loads on every
        // trilinear step as well, and most descents never polish.
        bool polish = phase >= 3;
        ivec3 c = ivec3(0);
        vec3 t = vec3(0.0f);
        bool ok = length(xn - anchor) <= np.max_wander && pv_locate_near(g, xn, c, t);
        pv_cr_axis ax, ay, az;
        if (polish) {
            ax = pv_cr_axis_weights(c.x, g.dims.x, t.x);
            ay = pv_cr_axis_weights(c.y, g.dims.y, t.y);
            az = pv_cr_axis_weights(c.z, g.dims.z, t.z);
        }
        pv_sample sn;
        pv_sample_clear(sn);
        int loads = !ok ? 0 : (polish ? 8 : (c != cell ? 1 : 0));
        for (int q = 0; q < loads; ++q) {
            pv_cell lc = pv_load_cell(field, polish ? pv_cubic_cell(ax, ay, az, q) : c);
            if (polish) {
                if (lc.ok == 0 || !pv_cell_fluid(lc)) { ok = false; break; }
                pv_cubic_add(lc, ax, ay, az, q, sn);
            } else {
                cell = c;
                cd = lc;
                for (int n = 0; n < 8; ++n) cd.w[n] *= np.w_unit;
                if (cd.ok != 0 && !pv_cell_fluid(cd)) cd.ok = 0;
            }
        }
        if (polish) {
            pv_cubic_finish(g.inv_spacing, np.w_unit, sn);
        } else {
            ok = ok && cd.ok != 0;
            if (ok) sn = pv_trilinear(cd, t, g.inv_spacing);
        }
        pv_fgrad dn = pv_cross_jacobian(sn);
        if (phase == 2) {
            // A small |f| alone is no PV point: where |v| or |w| is tiny (the far field of the Borromean tubes, the
            // calm regions of the tornado where a = Jv almost vanishes) f is small although v and w are not parallel.
            // An angle test would reject genuine lines too, since w = a vanishes on the Stuart lines. So the root
            // must lie in a cell the conservative face test admits: then every root the unfiltered march accepts is
            // one the filter can reach. A rejected trial step may have left another cell loaded, so the root's
            // cell is evaluated once more (it reloads only when it differs).
            // A converged root that fails them is a line's end (not drawn there), not a lost descent.
            if (!ok || !pv_cell_may_hold_line(cd) || !pv_cell_strong(cd, g.inv_spacing, np.min_rate)) {
                r.converged = ok && pv_settled(d, g) ? 1 : 0;
                return r;
            }
            r.x_lin = x;
            // Where grad f is near rank 1 the cubic root may lie far from the trilinear one, wherever rounding puts
            // it; the tube is a sphere there (pv_try_seed) and the root stays the trilinear one.
            if (np.cubic == 0 || !(pv_line_rank(s, d) >= PV_TANGENT_RANK)) break;
            phase = 3;
            it = 0;
            continue;
        }
        if (phase == 0 || phase == 3) {
            // The polish's stencil may lack a cell the trilinear root did not need (a solid's, beyond the wander
            // bound): the root stays the trilinear one, so tubes near a wall reach the wall.
            if (!ok && phase == 3) break;
            if (!ok) {
                r.unreached = 1;
                return r;
            }
            s = sn; d = dn; res = length(dn.f) * inv_scale;
        } else if (phase == 4) {
            float rn = ok ? length(dn.f) * inv_scale : 1e30f;
            if (rn < res) {
                x = xn; s = sn; d = dn; res = rn;
                ++it;
            } else {
                it = PV_CUBIC_STEPS;  // at the noise floor (or pushed out of reach): keep the best point
            }
        } else {
            float rn = ok ? length(dn.f) * inv_scale : 1e30f;
            if (rn < res) {
                x = xn; s = sn; d = dn; res = rn;
                ++it;
            } else if (++tries < 4) {
                step *= 0.5f;
                xn = x + step;
                continue;
            } else {
                it = np.iterations;  // no trial step improved: stop
            }
        }
        if (phase >= 3) {
            if (it < PV_CUBIC_STEPS && res > 0.0f) {
                step = pv_newton_step(d);
                // A step of a ten-thousandth of a cell changes neither the tube nor the class: take it unevaluated,
                // with the residual f + grad f . step that the linearisation predicts there (keeping the one from
                // before the step rejected converged roots of strong lines, whose |f| there is still above accept).
                if (length(step * g.inv_spacing) <= 1e-4f) {
                    res = length(pv_linear_f(d, step)) * inv_scale;
                    x += step;
                    break;
                }
                xn = x + step;
                phase = 4;
                continue;
            }
            break;
        }
        // Stop once |f| reaches tol and the step left is a tenth of PV_ROOT_SETTLED: a weak line (grad f small
        // against the data's scale) is still voxels away where |f| first reaches tol.
        if (it < np.iterations && res > 0.0f) {
            step = pv_newton_step(d);
            if (res > np.tol || !(length(step * g.inv_spacing) <= 0.1f * PV_ROOT_SETTLED)) {
                tries = 0;
                xn = x + step;
                phase = 1;
                continue;
            }
        }
        r.x = x;
        r.residual = res;
        if (res > np.accept) return r;
        xn = x;
        phase = 2;
    }
    r.x = x;
    r.residual = res;
    if (res > np.accept || !pv_settled(d, g)) return r;
    r.converged = 1;
    r.tangent = pv_tangent(d);
    r.rank = pv_line_rank(s, d);
    if (dot(r.tangent, r.tangent) <= 0.0f || !(r.rank >= PV_LINE_RANK)) return r;
    r.cls = pv_classify(s.dv[0], s.dv[1], s.dv[2], r.swirl);
    r.to_critical = pv_to_critical(s.v, s.dv[0], s.dv[1], s.dv[2]);
    r.w_to_zero = length(pv_to_critical(s.w, s.dw[0], s.dw[1], s.dw[2]));
    r.ok = 1;
    return r;
}

// A descent whose wander bound is centred on its own start: a seed.
PV_INLINE pv_root pv_newton(pv_field_t field, pv_grid g, pv_newton_params np, vec3 x0) {
    return pv_newton_from(field, g, np, x0, x0);
}

// True when the seed's cell lies within ceil(radius / spacing) cells of the root's cell along every axis: a seed
// accounts only for lines that pass within the tube radius of it, counted in whole cells as the mask's dilation
// counts them (mask.cpp computeMask). Together with the face test in pv_newton this makes every seed that yields
// a root one the dilated mask marks, so --skip none, mask and hdda give the same image. The float reach is
// rounded down by 1e-4 so that it never exceeds the mask's (double precision) dilation.
PV_INLINE bool pv_seed_captures(pv_grid g, vec3 seed, vec3 root, float radius) {
    ivec3 sc, rc;
    vec3 t;
    pv_locate(g, seed, sc, t);
    pv_locate(g, root, rc, t);
    for (int a = 0; a < 3; ++a) {
        int reach = int(ceil(radius * g.inv_spacing[a] - 1e-4f));
        if (abs(sc[a] - rc[a]) > reach) return false;
    }
    return true;
}

// ---------------------------------------------------------------- ray-tube intersection

// Nearest t >= tmin where the ray o + t d (d unit) enters the sphere |x - c| = r; -1 when it misses.
PV_INLINE float pv_ray_sphere(vec3 o, vec3 d, vec3 c, float r, float tmin, PV_OUT(vec3) n) {
    vec3 m = o - c;
    float b = dot(m, d);
    float cc = dot(m, m) - r * r;
    float disc = b * b - cc;
    n = vec3(0.0f);
    if (disc < 0.0f) return -1.0f;
    float sq = sqrt(disc);
    float t = -b - sq;
    if (t < tmin) t = -b + sq;
    if (t < tmin) return -1.0f;
    n = normalize(o + d * t - c);
    return t;
}

// Nearest t >= tmin where the ray enters the cylinder of radius r about the axis c + s a (a unit), |s| <= half_len.
PV_INLINE float pv_ray_cylinder(vec3 o, vec3 d, vec3 c, vec3 a, float r, float half_len, float tmin, PV_OUT(vec3) n) {
    vec3 m = o - c;
    vec3 dp = d - a * dot(d, a);
    vec3 mp = m - a * dot(m, a);
    float A = dot(dp, dp);
    float B = dot(mp, dp);
    float C = dot(mp, mp) - r * r;
    n = vec3(0.0f);
    if (A < 1e-12f) return -1.0f;  // the ray runs along the axis: the caps are not drawn
    float disc = B * B - A * C;
    if (disc < 0.0f) return -1.0f;
    float sq = sqrt(disc);
    for (int side = 0; side < 2; ++side) {
        float t = (-B + (side == 0 ? -sq : sq)) / A;
        if (t < tmin) continue;
        vec3 p = o + d * t - c;
        float along = dot(p, a);
        if (abs(along) > half_len) continue;
        n = normalize(p - a * along);
        return t;
    }
    return -1.0f;
}

// Distance from x to the ray o + t d (d unit).
PV_INLINE float pv_dist_to_ray(vec3 x, vec3 o, vec3 d) {
    vec3 m = x - o;
    return length(m - d * dot(m, d));
}

#endif  // PV_KERNEL_H
