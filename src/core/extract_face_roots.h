// Face roots of the explicit extraction: the roots of f = v x w on one face, by subdivision and Gauss-Newton.
#pragma once
#include <array>
#include <vector>

#include "core/dense_source.h"
#include "core/grid.h"
#include "core/kernel.h"

namespace pv {

struct ExtractOptions;

namespace extract {

// The smallest merge radius a root gets, in voxels (see kMergeFactor in extract_face_roots.cpp).
const double kMergeMin = 1e-6;

// The in-face axes in faceCorners' (u, v) order.
inline void faceAxes(int axis, int& ua, int& va) {
    ua = axis == 0 ? 1 : 0;
    va = axis == 2 ? 1 : 2;
}

struct FaceId {
    int axis;
    int n[3];  // the face's lowest node
};


// A root on one face, before merging: where, how well, and on which face it was found.
struct Candidate {
    std::array<double, 3> p;  // voxel coordinates
    float residual;
    double radius;            // positional uncertainty, voxels
    int face;                 // index into the kept-face list
};

// Evaluates v and w on one face through the kernel's trilinear sampling of an adjacent cell, with the normal
// coordinate pinned to that face: there the trilinear weights reduce exactly to the face's bilinear ones.
class FaceEval {
public:
    // w is scaled by wUnit as the kernel's Newton descent scales it (see pv_newton_params).
    FaceEval(const DenseSource& src, const Dims& dims, const FaceId& f, float wUnit)
        : src_(&src), dims_(dims[0], dims[1], dims[2]), wUnit_(wUnit), axis_(f.axis) {
        faceAxes(f.axis, ua_, va_);
        int c[3] = {f.n[0], f.n[1], f.n[2]};
        tn_ = 0.f;
        if (c[axis_] >= dims[axis_] - 1) { c[axis_] -= 1; tn_ = 1.f; }  // the top face of the last cell
        cell_ = pvk::ivec3(c[0], c[1], c[2]);
        data_ = src.cell(cell_);
        // Beside a cell that is no fluid (README, "Solids"), the cell on the face's other side, whose J is defined.
        if (!pvk::pv_cell_fluid(data_) && tn_ == 0.f && c[axis_] > 0) {
            c[axis_] -= 1;
            const pvk::pv_cell below = src.cell(pvk::ivec3(c[0], c[1], c[2]));
            if (pvk::pv_cell_fluid(below)) {
                cell_ = pvk::ivec3(c[0], c[1], c[2]);
                data_ = below;
                tn_ = 1.f;
            }
        }
        for (int n = 0; n < 8; ++n) data_.w[n] *= wUnit;
    }

    pvk::vec3 local(double u, double v) const {
        pvk::vec3 t;
        t[axis_] = tn_;
        t[ua_] = float(u);
        t[va_] = float(v);
        return t;
    }

    // v, w and derivatives per unit of the cell's local coordinates, which are voxels.
    pvk::pv_sample sampleVoxel(double u, double v) const {
        return pvk::pv_trilinear(data_, local(u, v), pvk::vec3(1.f));
    }
    pvk::pv_sample sampleWorld(double u, double v, pvk::vec3 invSpacing) const {
        return pvk::pv_trilinear(data_, local(u, v), invSpacing);
    }
    double fnorm(double u, double v) const {
        pvk::pv_sample s = sampleVoxel(u, v);
        return pvk::length(pvk::cross(s.v, s.w));
    }
    // The tricubic Catmull-Rom reconstruction (shaders/pv_cubic.h) in the same cell and coordinates: its polynomial
    // continues smoothly a little beyond the face, where a polished root may lie. Per voxel, or per world unit.
    pvk::pv_sample cubicVoxel(double u, double v) const { return cubic(u, v, pvk::vec3(1.f)); }
    pvk::pv_sample cubicWorld(double u, double v, pvk::vec3 invSpacing) const { return cubic(u, v, invSpacing); }
    // Whether every cell of the cubic stencil holds flow (beside a solid it does not: README, "Solids").
    bool cubicOk() const {
        pvk::pv_sample s;
        return pvk::pv_cubic_sample_cell(src_, dims_, cell_, local(0.5, 0.5), pvk::vec3(1.f), wUnit_, s);
    }
    int ua() const { return ua_; }
    int va() const { return va_; }

private:
    pvk::pv_sample cubic(double u, double v, pvk::vec3 invSpacing) const {
        pvk::pv_sample s;
        pvk::pv_cubic_sample_cell(src_, dims_, cell_, local(u, v), invSpacing, wUnit_, s);
        return s;
    }

    const DenseSource* src_;
    pvk::ivec3 dims_;
    float wUnit_;
    int axis_, ua_, va_;
    float tn_;
    pvk::ivec3 cell_;
    pvk::pv_cell data_;
};


// The residual's unit on a face whose w is scaled by wUnit: |f| / fUnit is the relative residual
// |v x w| / (rms|v| rms|w|), in any units of v.
struct ResidualScale {
    float wUnit = 1;
    double fUnit = 1;
    explicit ResidualScale(double fScale) {
        pvk::pv_newton_params np;
        setResidualScale(np, fScale);
        wUnit = np.w_unit;
        fUnit = np.f_scale;
    }
};

// All roots of one face: depth-first subdivision, culling quarters by the kernel's hull test. Returns false, early,
// for a degenerate face, where f vanishes along a curve or an area: subdividing along the whole zero set would
// cost ~1/tolerance points per face, and they would belong to a PV surface, not to a line.
bool faceRoots(const DenseSource& src, const Dims& dims, const FaceId& f, int faceIndex, const pvk::pv_face_bez& bez,
               const ResidualScale& scale, const ExtractOptions& o, const Dims& offset, std::vector<Candidate>& out);

// Moves a face root (u, v) onto the tricubic reconstruction's root in the face's plane: Gauss-Newton on the 3x2
// system, from the trilinear root, which lies a small fraction of a voxel away; fn gets |f| there (w scaled by the
// FaceEval's wUnit). Keeps (u, v) where the cubic system is singular or no step lowers |f|; false (and (u, v) kept)
// where the stencil lacks flow.
bool polishCubic(const FaceEval& fe, double& u, double& v, double& fn);

}  // namespace extract
}  // namespace pv
