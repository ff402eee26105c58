// The strength criterion's hysteresis: candidate groups kept whole when strong, dropped whole when weak.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/cell_components.h"
#include "core/extract.h"
#include "core/fields.h"
#include "core/generators.h"
#include "core/mask.h"

namespace {

pv::BitPlane plane(const pv::Dims& c, std::initializer_list<std::array<int, 2>> cells) {
    pv::BitPlane p(c[0], c[1]);
    for (const auto& q : cells) p.set(q[0], q[1]);
    return p;
}

pv::ExtractResult linesAt(const pv::FieldSet& fs, double minStrength) {
    pv::FaceFlags faces = pv::computeFaceFlags(fs);
    pv::keepStrongFaces(faces, fs, pv::strengthRate(minStrength, fs.vScale, fs.v.lattice));
    return pv::extractLines(fs, faces);
}

double farthestFromAxis(const pv::PolyLine& l) {
    double r = 0;
    for (const pv::Vec3d& p : l.points) r = std::max(r, std::hypot(p[1], p[2]));
    return r;
}

double extentAlongX(const pv::PolyLine& l) {
    double lo = 1e30, hi = -1e30;
    for (const pv::Vec3d& p : l.points) lo = std::min(lo, p[0]), hi = std::max(hi, p[0]);
    return hi - lo;
}

}  // namespace

TEST_CASE("cell groups join candidates through faces that may vanish and keep a group when one cell is strong", "[strength]") {
    const pv::Dims c{9, 5, 3};
    auto all = [](int nx, int ny) {
        pv::BitPlane p(nx, ny);
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) p.set(i, j);
        return p;
    };
    const pv::BitPlane fx = all(10, 5), fy = all(9, 6), fz = all(9, 5);
    pv::CellComponents g(c);
    // Plane 0: a run with a strong cell; a weak run apart from it; a weak cell beside the strong run but behind a
    // face that cannot vanish (no line crosses from one to the other).
    pv::BitPlane fx0 = fx;
    fx0.row(4)[0] &= ~(std::uint64_t(1) << 2);  // the x-face between cells (1, 4) and (2, 4)
    g.addPlane(plane(c, {{0, 0}, {1, 0}, {2, 0}, {6, 2}, {7, 2}, {1, 4}, {2, 4}}), plane(c, {{1, 0}, {1, 4}}), fx0, fy, fz);
    // Plane 1: a cell on top of the strong run's (2, 0) (a z-face), one touching the weak run only by an edge
    // ((8, 2) beside (7, 2) of plane 0), and one above the weak run's (6, 2).
    g.addPlane(plane(c, {{2, 0}, {8, 2}, {6, 2}}), plane(c, {}), fx, fy, fz);
    // Plane 2: a weak cell on (2, 0) and, through a y-face, its neighbour (2, 1).
    g.addPlane(plane(c, {{2, 0}, {2, 1}}), plane(c, {}), fx, fy, fz);
    g.resolve();
    pv::BitPlane kept, dropped;
    auto cells = [](const pv::BitPlane& p) {
        std::vector<std::array<int, 2>> out;
        for (int j = 0; j < p.ny; ++j)
            for (int i = 0; i < p.nx; ++i)
                if (p.get(i, j)) out.push_back({i, j});
        return out;
    };
    using V = std::vector<std::array<int, 2>>;
    g.plane(0, kept, dropped);
    CHECK(cells(kept) == V{{0, 0}, {1, 0}, {2, 0}, {1, 4}});
    CHECK(cells(dropped) == V{{6, 2}, {7, 2}, {2, 4}});
    g.plane(1, kept, dropped);
    CHECK(cells(kept) == V{{2, 0}});
    CHECK(cells(dropped) == V{{6, 2}, {8, 2}});
    g.plane(2, kept, dropped);
    CHECK(cells(kept) == V{{2, 0}, {2, 1}});
    CHECK(cells(dropped).empty());
    CHECK(g.keptCells() == 7);
    CHECK(g.droppedCells() == 5);
}

TEST_CASE("the strength criterion drops the weak modes' lines whole and keeps the vortex's line whole", "[strength]") {
    // A compact vortex on the x axis in a stream with weak (1%) smooth modes whose |J| hovers about the rate of
    // --min-strength 0.1: per cell the criterion cut those lines into more pieces than there were lines at all.
    const pv::FieldSet fs = pv::deriveFields(pv::generate("weak-modes", {64, 64, 64}), pv::WChoice::parse("a"));
    const pv::ExtractResult all = linesAt(fs, 0), kept = linesAt(fs, pv::kDefaultMinStrength);
    std::size_t weak = 0;
    for (const auto& l : all.lines) weak += farthestFromAxis(l) > 0.5;
    INFO(all.lines.size() << " lines without the criterion (" << weak << " away from the vortex), " << kept.lines.size()
                          << " with it");
    // Not vacuous: the modes have lines of their own, away from the vortex.
    REQUIRE(weak >= 5);
    CHECK(kept.lines.size() < all.lines.size());
    // What stays is the vortex: no point away from its core, and one line over the whole domain along x.
    double longest = 0;
    for (const auto& l : kept.lines) {
        CHECK(farthestFromAxis(l) < 0.25);
        longest = std::max(longest, extentAlongX(l));
    }
    CHECK(longest > 1.9);
}

TEST_CASE("the mask holds no cell of a dropped line, and the candidates of kept lines all", "[strength]") {
    const pv::FieldSet fs = pv::deriveFields(pv::generate("weak-modes", {40, 40, 40}), pv::WChoice::parse("a"));
    const float rate = pv::strengthRate(pv::kDefaultMinStrength, fs.vScale, fs.v.lattice);
    const pv::PvMask perCell = pv::computeMask(fs, 0.0, 0.f), mask = pv::computeMask(fs, 0.1, rate);
    CHECK(mask.droppedCells > 0);
    // Every kept candidate is active; every dropped one is not, although the dilation of a kept line could reach it.
    const pv::FieldBox v = pv::FieldBox::of(fs.v);
    const pvk::vec3 inv = pv::toKernelGrid(fs.v.lattice).inv_spacing;
    std::size_t candidates = 0, inactive = 0;
    for (int k = 0; k < mask.cells[2]; ++k)
        for (int j = 0; j < mask.cells[1]; ++j)
            for (int i = 0; i < mask.cells[0]; ++i) {
                if (!perCell.at(i, j, k) || !pv::cellStrong(v, i, j, k, inv, rate)) continue;
                ++candidates;
                inactive += !mask.at(i, j, k);
            }
    CHECK(inactive == mask.droppedCells);
    CHECK(candidates > inactive);
}
