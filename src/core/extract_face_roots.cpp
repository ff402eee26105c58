// Face roots by de Casteljau subdivision of the kernel's Bernstein patches, polished by Gauss-Newton on the face.
#include "core/extract_face_roots.h"

#include <algorithm>
#include <cmath>

#include "core/extract.h"

namespace pv {
namespace extract {

namespace {

// Two candidates are one root found twice (by neighbouring sub-patches, or by the faces that share an edge) when
// they lie within the sum of their uncertainties: kMergeFactor times the float noise (or the residual, where
// Gauss-Newton stalled above it) over the smallest singular value of grad f on the face, in voxels, clamped.
// Well-conditioned roots get ~1e-5 voxel, far below the voxel that separates crossings of a line.
const double kMergeFactor = 4;
const double kFloatNoise = 1e-7;  // relative noise of f = v x w from the kernel's float evaluation, times |v| |w|
const double kMergeMax = 0.05;
// How far Gauss-Newton may follow the bilinear extension beyond the face while it converges.
const double kReach = 0.05;
// grad f on the face counts as rank-deficient below this relative Gram determinant (a line within ~1e-6 rad of
// the face plane, or a zero set that is a curve).
const double kSingular = 1e-12;
// Where |v| |w| is far below rms|v| rms|w| a whole face can pass the tolerance; a few levels first keep two roots
// more than 1/8 voxel apart from being taken for one.
const int kMinDepth = 3;
// A guard on the work per face (the singular test already stops most faces whose zero set is a curve).
const int kPatchBudget = 1 << 16;
// The furthest one step of the cubic polish may move a root, in voxels: the two reconstructions differ by far less.
const double kPolishReach = 0.25;

// The bi-quadratic patch over a sub-square, in double so deep levels keep the signs the hull test reads.
struct Patch {
    double b[9][3];
};

Patch toPatch(const pvk::pv_face_bez& p) {
    Patch q;
    for (int n = 0; n < 9; ++n)
        for (int c = 0; c < 3; ++c) q.b[n][c] = p.b[n][c];
    return q;
}

// Rounding to float keeps every sign (a value that underflows to 0 only makes the test more conservative).
pvk::pv_face_bez toBez(const Patch& q) {
    pvk::pv_face_bez p;
    for (int n = 0; n < 9; ++n) p.b[n] = pvk::vec3(float(q.b[n][0]), float(q.b[n][1]), float(q.b[n][2]));
    return p;
}

// de Casteljau at 1/2 of a quadratic: (b0, b1, b2) -> (b0, l1, m), (m, r1, b2).
inline void split3(const double* b0, const double* b1, const double* b2, double* lo, double* hi) {
    // lo and hi hold 3 control points x 3 components each.
    for (int c = 0; c < 3; ++c) {
        double l1 = 0.5 * (b0[c] + b1[c]), r1 = 0.5 * (b1[c] + b2[c]), m = 0.5 * (l1 + r1);
        lo[c] = b0[c]; lo[3 + c] = l1; lo[6 + c] = m;
        hi[c] = m; hi[3 + c] = r1; hi[6 + c] = b2[c];
    }
}

// The four quarter patches, child index cu + 2 cv.
void subdivide(const Patch& p, Patch out[4]) {
    Patch half[2];  // split in u: rows j fixed
    for (int j = 0; j < 3; ++j) {
        double lo[9], hi[9];
        split3(p.b[3 * j], p.b[3 * j + 1], p.b[3 * j + 2], lo, hi);
        for (int i = 0; i < 3; ++i)
            for (int c = 0; c < 3; ++c) {
                half[0].b[i + 3 * j][c] = lo[3 * i + c];
                half[1].b[i + 3 * j][c] = hi[3 * i + c];
            }
    }
    for (int cu = 0; cu < 2; ++cu)
        for (int i = 0; i < 3; ++i) {  // then in v: columns i fixed
            double lo[9], hi[9];
            const Patch& h = half[cu];
            split3(h.b[i], h.b[i + 3], h.b[i + 6], lo, hi);
            for (int j = 0; j < 3; ++j)
                for (int c = 0; c < 3; ++c) {
                    out[cu].b[i + 3 * j][c] = lo[3 * j + c];
                    out[cu + 2].b[i + 3 * j][c] = hi[3 * j + c];
                }
        }
}

// f at a face point and its 3x2 Jacobian in face coordinates, reduced to the Gram entries Gauss-Newton needs.
struct FaceLinearization {
    double aa = 0, ab = 0, bb = 0, af = 0, bf = 0, vw = 0;

    FaceLinearization(const FaceEval& fe, double u, double v) : FaceLinearization(fe, fe.sampleVoxel(u, v)) {}
    FaceLinearization(const FaceEval& fe, const pvk::pv_sample& s) {
        pvk::pv_fgrad d = pvk::pv_cross_jacobian(s);
        for (int k = 0; k < 3; ++k) {
            double a = d.g[k][fe.ua()], b = d.g[k][fe.va()], f = d.f[k];
            aa += a * a; ab += a * b; bb += b * b; af += a * f; bf += b * f;
        }
        vw = double(pvk::length(s.v)) * double(pvk::length(s.w));
    }
    double det() const { return aa * bb - ab * ab; }
    bool singular() const { return !(det() > kSingular * aa * bb); }
    // The smallest singular value of the Jacobian, from the eigenvalues of its Gram matrix.
    double sigmaMin() const {
        double mean = 0.5 * (aa + bb), dev = std::sqrt(0.25 * (aa - bb) * (aa - bb) + ab * ab);
        return std::sqrt(std::max(det() / (mean + dev), 0.0));
    }
};

enum class Polish { Root, Outside, Singular };

// A few Gauss-Newton steps on the 3x2 system f(u, v) = 0 of the face, to float exactness; `radius` gets the
// root's positional uncertainty. Outside: the root lies across the face's edge by more than that, and the
// neighbouring face owns it. Singular: grad f restricted to the face has rank < 2, so f vanishes along a curve
// through the point (a PV surface, e.g. v3 = w3 = 0), not at a crossing.
Polish polish(const FaceEval& fe, double& u, double& v, double& fn, double& radius) {
    fn = fe.fnorm(u, v);
    for (int it = 0; it < 6; ++it) {
        FaceLinearization g(fe, u, v);
        if (g.singular()) return Polish::Singular;
        double det = g.det();
        double du = -(g.bb * g.af - g.ab * g.bf) / det, dv = -(g.aa * g.bf - g.ab * g.af) / det;
        bool improved = false;
        for (int h = 0; h < 4 && !improved; ++h) {
            double un = u + du, vn = v + dv;
            if (un >= -kReach && un <= 1 + kReach && vn >= -kReach && vn <= 1 + kReach) {
                double fnn = fe.fnorm(un, vn);
                if (fnn < fn) { u = un; v = vn; fn = fnn; improved = true; }
            }
            du *= 0.5; dv *= 0.5;
        }
        if (!improved) break;  // at the float noise floor
    }
    FaceLinearization g(fe, u, v);
    if (g.singular()) return Polish::Singular;
    radius = std::clamp(kMergeFactor * std::max(fn, kFloatNoise * g.vw) / g.sigmaMin(), kMergeMin, kMergeMax);
    double out = std::max({-u, u - 1, -v, v - 1, 0.0});
    if (out > radius) return Polish::Outside;
    u = std::clamp(u, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0);
    fn = fe.fnorm(u, v);
    return Polish::Root;
}

}  // namespace

bool polishCubic(const FaceEval& fe, double& u, double& v, double& fn) {
    if (!fe.cubicOk()) return false;
    auto norm = [&](double a, double b) {
        pvk::pv_sample s = fe.cubicVoxel(a, b);
        return double(pvk::length(pvk::cross(s.v, s.w)));
    };
    fn = norm(u, v);
    for (int it = 0; it < 4; ++it) {
        FaceLinearization g(fe, fe.cubicVoxel(u, v));
        if (g.singular()) return true;
        double det = g.det();
        double du = -(g.bb * g.af - g.ab * g.bf) / det, dv = -(g.aa * g.bf - g.ab * g.af) / det;
        // The cubic root is within a small fraction of a voxel of the trilinear one; a long step is a wrong branch.
        if (!(std::abs(du) <= kPolishReach && std::abs(dv) <= kPolishReach)) return true;
        double fnn = norm(u + du, v + dv);
        if (!(fnn < fn)) return true;  // at the float noise floor
        u += du;
        v += dv;
        fn = fnn;
    }
    return true;
}

bool faceRoots(const DenseSource& src, const Dims& dims, const FaceId& f, int faceIndex, const pvk::pv_face_bez& bez,
               const ResidualScale& scale, const ExtractOptions& o, const Dims& offset, std::vector<Candidate>& out) {
    FaceEval fe(src, dims, f, scale.wUnit);
    struct Node {
        Patch p;
        double u0, v0, size;
        int depth;
    };
    std::vector<Node> stack;
    stack.push_back({toPatch(bez), 0.0, 0.0, 1.0, 0});
    double tol = o.tolerance * scale.fUnit;
    int visited = 0;
    while (!stack.empty() && visited < kPatchBudget) {
        Node nd = stack.back();
        stack.pop_back();
        ++visited;
        if (!pvk::pv_face_may_vanish(toBez(nd.p))) continue;
        double u = nd.u0 + 0.5 * nd.size, v = nd.v0 + 0.5 * nd.size;
        double fn = fe.fnorm(u, v);
        if ((fn >= tol || nd.depth < kMinDepth) && nd.depth < o.maxDepth) {
            Patch kids[4];
            subdivide(nd.p, kids);
            double hs = 0.5 * nd.size;
            for (int c = 3; c >= 0; --c) stack.push_back({kids[c], nd.u0 + hs * (c & 1), nd.v0 + hs * (c >> 1), hs, nd.depth + 1});
            continue;
        }
        // Close enough (or as deep as allowed): polish, and keep what meets the tolerance.
        double radius = kMergeMax;
        Polish pr = polish(fe, u, v, fn, radius);
        if (pr == Polish::Singular) return false;
        if (pr == Polish::Outside || fn >= tol) continue;
        Candidate c;
        c.p = {double(f.n[0] + offset[0]), double(f.n[1] + offset[1]), double(f.n[2] + offset[2])};  // whole lattice
        c.p[fe.ua()] += u;
        c.p[fe.va()] += v;
        c.residual = float(fn / scale.fUnit);
        c.radius = radius;
        c.face = faceIndex;
        out.push_back(c);
    }
    return stack.empty();  // false when the budget ran out: the face is degenerate in some other way
}

}  // namespace extract
}  // namespace pv
