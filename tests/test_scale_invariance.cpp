// Property tests: v -> c v leaves the PV lines and the rendered image unchanged, for c from 1e-6 to 1e6.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/dense_source.h"
#include "core/extract.h"
#include "core/generators.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"

namespace {

// A swirling jet: v = (-y W, x W, 1) with W = 1 / (1 + r^2). Its v || b solution is the axis alone:
// b = W^3 (y, -x, 0), so v x b = W^3 (x, y, 0) vanishes nowhere else.
pv::Grid helix(int n) {
    pv::Lattice L;
    L.dims = {n, n, n};
    L.origin = {-1, -1, 0};
    L.spacing = {2.0 / (n - 1), 2.0 / (n - 1), 2.0 / (n - 1)};
    pv::Grid g(L, 3);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const pv::Vec3d x = L.world(i, j, k);
                const double w = 1 / (1 + x[0] * x[0] + x[1] * x[1]);
                float* p = g.at(i, j, k);
                p[0] = float(-x[1] * w);
                p[1] = float(x[0] * w);
                p[2] = 1.f;
            }
    return g;
}

struct Case {
    std::string name, w;
    int dims;
};

pv::Grid input(const Case& c) {
    return c.name == "helix" ? helix(c.dims) : pv::generate(c.name, {c.dims, c.dims, c.dims});
}

pv::Grid scaled(pv::Grid v, double c) {
    for (float& x : v.data) x = float(double(x) * c);
    return v;
}

pv::Image renderOf(const pv::FieldSet& fs, bool dvr) {
    pv::RenderOptions o;
    o.width = 160;
    o.height = 120;
    o.dvr = dvr;
    pvk::pv_render_params p = pv::makeRenderParams(o, fs);
    pv::PvMask mask = pv::computeMask(fs, pv::tubeRadius(o, fs.v.lattice), p.newton.min_rate);
    pv::DenseSource src(fs, &mask);
    return pv::renderCpu(src, src.grid(), p);
}

// The extraction as `pvcast extract` runs it: with the default strength criterion.
pv::ExtractResult linesOf(const pv::FieldSet& fs) {
    pv::FaceFlags faces = pv::computeFaceFlags(fs);
    pv::keepStrongFaces(faces, fs, pv::strengthRate(pv::kDefaultMinStrength, fs.vScale, fs.v.lattice));
    return pv::extractLines(fs, faces);
}

// Exact scalings (powers of two) leave every float operation exact: the lines must come out bit for bit, with
// swirl (1 / time) scaled by c, and the image byte for byte. Any absolute tolerance left would show here.
void checkIdentical(const pv::ExtractResult& a, const pv::ExtractResult& b, const pv::Image& ia, const pv::Image& ib,
                    double c) {
    REQUIRE(b.lines.size() == a.lines.size());
    std::size_t differing = 0;
    for (std::size_t l = 0; l < a.lines.size(); ++l) {
        const pv::PolyLine &pa = a.lines[l], &pb = b.lines[l];
        REQUIRE(pb.points.size() == pa.points.size());
        for (std::size_t i = 0; i < pa.points.size(); ++i)
            differing += pa.points[i] != pb.points[i] || pa.cls[i] != pb.cls[i] || double(pa.swirl[i]) * c != double(pb.swirl[i]) ||
                         pa.residual[i] != pb.residual[i];
    }
    CHECK(differing == 0);
    CHECK(ia.rgba == ib.rgba);
    CHECK(ia.cls == ib.cls);
    CHECK(ia.depth == ib.depth);
}

// Decimal scalings round every sample of c v once (a relative change of 6e-8), which can move a root across a face
// edge or a seed across a tolerance like any such perturbation of the data: every face point but 1 in 100 must
// be matched by one of the same class within 0.01 voxel (the roots of lines nearly tangent to a face move most),
// and every line pixel but 1 in 100 must show the same class at a depth within 0.01 voxel.
void checkNearlyIdentical(const pv::Lattice& L, const pv::ExtractResult& a, const pv::ExtractResult& b,
                          const pv::Image& ia, const pv::Image& ib) {
    // Buckets of a quarter voxel; a point's match may sit in a neighbouring bucket (face points lie on bucket edges).
    auto cellOf = [&](const pv::Vec3d& p, int ax) { return (long long)std::floor((p[ax] - L.origin[ax]) / L.spacing[ax] * 4); };
    auto key = [](long long i, long long j, long long k) { return (i * 4099 + j) * 4099 + k; };
    std::unordered_multimap<long long, std::pair<pv::Vec3d, int>> pointsB;
    std::size_t total = 0;
    for (const auto& l : b.lines)
        for (std::size_t i = 0; i < l.points.size(); ++i)
            pointsB.emplace(key(cellOf(l.points[i], 0), cellOf(l.points[i], 1), cellOf(l.points[i], 2)),
                            std::make_pair(l.points[i], l.cls[i]));
    std::size_t unmatched = 0;
    double worst = 0;
    for (const auto& l : a.lines)
        for (std::size_t i = 0; i < l.points.size(); ++i, ++total) {
            double best = 1e30;
            const long long c0 = cellOf(l.points[i], 0), c1 = cellOf(l.points[i], 1), c2 = cellOf(l.points[i], 2);
            for (int n = 0; n < 27; ++n) {
                auto range = pointsB.equal_range(key(c0 + n % 3 - 1, c1 + n / 3 % 3 - 1, c2 + n / 9 - 1));
                for (auto it = range.first; it != range.second; ++it) {
                    double d = 0;
                    for (int ax = 0; ax < 3; ++ax) d = std::max(d, std::abs(it->second.first[ax] - l.points[i][ax]) / L.spacing[ax]);
                    if (it->second.second == l.cls[i]) best = std::min(best, d);
                }
            }
            if (best < 0.01) worst = std::max(worst, best);
            else ++unmatched;
        }
    std::size_t pointsInB = pointsB.size();
    INFO("unmatched " << unmatched << " of " << total << " points (the others within " << worst << " voxel); "
                       << pointsInB << " points in the scaled lines");
    CHECK(unmatched <= total / 100);
    CHECK(std::abs(double(pointsInB) - double(total)) <= double(total) / 100);
    std::size_t classDiff = 0, depthDiff = 0, lines = 0;
    const float voxel = float(std::max({L.spacing[0], L.spacing[1], L.spacing[2]}));
    for (std::size_t i = 0; i < ia.cls.size(); ++i) {
        lines += ia.cls[i] != 0;
        if (ia.cls[i] != ib.cls[i]) ++classDiff;
        else if (ia.cls[i] != 0 && std::abs(ia.depth[i] - ib.depth[i]) > 0.01f * voxel) ++depthDiff;
    }
    INFO(classDiff << " pixels of another class, " << depthDiff << " at another depth, of " << lines << " line pixels");
    CHECK(classDiff <= lines / 100);
    CHECK(depthDiff <= lines / 100);
}

void checkScaling(const Case& cs) {
    const pv::Grid v = input(cs);
    const pv::FieldSet ref = pv::deriveFields(v, pv::WChoice::parse(cs.w));
    const pv::ExtractResult refLines = linesOf(ref);
    const pv::Image refImage = renderOf(ref, true);
    REQUIRE(!refLines.lines.empty());
    REQUIRE(std::count_if(refImage.cls.begin(), refImage.cls.end(), [](std::uint8_t c) { return c != 0; }) > 0);
    for (double c : {std::ldexp(1.0, -20), std::ldexp(1.0, -10), std::ldexp(1.0, 10), std::ldexp(1.0, 20)}) {
        INFO(cs.name << " with w = " << cs.w << ", v scaled by " << c);
        const pv::FieldSet fs = pv::deriveFields(scaled(v, c), pv::WChoice::parse(cs.w));
        checkIdentical(refLines, linesOf(fs), refImage, renderOf(fs, true), c);
    }
    for (double c : {1e-6, 1e-3, 1e3, 1e6}) {
        INFO(cs.name << " with w = " << cs.w << ", v scaled by " << c);
        const pv::FieldSet fs = pv::deriveFields(scaled(v, c), pv::WChoice::parse(cs.w));
        checkNearlyIdentical(v.lattice, refLines, linesOf(fs), refImage, renderOf(fs, true));
    }
}

}  // namespace

TEST_CASE("v -> c v gives the same lines and images: stuart", "[scale]") { checkScaling({"stuart", "a", 40}); }
TEST_CASE("v -> c v gives the same lines and images: moving-center", "[scale]") {
    checkScaling({"moving-center", "a", 32});
    checkScaling({"moving-center", "b", 32});
}
TEST_CASE("v -> c v gives the same lines and images: tornado", "[scale]") { checkScaling({"tornado", "a", 40}); }
TEST_CASE("v -> c v gives the same lines and images: abc", "[scale]") { checkScaling({"abc", "a", 32}); }
TEST_CASE("v -> c v gives the same lines and images: borromean", "[scale]") { checkScaling({"borromean", "a", 40}); }
TEST_CASE("v -> c v gives the same lines and images: helix with w = b", "[scale]") {
    checkScaling({"helix", "b", 32});
}

TEST_CASE("the helix's v || b solution is its axis, one line", "[scale]") {
    const pv::Grid v = helix(32);
    const pv::FieldSet fs = pv::deriveFields(v, pv::WChoice::parse("b"));
    const pv::ExtractResult r = pv::extractLines(fs, pv::computeFaceFlags(fs));
    REQUIRE(r.lines.size() == 1);
    double worst = 0;
    for (const pv::Vec3d& p : r.lines[0].points) worst = std::max(worst, std::hypot(p[0], p[1]) / v.lattice.spacing[0]);
    CHECK(worst < 1e-3);
    CHECK(r.lines[0].points.size() >= 31);  // it crosses every z plane of cells
}
