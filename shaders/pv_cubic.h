// Tricubic Catmull-Rom reconstruction of v and w (C1 across cell faces), written once for the shader and the C++ side.
//
// Included by pv_kernel.h after pv_cell, pv_sample, pv_grid, pv_locate, pv_cell_fluid and the includer's pv_load_cell. The 4^3
// nodes around a cell are exactly the corners of the 2^3 cells diagonally next to it (its lower and upper
// neighbour along each axis), so the stencil is read through the includer's cell loads: every source (dense grids,
// a container's bricks, a paged pool) serves it as it serves trilinear cells, with no new access path.
#ifndef PV_CUBIC_H
#define PV_CUBIC_H

// One axis of the stencil: the lower and upper neighbour cells of cell c (clamped to the lattice) and the weight of
// each of their corners: (lower cell's corner 0, its corner 1, upper cell's corner 0, its corner 1) in w, their
// derivatives per unit of the local coordinate in dw.
struct pv_cr_axis {
    int lo;
    int hi;
    vec4 w;
    vec4 dw;
};

// The weight of stencil node j (0..3 for nodes c - 1 .. c + 2), 0 for any other j.
PV_INLINE float pv_cr_pick(vec4 w, int j) { return (j >= 0 && j <= 3) ? w[j] : 0.0f; }

// Catmull-Rom weights at t in [0, 1] for the nodes c - 1 .. c + 2 of an axis with n nodes. Where a border node is
// missing it is extrapolated quadratically from the three inside it (node -1 = 3 node 0 - 3 node 1 + node 2), folded
// into their weights, so the scheme reproduces quadratic fields in the border cells as it does inside (with linear
// extrapolation the border cells' lines sat twice as far off the exact Stuart lines).
PV_INLINE pv_cr_axis pv_cr_axis_weights(int c, int n, float t) {
    float t2 = t * t, t3 = t2 * t;
    vec4 w = vec4(0.5f * (-t3 + 2.0f * t2 - t), 0.5f * (3.0f * t3 - 5.0f * t2 + 2.0f),
                  0.5f * (-3.0f * t3 + 4.0f * t2 + t), 0.5f * (t3 - t2));
    vec4 d = vec4(0.5f * (-3.0f * t2 + 4.0f * t - 1.0f), 0.5f * (9.0f * t2 - 10.0f * t),
                  0.5f * (-9.0f * t2 + 8.0f * t + 1.0f), 0.5f * (3.0f * t2 - 2.0f * t));
    if (n < 3) {
        // One cell: both missing nodes extrapolated linearly, which makes the scheme linear interpolation.
        w = vec4(0.0f, w.y + 2.0f * w.x - w.w, w.z - w.x + 2.0f * w.w, 0.0f);
        d = vec4(0.0f, d.y + 2.0f * d.x - d.w, d.z - d.x + 2.0f * d.w, 0.0f);
    } else if (c <= 0) {
        w = vec4(0.0f, w.y + 3.0f * w.x, w.z - 3.0f * w.x, w.w + w.x);
        d = vec4(0.0f, d.y + 3.0f * d.x, d.z - 3.0f * d.x, d.w + d.x);
    } else if (c + 2 > n - 1) {
        w = vec4(w.x + w.w, w.y - 3.0f * w.w, w.z + 3.0f * w.w, 0.0f);
        d = vec4(d.x + d.w, d.y - 3.0f * d.w, d.z + 3.0f * d.w, 0.0f);
    }
    pv_cr_axis a;
    a.lo = max(c - 1, 0);
    a.hi = min(c + 1, n - 2);
    // Corner nodes lo, lo + 1, hi, hi + 1 are stencil nodes lo - c + 1, ...; a node the lower cell already carries
    // (the border cases, where the two cells overlap) gets no second weight from the upper one.
    int j = a.lo - c + 1;
    int k = a.hi - c + 1;
    bool hi0 = a.hi > a.lo + 1, hi1 = a.hi > a.lo;
    a.w = vec4(pv_cr_pick(w, j), pv_cr_pick(w, j + 1), hi0 ? pv_cr_pick(w, k) : 0.0f, hi1 ? pv_cr_pick(w, k + 1) : 0.0f);
    a.dw = vec4(pv_cr_pick(d, j), pv_cr_pick(d, j + 1), hi0 ? pv_cr_pick(d, k) : 0.0f, hi1 ? pv_cr_pick(d, k + 1) : 0.0f);
    return a;
}

// The stencil's cell q (0..7): bit 0 picks the upper neighbour along x, bit 1 along y, bit 2 along z.
PV_INLINE ivec3 pv_cubic_cell(pv_cr_axis ax, pv_cr_axis ay, pv_cr_axis az, int q) {
    return ivec3((q & 1) != 0 ? ax.hi : ax.lo, (q & 2) != 0 ? ay.hi : ay.lo, (q & 4) != 0 ? az.hi : az.lo);
}

PV_INLINE void pv_sample_clear(PV_OUT(pv_sample) s) {
    s.v = vec3(0.0f);
    s.w = vec3(0.0f);
    for (int i = 0; i < 3; ++i) { s.dv[i] = vec3(0.0f); s.dw[i] = vec3(0.0f); }
}

// Adds the weighted corners of the stencil's cell q (loaded into cd) to the sums in s. The Newton descent calls it
// from the loop that also loads its trilinear cells (pv_newton_from), so lavapipe runs the 8 stencil loads only on
// passes where some lane polishes.
PV_INLINE void pv_cubic_add(pv_cell cd, pv_cr_axis ax, pv_cr_axis ay, pv_cr_axis az, int q, PV_INOUT(pv_sample) s) {
    int qx = q & 1, qy = (q >> 1) & 1, qz = (q >> 2) & 1;
    float wx0 = ax.w[2 * qx], wx1 = ax.w[2 * qx + 1], dx0 = ax.dw[2 * qx], dx1 = ax.dw[2 * qx + 1];
    // The cell's 4 rows along x first (corner n and n + 1), then each row into the sums: half the products.
    for (int n = 0; n < 8; n += 2) {
        int iy = 2 * qy + ((n >> 1) & 1), iz = 2 * qz + ((n >> 2) & 1);
        float wy = ay.w[iy], wz = az.w[iz];
        float yz = wy * wz, dyz = ay.dw[iy] * wz, ydz = wy * az.dw[iz];
        vec3 rv = cd.v[n] * wx0 + cd.v[n + 1] * wx1, rdv = cd.v[n] * dx0 + cd.v[n + 1] * dx1;
        vec3 rw = cd.w[n] * wx0 + cd.w[n + 1] * wx1, rdw = cd.w[n] * dx0 + cd.w[n + 1] * dx1;
        s.v += rv * yz;
        s.w += rw * yz;
        s.dv[0] += rdv * yz; s.dw[0] += rdw * yz;
        s.dv[1] += rv * dyz; s.dw[1] += rw * dyz;
        s.dv[2] += rv * ydz; s.dw[2] += rw * ydz;
    }
}

// The sums into v, w (times w_unit) and derivatives per world unit.
PV_INLINE void pv_cubic_finish(vec3 inv_spacing, float w_unit, PV_INOUT(pv_sample) s) {
    // w_unit is a power of two, so scaling the sums is the same as scaling every node first.
    s.w *= w_unit;
    for (int i = 0; i < 3; ++i) {
        s.dv[i] *= inv_spacing[i];
        s.dw[i] *= inv_spacing[i] * w_unit;
    }
}

// v, w (times w_unit) and their derivatives (per world unit through inv_spacing) at local coordinates t of cell c of
// a lattice with `dims` nodes, by tricubic Catmull-Rom; false where a source lacks one of the 8 cells. t may leave
// [0, 1] a little: the cell's polynomial continues smoothly (the explicit extraction polishes in one face's cell).
PV_INLINE bool pv_cubic_sample_cell(pv_field_t field, ivec3 dims, ivec3 c, vec3 t, vec3 inv_spacing, float w_unit,
                                    PV_OUT(pv_sample) s) {
    pv_sample_clear(s);
    pv_cr_axis ax = pv_cr_axis_weights(c.x, dims.x, t.x);
    pv_cr_axis ay = pv_cr_axis_weights(c.y, dims.y, t.y);
    pv_cr_axis az = pv_cr_axis_weights(c.z, dims.z, t.z);
    for (int q = 0; q < 8; ++q) {
        pv_cell cd = pv_load_cell(field, pv_cubic_cell(ax, ay, az, q));
        if (cd.ok == 0 || !pv_cell_fluid(cd)) return false;
        pv_cubic_add(cd, ax, ay, az, q, s);
    }
    pv_cubic_finish(inv_spacing, w_unit, s);
    return true;
}

// The same at world point x; false outside the lattice too (beyond the margin Newton may extrapolate into).
PV_INLINE bool pv_cubic_sample(pv_field_t field, pv_grid g, vec3 x, float w_unit, PV_OUT(pv_sample) s) {
    ivec3 c;
    vec3 t;
    bool inside = pv_locate_near(g, x, c, t);
    bool ok = pv_cubic_sample_cell(field, g.dims, c, t, g.inv_spacing, w_unit, s);
    return inside && ok;
}

#endif  // PV_CUBIC_H
