// Face roots by de Casteljau subdivision of the kernel's Bernstein patches, merged, classified and chained into lines.
#include "core/extract.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "core/dense_source.h"
#include "core/error.h"
#include "core/kernel.h"

namespace pv {

namespace {

// Two candidates are one root found twice (by neighbouring sub-patches, or by the faces that share an edge) when
// they lie within the sum of their uncertainties: kMergeFactor times the float noise (or the residual, where
// Gauss-Newton stalled above it) over the smallest singular value of grad f on the face, in voxels, clamped.
// Well-conditioned roots get ~1e-5 voxel, far below the voxel that separates crossings of a line.
const double kMergeFactor = 4;
const double kFloatNoise = 1e-7;  // relative noise of f = v x w from the kernel's float evaluation, times |v| |w|
const double kMergeMin = 1e-6;
const double kMergeMax = 0.05;
// How far Gauss-Newton may follow the bilinear extension beyond the face while it converges.
const double kReach = 0.05;
// grad f on the face counts as rank-deficient below this relative Gram determinant (a line within ~1e-6 rad of
// the face plane, or a zero set that is a curve).
const double kSingular = 1e-12;
// Where |v| |w| is far below fScale a whole face can pass the tolerance; a few levels first keep two roots
// more than 1/8 voxel apart from being taken for one.
const int kMinDepth = 3;
// A guard on the work per face (the singular test already stops most faces whose zero set is a curve).
const int kPatchBudget = 1 << 16;

// The in-face axes in faceCorners' (u, v) order.
inline void faceAxes(int axis, int& ua, int& va) {
    ua = axis == 0 ? 1 : 0;
    va = axis == 2 ? 1 : 2;
}

struct FaceId {
    int axis;
    int n[3];  // the face's lowest node
};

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
    FaceEval(const DenseSource& src, const Dims& dims, const FaceId& f) : axis_(f.axis) {
        faceAxes(f.axis, ua_, va_);
        int c[3] = {f.n[0], f.n[1], f.n[2]};
        tn_ = 0.f;
        if (c[axis_] >= dims[axis_] - 1) { c[axis_] -= 1; tn_ = 1.f; }  // the top face of the last cell
        cell_ = pvk::ivec3(c[0], c[1], c[2]);
        data_ = src.cell(cell_);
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
    int ua() const { return ua_; }
    int va() const { return va_; }

private:
    int axis_, ua_, va_;
    float tn_;
    pvk::ivec3 cell_;
    pvk::pv_cell data_;
};

// f at a face point and its 3x2 Jacobian in face coordinates, reduced to the Gram entries Gauss-Newton needs.
struct FaceLinearization {
    double aa = 0, ab = 0, bb = 0, af = 0, bf = 0, vw = 0;

    FaceLinearization(const FaceEval& fe, double u, double v) {
        pvk::pv_sample s = fe.sampleVoxel(u, v);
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

// All roots of one face: depth-first subdivision, culling quarters by the kernel's hull test. Returns false, early,
// for a degenerate face, where f vanishes along a curve or an area: subdividing along the whole zero set would
// cost ~1/tolerance points per face, and they would belong to a PV surface, not to a line.
bool faceRoots(const DenseSource& src, const Dims& dims, const FaceId& f, int faceIndex, const pvk::pv_face_bez& bez,
               double fScale, const ExtractOptions& o, const Dims& offset, std::vector<Candidate>& out) {
    FaceEval fe(src, dims, f);
    struct Node {
        Patch p;
        double u0, v0, size;
        int depth;
    };
    std::vector<Node> stack;
    stack.push_back({toPatch(bez), 0.0, 0.0, 1.0, 0});
    double tol = o.tolerance * fScale;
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
        c.residual = float(fn / fScale);
        c.radius = radius;
        c.face = faceIndex;
        out.push_back(c);
    }
    return stack.empty();  // false when the budget ran out: the face is degenerate in some other way
}

// Union-find over candidates: clusters of one root each.
struct DisjointSets {
    std::vector<int> parent;
    explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(int a, int b) {
        a = find(a); b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

struct BucketKey {
    std::int64_t x, y, z;
    bool operator==(const BucketKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct BucketHash {
    std::size_t operator()(const BucketKey& k) const {
        std::uint64_t h = std::uint64_t(k.x) * 0x9E3779B97F4A7C15ull;
        h ^= std::uint64_t(k.y) * 0xC2B2AE3D27D4EB4Full + (h >> 29);
        h ^= std::uint64_t(k.z) * 0x165667B19E3779F9ull + (h >> 31);
        return std::size_t(h);
    }
};

// Cluster index per candidate (clusters numbered in order of their first candidate).
std::vector<int> mergeCandidates(const std::vector<Candidate>& cands, int& clusterCount) {
    DisjointSets ds(cands.size());
    // Buckets as wide as the largest merge distance, so every merge partner is in a neighbouring bucket.
    double bucket = 2 * kMergeMin;
    for (const Candidate& c : cands) bucket = std::max(bucket, 2 * c.radius);
    std::unordered_map<BucketKey, std::vector<int>, BucketHash> buckets;
    auto keyOf = [bucket](const std::array<double, 3>& p) {
        return BucketKey{std::int64_t(std::floor(p[0] / bucket)), std::int64_t(std::floor(p[1] / bucket)),
                         std::int64_t(std::floor(p[2] / bucket))};
    };
    for (std::size_t i = 0; i < cands.size(); ++i) buckets[keyOf(cands[i].p)].push_back(int(i));
    for (std::size_t i = 0; i < cands.size(); ++i) {
        BucketKey k = keyOf(cands[i].p);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto it = buckets.find({k.x + dx, k.y + dy, k.z + dz});
                    if (it == buckets.end()) continue;
                    for (int j : it->second) {
                        if (j <= int(i)) continue;
                        double d2 = 0;
                        for (int a = 0; a < 3; ++a) d2 += (cands[i].p[a] - cands[j].p[a]) * (cands[i].p[a] - cands[j].p[a]);
                        double r = cands[i].radius + cands[j].radius;
                        if (d2 <= r * r) ds.unite(int(i), j);
                    }
                }
    }
    std::vector<int> cluster(cands.size(), -1), rootCluster(cands.size(), -1);
    clusterCount = 0;
    for (std::size_t i = 0; i < cands.size(); ++i) {
        int r = ds.find(int(i));
        if (rootCluster[r] < 0) rootCluster[r] = clusterCount++;
        cluster[i] = rootCluster[r];
    }
    return cluster;
}

// A merged face point with everything the chaining and the output need.
struct FacePoint {
    std::array<double, 3> p;   // voxel coordinates
    pvk::vec3 tangent;         // unit, voxel coordinates; zero where the line direction is undefined
    int cls;
    float swirl, residual;
};

struct Link {
    int a, b;
    double score;
    std::size_t cell;  // the cell the segment runs through
};

// How well the segment a-b continues the line: tangent agreement at both ends, and short segments preferred.
double linkScore(const FacePoint& a, const FacePoint& b) {
    double d[3], len = 0;
    for (int k = 0; k < 3; ++k) { d[k] = b.p[k] - a.p[k]; len += d[k] * d[k]; }
    len = std::sqrt(len);
    if (len <= 0) return -1;
    double ta = 0, tb = 0;
    for (int k = 0; k < 3; ++k) { ta += a.tangent[k] * d[k] / len; tb += b.tangent[k] * d[k] / len; }
    return 0.5 * (std::abs(ta) + std::abs(tb)) - 0.25 * len / std::sqrt(3.0);
}

// Pairs the points in each cell: two are joined; more are matched greedily by linkScore.
std::vector<Link> linkCells(const std::vector<FacePoint>& pts, std::vector<std::pair<std::size_t, int>>& cellOf) {
    std::sort(cellOf.begin(), cellOf.end());
    cellOf.erase(std::unique(cellOf.begin(), cellOf.end()), cellOf.end());
    std::vector<Link> links;
    for (std::size_t s = 0; s < cellOf.size();) {
        std::size_t e = s;
        while (e < cellOf.size() && cellOf[e].first == cellOf[s].first) ++e;
        std::size_t n = e - s;
        if (n == 2) {
            int a = cellOf[s].second, b = cellOf[s + 1].second;
            links.push_back({a, b, linkScore(pts[a], pts[b]), cellOf[s].first});
        } else if (n > 2) {
            std::vector<Link> cand;
            for (std::size_t i = s; i < e; ++i)
                for (std::size_t j = i + 1; j < e; ++j) {
                    int a = cellOf[i].second, b = cellOf[j].second;
                    cand.push_back({a, b, linkScore(pts[a], pts[b]), cellOf[s].first});
                }
            std::stable_sort(cand.begin(), cand.end(), [](const Link& x, const Link& y) { return x.score > y.score; });
            std::vector<int> used;
            for (const Link& l : cand) {
                if (std::find(used.begin(), used.end(), l.a) != used.end() ||
                    std::find(used.begin(), used.end(), l.b) != used.end())
                    continue;
                links.push_back(l);
                used.push_back(l.a);
                used.push_back(l.b);
            }
        }
        s = e;
    }
    return links;
}

// Walks the link graph (degree <= 2) into polylines: open chains from their ends first, then the loops. Only links
// in cells `ownsCell` accepts are walked (all, outside a part), after pruning, which weighs every link; a point left
// without any link is a line of its own where `ownsPoint` says so.
template <class OwnsCell>
std::vector<PolyLine> walk(const std::vector<FacePoint>& pts, std::vector<Link> links, const Lattice& L,
                           OwnsCell ownsCell, const std::vector<char>& ownsPoint) {
    // A point on a cell edge or corner can collect more than two links; keep the two that fit the line best.
    std::stable_sort(links.begin(), links.end(), [](const Link& x, const Link& y) { return x.score > y.score; });
    std::vector<std::vector<int>> adj(pts.size());
    std::vector<Link> kept;
    for (const Link& l : links) {
        if (adj[l.a].size() >= 2 || adj[l.b].size() >= 2) continue;
        adj[l.a].push_back(int(kept.size()));
        adj[l.b].push_back(int(kept.size()));
        kept.push_back(l);
    }
    std::vector<char> linked(pts.size(), 0);
    for (const Link& l : kept) linked[l.a] = linked[l.b] = 1;
    kept.erase(std::remove_if(kept.begin(), kept.end(), [&](const Link& l) { return !ownsCell(l.cell); }), kept.end());
    for (auto& a : adj) a.clear();
    for (std::size_t li = 0; li < kept.size(); ++li) {
        adj[kept[li].a].push_back(int(li));
        adj[kept[li].b].push_back(int(li));
    }
    std::vector<char> usedLink(kept.size(), 0), seen(pts.size(), 0);
    std::vector<PolyLine> lines;
    auto emit = [&](int start) {
        PolyLine pl;
        int cur = start;
        while (true) {
            seen[cur] = 1;
            const FacePoint& fp = pts[cur];
            pl.points.push_back(L.world(fp.p[0], fp.p[1], fp.p[2]));
            pl.cls.push_back(fp.cls);
            pl.swirl.push_back(fp.swirl);
            pl.residual.push_back(fp.residual);
            int next = -1;
            for (int li : adj[cur])
                if (!usedLink[li]) {
                    usedLink[li] = 1;
                    next = kept[li].a == cur ? kept[li].b : kept[li].a;
                    break;
                }
            if (next < 0) break;
            if (next == start) { pl.closed = true; break; }
            cur = next;
        }
        lines.push_back(std::move(pl));
    };
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (!seen[i] && (adj[i].size() == 1 || (!linked[i] && ownsPoint[i]))) emit(int(i));
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (!seen[i] && !adj[i].empty()) emit(int(i));
    return lines;
}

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

ExtractResult extractLines(const FieldSet& fs, const FaceFlags& faces, const ExtractOptions& o) {
    const Lattice& L = fs.v.lattice;
    const Dims& dims = L.dims;
    if (fs.v.components != 3 || fs.w.components != 3 || !fs.w.lattice.sameAs(L))
        throw Error("extract needs 3-component v and w on one lattice");
    if (faces.dims != dims) throw Error("extract: the face flags were computed for another lattice");
    if (!(o.tolerance > 0) || o.maxDepth < 0) throw Error("extract: tolerance must be positive and maxDepth >= 0");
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
        for (int k = 0; k < hi[2]; ++k)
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

    DenseSource src(fs, nullptr);
    std::vector<std::vector<Candidate>> perFace(kept.size());
    std::vector<std::uint8_t> degenerate(kept.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, kept.size(), 16), [&](const tbb::blocked_range<std::size_t>& rg) {
        for (std::size_t f = rg.begin(); f != rg.end(); ++f) {
            pvk::vec3 v[4], w[4];
            const FaceId& id = kept[f];
            faceCorners(fs, id.axis, id.n[0], id.n[1], id.n[2], v, w);
            if (!faceRoots(src, dims, id, int(f), pvk::pv_face_control_points(v, w), fs.fScale, o, off, perFace[f])) {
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
    std::vector<int> cluster = mergeCandidates(cands, clusters);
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
        FaceEval fe(src, dims, id);
        double u = cd.p[fe.ua()] - (id.n[fe.ua()] + off[fe.ua()]), v = cd.p[fe.va()] - (id.n[fe.va()] + off[fe.va()]);
        FacePoint& fp = pts[c];
        fp.p = cd.p;
        fp.residual = cd.residual;
        fp.tangent = pvk::pv_tangent(pvk::pv_cross_jacobian(fe.sampleVoxel(u, v)));
        pvk::pv_sample s = fe.sampleWorld(u, v, invSpacing);
        float swirl = 0;
        fp.cls = pvk::pv_classify(s.dv[0], s.dv[1], s.dv[2], swirl) == pvk::PV_CLASS_CORE ? 1 : 0;
        fp.swirl = swirl;
    });
    std::vector<char> ownsPoint(pts.size());
    for (int c = 0; c < clusters; ++c) {
        ownsPoint[std::size_t(c)] = ownsFace(kept[cands[rep[c]].face]);
        r.facePoints += ownsPoint[std::size_t(c)];
    }

    // Each face point lies in the cells on both sides of every face that found it (a cluster on a cell edge
    // was found by the faces meeting there, so it joins all their cells).
    const std::size_t cx = std::size_t(dims[0] - 1), cy = std::size_t(dims[1] - 1);
    std::vector<std::pair<std::size_t, int>> cellOf;
    for (std::size_t i = 0; i < cands.size(); ++i) {
        const FaceId& id = kept[cands[i].face];
        for (int side = -1; side <= 0; ++side) {
            int c[3] = {id.n[0], id.n[1], id.n[2]};
            c[id.axis] += side;
            if (c[id.axis] < 0 || c[id.axis] > dims[id.axis] - 2) continue;
            cellOf.push_back({(std::size_t(c[2]) * cy + std::size_t(c[1])) * cx + std::size_t(c[0]), cluster[i]});
        }
    }
    auto ownsCell = [&](std::size_t cell) {
        return ownsCellAt(int(cell % cx), int(cell / cx % cy), int(cell / cx / cy));
    };
    r.lines = walk(pts, linkCells(pts, cellOf), W, ownsCell, ownsPoint);
    return r;
}

}  // namespace pv
