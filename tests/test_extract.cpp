// Tests for explicit PV line extraction against the exact lines of DESIGN.md section 3, and for its VTK output.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/extract.h"
#include "core/generators.h"
#include "core/vtk_write.h"

using namespace pv;

namespace {

const double kPi = 3.14159265358979323846;

FieldSet fieldsFor(const std::string& name, const std::string& w, Dims dims = {0, 0, 0}) {
    return deriveFields(generate(name, dims), WChoice::parse(w));
}

ExtractResult extract(const FieldSet& fs) { return extractLines(fs, computeFaceFlags(fs)); }

// Perpendicular distance from world point p to the line a + s d, measured in voxels: every axis is divided by
// its spacing first, so anisotropic cells count the same in each direction.
double voxelDistance(const Lattice& L, const Vec3d& p, const Vec3d& a, const Vec3d& d) {
    double q[3], dd[3], n = 0;
    for (int k = 0; k < 3; ++k) {
        q[k] = (p[k] - a[k]) / L.spacing[k];
        dd[k] = d[k] / L.spacing[k];
        n += dd[k] * dd[k];
    }
    n = std::sqrt(n);
    double t = 0;
    for (int k = 0; k < 3; ++k) t += q[k] * dd[k] / n;
    double e = 0;
    for (int k = 0; k < 3; ++k) e += (q[k] - t * dd[k] / n) * (q[k] - t * dd[k] / n);
    return std::sqrt(e);
}

double voxelGap(const Lattice& L, const Vec3d& p, const Vec3d& q) {
    double e = 0;
    for (int k = 0; k < 3; ++k) e += ((p[k] - q[k]) / L.spacing[k]) * ((p[k] - q[k]) / L.spacing[k]);
    return std::sqrt(e);
}

// No two points of the whole result closer than 1e-6 voxel: duplicates were merged.
double minPointGap(const Lattice& L, const ExtractResult& r) {
    std::vector<Vec3d> all;
    for (const auto& l : r.lines) all.insert(all.end(), l.points.begin(), l.points.end());
    double m = 1e300;
    for (std::size_t i = 0; i < all.size(); ++i)
        for (std::size_t j = i + 1; j < all.size(); ++j) m = std::min(m, voxelGap(L, all[i], all[j]));
    return m;
}

// Consecutive points share a cell, so a correctly chained line never jumps further than a cell diagonal.
double maxStep(const Lattice& L, const PolyLine& l) {
    double m = 0;
    for (std::size_t i = 1; i < l.points.size(); ++i) m = std::max(m, voxelGap(L, l.points[i - 1], l.points[i]));
    if (l.closed && l.points.size() > 1) m = std::max(m, voxelGap(L, l.points.back(), l.points.front()));
    return m;
}

struct TempFile {
    std::filesystem::path path;
    explicit TempFile(const std::string& name) {
        std::random_device rd;
        path = std::filesystem::temp_directory_path() / ("pvcast-extract-" + std::to_string(rd()) + "-" + name);
    }
    ~TempFile() {
        std::error_code ec;
        std::filesystem::remove(path, ec);
    }
};

// The counts a VTK reader sees: points, polyline cells with their index lists, vertices, point-data arrays.
struct VtkCounts {
    std::size_t points = 0, vertices = 0, pointData = 0;
    std::vector<std::vector<std::size_t>> lines;
    std::vector<std::string> scalars;
    std::string header;
};

VtkCounts parseVtk(const std::string& path) {
    std::ifstream in(path);
    REQUIRE(in.good());
    VtkCounts c;
    std::getline(in, c.header);
    std::string tok;
    while (in >> tok) {
        if (tok == "POINTS") {
            std::string type;
            in >> c.points >> type;
            CHECK(type == "float");
            for (std::size_t i = 0; i < 3 * c.points; ++i) {
                double x;
                REQUIRE(in >> x);
            }
        } else if (tok == "LINES" || tok == "VERTICES") {
            std::size_t n, size, used = 0;
            in >> n >> size;
            for (std::size_t i = 0; i < n; ++i) {
                std::size_t k;
                REQUIRE(in >> k);
                std::vector<std::size_t> idx(k);
                for (auto& x : idx) REQUIRE(in >> x);
                used += 1 + k;
                if (tok == "LINES") c.lines.push_back(idx);
                else ++c.vertices;
            }
            CHECK(used == size);
        } else if (tok == "POINT_DATA") {
            in >> c.pointData;
        } else if (tok == "SCALARS") {
            std::string name, type, table, def;
            int comps;
            in >> name >> type >> comps >> table >> def;
            CHECK(table == "LOOKUP_TABLE");
            c.scalars.push_back(name + ":" + type);
            for (std::size_t i = 0; i < c.pointData; ++i) {
                double x;
                REQUIRE(in >> x);
            }
        }
    }
    return c;
}

}  // namespace

TEST_CASE("Stuart vortex: two corelines and one bifurcation line within 0.01 voxel", "[extract]") {
    FieldSet fs = fieldsFor("stuart", "a");
    const Lattice& L = fs.v.lattice;
    ExtractResult r = extract(fs);
    REQUIRE(r.facesTested == 3u * 128 * 127 * 127);
    REQUIRE(r.facesKept > 0);
    REQUIRE(r.facesDegenerate == 0);
    REQUIRE(r.lines.size() == 3);

    // y = 0 with x - t = c: cores at c = 0 and -2 pi, the saddle line at c = -pi.
    const double offsets[3] = {0.0, -kPi, -2 * kPi};
    const int expectedClass[3] = {1, 0, 1};
    int found[3] = {0, 0, 0};
    double worst = 0;
    std::size_t points = 0;
    for (const PolyLine& l : r.lines) {
        REQUIRE(l.points.size() > 100);
        REQUIRE(!l.closed);
        points += l.points.size();
        // Which exact line this is: the offset nearest its first point.
        int which = 0;
        for (int k = 1; k < 3; ++k)
            if (std::abs(l.points[0][0] - l.points[0][2] - offsets[k]) <
                std::abs(l.points[0][0] - l.points[0][2] - offsets[which]))
                which = k;
        ++found[which];
        for (std::size_t i = 0; i < l.points.size(); ++i) {
            double d = voxelDistance(L, l.points[i], {offsets[which], 0, 0}, {1, 0, 1});
            worst = std::max(worst, d);
            REQUIRE(d <= 0.01);
            REQUIRE(l.cls[i] == expectedClass[which]);
            REQUIRE(l.residual[i] <= 1e-5f);
            // Cores have eigenvalues +-(2/3)i; the saddle line has none complex.
            if (expectedClass[which] == 1) REQUIRE(l.swirl[i] > 0.5f);
            else REQUIRE(l.swirl[i] == 0.0f);
        }
        // The lines run through the whole domain, from t = 1 to t = 3.
        double t0 = std::min(l.points.front()[2], l.points.back()[2]);
        double t1 = std::max(l.points.front()[2], l.points.back()[2]);
        CHECK(t0 == Approx(1.0).margin(1e-9));
        CHECK(t1 == Approx(3.0).margin(1e-9));
        REQUIRE(maxStep(L, l) <= std::sqrt(3.0) + 1e-9);
    }
    REQUIRE(found[0] == 1);
    REQUIRE(found[1] == 1);
    REQUIRE(found[2] == 1);
    REQUIRE(points == r.facePoints);
    REQUIRE(minPointGap(L, r) > 1e-6);
    INFO("Stuart 128^3: max distance " << worst << " voxel over " << points << " points");
    CHECK(worst <= 0.01);
}

TEST_CASE("Moving center: one coreline on the exact line for w = a and w = b", "[extract]") {
    for (const char* w : {"a", "b"}) {
        FieldSet fs = fieldsFor("moving-center", w);
        const Lattice& L = fs.v.lattice;
        ExtractResult r = extract(fs);
        INFO("w = " << w);
        REQUIRE(r.lines.size() == 1);
        const PolyLine& l = r.lines[0];
        REQUIRE(!l.closed);
        REQUIRE(l.points.size() >= 64);
        double worst = 0;
        for (std::size_t i = 0; i < l.points.size(); ++i) {
            // x = 3/2 - t/2, y = t/2 - 1/2 in (x, y, t).
            double d = voxelDistance(L, l.points[i], {1.5, -0.5, 0}, {-0.5, 0.5, 1});
            worst = std::max(worst, d);
            REQUIRE(d <= 0.01);
            REQUIRE(l.cls[i] == 1);  // J's spatial block is a rotation: eigenvalues +-i
            REQUIRE(l.swirl[i] == Approx(1.0f).epsilon(1e-3));
        }
        REQUIRE(maxStep(L, l) <= std::sqrt(3.0) + 1e-9);
        REQUIRE(minPointGap(L, r) > 1e-6);
        INFO("max distance " << worst << " voxel over " << l.points.size() << " points");
        CHECK(worst <= 0.01);
    }
}

TEST_CASE("A PV loop comes out as one closed polyline without a repeated point", "[extract]") {
    // v = (0, 0, 1) and w = (x^2 + y^2 - R^2, z, 1): f = v x w = (-z, x^2 + y^2 - R^2, 0) vanishes on the circle
    // of radius R in z = 0. The lattice puts z = 0 between nodes and R off the node spacing.
    Lattice L;
    L.dims = {33, 33, 8};
    L.origin = {-16, -16, -3.5};
    Grid v(L, 3), w(L, 3);
    const double R = 9.3;
    for (int k = 0; k < L.dims[2]; ++k)
        for (int j = 0; j < L.dims[1]; ++j)
            for (int i = 0; i < L.dims[0]; ++i) {
                Vec3d p = L.world(i, j, k);
                float* pv = v.at(i, j, k);
                float* pw = w.at(i, j, k);
                pv[0] = 0; pv[1] = 0; pv[2] = 1;
                pw[0] = float(p[0] * p[0] + p[1] * p[1] - R * R);
                pw[1] = float(p[2]);
                pw[2] = 1;
            }
    FieldSet fs = deriveFields(v, WChoice::parse("synthetic-w"), &w);
    ExtractResult r = extract(fs);
    REQUIRE(r.lines.size() == 1);
    const PolyLine& l = r.lines[0];
    REQUIRE(l.closed);
    REQUIRE(l.points.size() > 50);
    REQUIRE(voxelGap(L, l.points.front(), l.points.back()) > 1e-6);
    REQUIRE(maxStep(L, l) <= std::sqrt(3.0) + 1e-9);
    REQUIRE(minPointGap(L, r) > 1e-6);
    for (std::size_t i = 0; i < l.points.size(); ++i) {
        const Vec3d& p = l.points[i];
        // Trilinear x^2 is off by at most h^2 / 4 per axis, which moves the circle by ~h^2 / (2 R).
        REQUIRE(std::abs(std::hypot(p[0], p[1]) - R) < 0.05);
        REQUIRE(std::abs(p[2]) < 1e-4);
        REQUIRE(l.cls[i] == 0);  // J = 0: all eigenvalues real
    }
}

TEST_CASE("extractLines rejects face flags of another lattice", "[extract]") {
    FieldSet a = fieldsFor("moving-center", "a", {8, 8, 8});
    FieldSet b = fieldsFor("moving-center", "a", {9, 8, 8});
    REQUIRE_THROWS_WITH(extractLines(a, computeFaceFlags(b)), Catch::Contains("face flags were computed for another lattice"));
    ExtractOptions bad;
    bad.tolerance = 0;
    REQUIRE_THROWS_WITH(extractLines(a, computeFaceFlags(a), bad), Catch::Contains("tolerance must be positive"));
}

TEST_CASE("VTK round trip: point and line counts, closed lines repeat their first index", "[extract]") {
    SECTION("the Stuart result") {
        FieldSet fs = fieldsFor("stuart", "a", {48, 48, 48});
        ExtractResult r = extract(fs);
        REQUIRE(r.lines.size() == 3);
        TempFile f("stuart.vtk");
        writeVtkLines(f.path.string(), r);
        VtkCounts c = parseVtk(f.path.string());
        CHECK(c.header == "# vtk DataFile Version 3.0");
        REQUIRE(c.points == r.facePoints);
        REQUIRE(c.pointData == c.points);
        REQUIRE(c.lines.size() == 3);
        std::size_t base = 0;
        for (std::size_t i = 0; i < 3; ++i) {
            REQUIRE(c.lines[i].size() == r.lines[i].points.size());
            for (std::size_t k = 0; k < c.lines[i].size(); ++k) REQUIRE(c.lines[i][k] == base + k);
            base += r.lines[i].points.size();
        }
        REQUIRE(c.scalars == std::vector<std::string>{"class:int", "swirling_strength:float", "residual:float"});
    }
    SECTION("a closed loop, an open line and a single point") {
        ExtractResult r;
        PolyLine loop, open, single;
        loop.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
        loop.closed = true;
        open.points = {{0, 0, 2}, {1, 1, 2}};
        single.points = {{5, 5, 5}};
        for (PolyLine* l : {&loop, &open, &single}) {
            l->cls.assign(l->points.size(), 1);
            l->swirl.assign(l->points.size(), 0.25f);
            l->residual.assign(l->points.size(), 1e-7f);
            r.lines.push_back(*l);
        }
        TempFile f("loop.vtk");
        writeVtkLines(f.path.string(), r);
        VtkCounts c = parseVtk(f.path.string());
        REQUIRE(c.points == 6);
        REQUIRE(c.vertices == 1);
        REQUIRE(c.lines.size() == 2);
        REQUIRE(c.lines[0] == std::vector<std::size_t>{0, 1, 2, 0});
        REQUIRE(c.lines[1] == std::vector<std::size_t>{3, 4});
    }
    SECTION("an unwritable path throws") {
        ExtractResult r;
        REQUIRE_THROWS_WITH(writeVtkLines("/nonexistent-dir-pvcast/x.vtk", r),
                            Catch::Contains("cannot write '/nonexistent-dir-pvcast/x.vtk'") && Catch::Contains("No such file"));
    }
}
