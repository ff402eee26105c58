// Explicit PV lines: face roots on every kept face, merged into points, classified by J and chained into lines.
#include "core/extract.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>

#include "core/cancel.h"
#include "core/dense_source.h"
#include "core/error.h"
#include "core/extract_chain.h"
#include "core/extract_clusters.h"
#include "core/extract_face_roots.h"
#include "core/kernel.h"

namespace pv {

using extract::Candidate;
using extract::FaceEval;
using extract::FaceId;
using extract::FacePoint;

namespace {

// A part must lie inside its whole lattice, on the same spacing, with its owned box inside both.
void checkPart(const ExtractPart& p, const Lattice& L) {
    for (int a = 0; a < 3; ++a) {
        if (p.offset[a] < 0 || p.offset[a] + L.dims[a] > p.whole.dims[a] || p.whole.spacing[a] != L.spacing[a])
            throw Error("extract: the part does not lie on its whole lattice");
        if (p.ownedLo[a] < p.offset[a] || p.ownedHi[a] > p.offset[a] + L.dims[a] - 1 || p.ownedLo[a] > p.ownedHi[a])
            throw Error("extract: the owned cells of a part must lie inside its field set");
    }
}

}  // namespace

void checkTolerance(double tolerance) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", tolerance);
    if (!(tolerance > 0 && std::isfinite(tolerance)))
        throw Error(std::string("--tolerance must be positive and finite, got ") + got);
    if (tolerance < kMinTolerance)
        throw Error(std::string("--tolerance ") + got + " is below 1e-07, float32's resolution (v x w is evaluated in "
                    "float32, so smaller residuals are rounding): use 1e-07 or more");
}

bool isCubicReconstruction(const std::string& name) {
    if (name == kReconstructions[1]) return true;
    if (name == kReconstructions[0]) return false;
    throw Error(std::string("reconstruction must be ") + kReconstructions[0] + " or " + kReconstructions[1] + ", got '" +
                name.substr(0, 40) + "'");
}

ExtractResult extractLines(const FieldSet& fs, const FaceFlags& faces, const ExtractOptions& o) {
    const Lattice& L = fs.v.lattice;
    const Dims& dims = L.dims;
    if (fs.v.components != 3 || fs.w.components != 3 || !fs.w.lattice.sameAs(L))
        throw Error("extract needs 3-component v and w on one lattice");
    if (faces.dims != dims) throw Error("extract: the face flags were computed for another lattice");
    checkTolerance(o.tolerance);
    if (o.maxDepth < 0) throw Error("extract: maxDepth must be >= 0");
    const Dims off = o.part ? o.part->offset : Dims{0, 0, 0};
    const Lattice& W = o.part ? o.part->whole : L;  // where the points are placed
    if (o.part) checkPart(*o.part, L);
    // Which cells and faces this call owns, in whole-lattice indices (all of them without a part).
    auto ownsCellAt = [&](int i, int j, int k) {
        if (!o.part) return true;
        const int c[3] = {i + off[0], j + off[1], k + off[2]};
        for (int a = 0; a < 3; ++a)
            if (c[a] < o.part->ownedLo[a] || c[a] >= o.part->ownedHi[a]) return false;
        return true;
    };
    auto ownsFace = [&](const FaceId& f) {
        int c[3] = {f.n[0], f.n[1], f.n[2]};
        if (c[f.axis] + off[f.axis] == W.dims[f.axis] - 1) c[f.axis] -= 1;  // a top face of the whole lattice
        return ownsCellAt(c[0], c[1], c[2]);
    };

    ExtractResult r;
    std::vector<FaceId> kept;
    for (int a = 0; a < 3; ++a) {
        int hi[3] = {a == 0 ? dims[0] : dims[0] - 1, a == 1 ? dims[1] : dims[1] - 1, a == 2 ? dims[2] : dims[2] - 1};
        for (int k = 0; k < hi[2]; ++k) {
            checkCancelled();
            for (int j = 0; j < hi[1]; ++j)
                for (int i = 0; i < hi[0]; ++i) {
                    const FaceId id{a, {i, j, k}};
                    const bool owned = ownsFace(id);
                    r.facesTested += owned;
                    if (faces.mayVanish(a, i, j, k)) {
                        kept.push_back(id);
                        r.facesKept += owned;
                    }
                }
        }
    }

    DenseSource src(fs, nullptr);
    const extract::ResidualScale scale(fs.fScale);
    std::vector<std::vector<Candidate>> perFace(kept.size());
    std::vector<std::uint8_t> degenerate(kept.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, kept.size(), 16), [&](const tbb::blocked_range<std::size_t>& rg) {
        checkCancelled();
        for (std::size_t f = rg.begin(); f != rg.end(); ++f) {
            pvk::vec3 v[4], w[4];
            const FaceId& id = kept[f];
            faceCorners(fs, id.axis, id.n[0], id.n[1], id.n[2], v, w);
            if (!extract::faceRoots(src, dims, id, int(f), pvk::pv_face_control_points(v, w), scale, o, off, perFace[f])) {
                degenerate[f] = 1;
                perFace[f].clear();
            }
        }
    });
    std::vector<Candidate> cands;
    for (auto& pf : perFace) cands.insert(cands.end(), pf.begin(), pf.end());
    perFace.clear();
    for (std::size_t f = 0; f < kept.size(); ++f) r.facesDegenerate += degenerate[f] && ownsFace(kept[f]);

    int clusters = 0;
    std::vector<int> cluster = extract::mergeCandidates(cands, clusters);
    // The best-converged member stands for its cluster.
    std::vector<int> rep(clusters, -1);
    for (std::size_t i = 0; i < cands.size(); ++i) {
        int& b = rep[cluster[i]];
        if (b < 0 || cands[i].residual < cands[b].residual) b = int(i);
    }

    const pvk::vec3 invSpacing = src.grid().inv_spacing;
    std::vector<FacePoint> pts(clusters);
    tbb::parallel_for(0, clusters, [&](int c) {
        const Candidate& cd = cands[rep[c]];
        const FaceId& id = kept[cd.face];
        FaceEval fe(src, dims, id, scale.wUnit);
        double u = cd.p[fe.ua()] - (id.n[fe.ua()] + off[fe.ua()]), v = cd.p[fe.va()] - (id.n[fe.va()] + off[fe.va()]);
        FacePoint& fp = pts[c];
        fp.p = cd.p;
        fp.at = cd.p;
        fp.residual = cd.residual;
        const pvk::pv_sample lin = fe.sampleVoxel(u, v);
        const pvk::pv_fgrad linGrad = pvk::pv_cross_jacobian(lin);
        fp.tangent = pvk::pv_tangent(linGrad);
        pvk::pv_sample s = fe.sampleWorld(u, v, invSpacing);
        // A written point's cubic stencil reaches two nodes past its face, which a part's margin holds. A polish that
        // leaves the face has found where the cubic line crosses a neighbouring face, which this root does not
        // stand for (and a distributed extraction's owner of the point is its face's cell): the point stays. So it
        // does where grad f is near rank 1 (pv_line_rank below PV_TANGENT_RANK, as the renderer draws a sphere
        // there): the two reconstructions' roots then lie far apart, and the polish lands wherever rounding puts it
        // (v -> c v moved 2% of the tornado's points by more than 0.01 voxel), and beside a solid, whose cells the
        // stencil would read.
        double pu = u, pv = v, fn = 0;
        const bool polish = o.cubic && pvk::pv_line_rank(lin, linGrad) >= pvk::PV_TANGENT_RANK;
        if (polish && extract::polishCubic(fe, pu, pv, fn) && pu >= 0 && pu <= 1 && pv >= 0 && pv <= 1) {
            fp.at[fe.ua()] += pu - u;
            fp.at[fe.va()] += pv - v;
            fp.residual = float(fn / scale.fUnit);
            s = fe.cubicWorld(pu, pv, invSpacing);
        }
        float swirl = 0;
        fp.cls = pvk::pv_classify(s.dv[0], s.dv[1], s.dv[2], swirl) == pvk::PV_CLASS_CORE ? 1 : 0;
        fp.swirl = float(double(swirl) * fs.vUnit);  // in the input's units (the fields are normalised)
    });
    std::vector<char> ownsPoint(pts.size());
    for (int c = 0; c < clusters; ++c) {
        ownsPoint[std::size_t(c)] = ownsFace(kept[cands[rep[c]].face]);
        r.facePoints += ownsPoint[std::size_t(c)];
    }

    // Each face point lies in the cells on both sides of every face that found it (a cluster on a cell edge
    // was found by the faces meeting there, so it joins all their cells).
    // No line runs through a cell with a corner that is no fluid (README, "Solids"): it ends on the fluid's face.
    const std::size_t cx = std::size_t(dims[0] - 1), cy = std::size_t(dims[1] - 1);
    const FieldBox vb = FieldBox::of(fs.v), wb = FieldBox::of(fs.w);
    std::vector<std::pair<std::size_t, int>> cellOf;
    for (std::size_t i = 0; i < cands.size(); ++i) {
        const FaceId& id = kept[cands[i].face];
        for (int side = -1; side <= 0; ++side) {
            int c[3] = {id.n[0], id.n[1], id.n[2]};
            c[id.axis] += side;
            if (c[id.axis] < 0 || c[id.axis] > dims[id.axis] - 2) continue;
            if (!cellFluid(vb, wb, c[0], c[1], c[2])) continue;
            cellOf.push_back({(std::size_t(c[2]) * cy + std::size_t(c[1])) * cx + std::size_t(c[0]), cluster[i]});
        }
    }
    auto ownsCell = [&](std::size_t cell) {
        return ownsCellAt(int(cell % cx), int(cell / cx % cy), int(cell / cx / cy));
    };
    r.lines = extract::walk(pts, extract::linkCells(pts, cellOf), W, ownsCell, ownsPoint);
    return r;
}

}  // namespace pv
