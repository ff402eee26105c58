// Tests of the Gerris OutputLocation reader: a tiny real Gerris run made here, and hand-made malformed files.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gerris_util.h"
#include "test_bytes.h"
#include "converter/gerris_location.h"
#include "converter/volume_reader.h"
#include "core/error.h"

namespace fs = std::filesystem;
using Catch::Contains;

namespace {

using pvtest::readBytes;
using pvtest::writeBytes;

struct TempDir : pvtest::TempDir {
    TempDir() : pvtest::TempDir("pvcast-gerris-test-") {}
};

using pvtest::requireGerris;

// The data set's set-up, shrunk to seconds: uniform level 5, t = 0 .. 0.3, sampled at the level's 256 x 32 cell
// centres with nine significant digits.
const int kLevel = 5, kNx = 8 << kLevel, kNy = 1 << kLevel;
const double kH = 1.0 / (1 << kLevel), kR = 0.0625;

double nodeX(int i) { return -0.5 + (i + 0.5) * kH; }
double nodeY(int j) { return -0.5 + (j + 0.5) * kH; }

std::string tinySimulation() {
    std::ostringstream s;
    s << "8 7 GfsSimulation GfsBox GfsGEdge {} {\n"
         "  Time { end = 0.31 }\n"
         "  Refine " << kLevel << "\n"
         "  Solid cylinder.gts\n"
         "  Init {} { U = 1 }\n"
         "  SourceDiffusion {} U 0.00078125\n"
         "  SourceDiffusion {} V 0.00078125\n"
         "  OutputLocation { step = 0.1 } location.txt points.txt { precision = %.9g }\n"
         "}\n"
         "GfsBox { left = Boundary { BcDirichlet U 1 } }\n";
    for (int b = 0; b < 6; ++b) s << "GfsBox {}\n";
    s << "GfsBox { right = BoundaryOutflow }\n";
    for (int b = 1; b < 8; ++b) s << b << " " << b + 1 << " right\n";
    return s.str();
}

// Runs Gerris once per test process (a few seconds) in `dir`; returns the OutputLocation file.
std::string runTinyGerris(const TempDir& dir) {
    writeBytes(dir.file("sim.gfs"), tinySimulation());
    std::ostringstream pts;
    pts.precision(9);
    for (int j = 0; j < kNy; ++j)
        for (int i = 0; i < kNx; ++i) pts << nodeX(i) << " " << nodeY(j) << " 0\n";
    writeBytes(dir.file("points.txt"), pts.str());
    pvtest::writeCylinder(dir, kR);
    pvtest::runIn(dir, "gerris2D sim.gfs");
    return dir.file("location.txt");
}

// Grid points whose whole level-L cell lies inside the cylinder: Gerris removes those cells, so it skips
// exactly these points (the points in cut cells, inside the circle or not, get interpolated values).
std::size_t pointsInsideSolidCells() {
    const double cell = 1.0 / (1 << kLevel);
    std::size_t n = 0;
    for (int j = 0; j < kNy; ++j)
        for (int i = 0; i < kNx; ++i) {
            const double x0 = std::floor(nodeX(i) / cell) * cell, y0 = std::floor(nodeY(j) / cell) * cell;
            const double fx = std::max(std::abs(x0), std::abs(x0 + cell)), fy = std::max(std::abs(y0), std::abs(y0 + cell));
            if (fx * fx + fy * fy < kR * kR) ++n;
        }
    return n;
}

// A valid hand-made file: a 4 x 3 grid (spacing 0.5 from (0, 0)) at t = 0 and 0.5, U = 1 + x, V = y - t.
// Node (1, 1) lies "inside a solid" and is missing from both steps.
std::vector<std::string> smallLines() {
    std::vector<std::string> lines;
    for (double t : {0.0, 0.5})
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 4; ++i) {
                if (i == 1 && j == 1) continue;
                std::ostringstream l;
                l << t << " " << i * 0.5 << " " << j * 0.5 << " 0 0.25 0 " << 1 + i * 0.5 << " " << j * 0.5 - t << " 0";
                lines.push_back(l.str());
            }
    return lines;
}
const char* const kHeader = "# 1:t 2:x 3:y 4:z 5:P 6:Pmac 7:U 8:V 9:T";

std::string joined(const std::string& header, const std::vector<std::string>& lines) {
    std::string s = header + "\n";
    for (const auto& l : lines) s += l + "\n";
    return s;
}

std::string readError(const std::string& path, const pv::ReaderOptions& opts = {}) {
    try {
        pv::readGerrisLocation(path, opts);
    } catch (const pv::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("a tiny real Gerris run reads back as the flow past the cylinder", "[gerris]") {
    requireGerris();
    TempDir dir;
    const std::string loc = runTinyGerris(dir);
    const pv::GerrisLocation g = pv::readGerrisLocation(loc, {});

    // The lattice comes from the points themselves: cell centres of [-0.5, 7.5] x [-0.5, 0.5].
    CHECK(g.lattice.dims == pv::Dims{kNx, kNy, 1});
    CHECK(g.lattice.origin[0] == Approx(nodeX(0)));
    CHECK(g.lattice.origin[1] == Approx(nodeY(0)));
    CHECK(g.lattice.spacing[0] == Approx(kH));
    CHECK(g.lattice.spacing[1] == Approx(kH));
    REQUIRE(g.times.size() == 4);
    for (std::size_t k = 0; k < 4; ++k) CHECK(g.times[k] == Approx(0.1 * double(k)).margin(1e-9));
    CHECK(g.header == "t x y z P Pmac U V");

    const std::size_t solid = pointsInsideSolidCells();
    REQUIRE(solid == 4);
    CHECK(g.filled == solid);

    const std::size_t nodes = std::size_t(kNx) * kNy;
    const float* last = g.values.data() + 3 * 2 * nodes;
    auto at = [&](int i, int j, int c) { return last[2 * (std::size_t(j) * kNx + i) + c]; };
    // Far upstream the inflow U = 1 holds; inside the cylinder the filled no-slip value is exactly zero.
    for (int j = 0; j < kNy; ++j) {
        CHECK(at(0, j, 0) == Approx(1).margin(0.05));
        CHECK(std::abs(at(0, j, 1)) < 0.05);
    }
    const int i0 = kNx / 16 - 1, j0 = kNy / 2 - 1;  // the nodes at (+-0.025, +-0.025)
    for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
            CHECK(at(i0 + di, j0 + dj, 0) == 0.f);
            CHECK(at(i0 + di, j0 + dj, 1) == 0.f);
        }
    // Beside the cylinder the flow speeds up around it; right behind it, it is slowed down.
    CHECK(at(i0, 0, 0) > 0.9f);
    CHECK(at(i0 + 4, j0, 0) < 0.9f);

    // MPI ranks write their points in groups: the reader orders by coordinates, so any order reads the same.
    std::ifstream in(loc);
    std::string header, line;
    std::getline(in, header);
    std::map<std::string, std::vector<std::string>> byTime;
    std::vector<std::string> times;
    while (std::getline(in, line)) {
        const std::string t = line.substr(0, line.find(' '));
        if (!byTime.count(t)) times.push_back(t);
        byTime[t].push_back(line);
    }
    std::vector<std::string> shuffled;
    std::mt19937 rng(7);
    for (const auto& t : times) {
        auto step = byTime[t];
        std::shuffle(step.begin(), step.end(), rng);
        shuffled.insert(shuffled.end(), step.begin(), step.end());
    }
    writeBytes(dir.file("shuffled.txt"), joined(header, shuffled));
    const pv::GerrisLocation s = pv::readGerrisLocation(dir.file("shuffled.txt"), {});
    CHECK(s.values == g.values);
    CHECK(s.filled == g.filled);

    // As a converter input, the steps stack into the space-time field v = (u, v, 1) on z = t.
    auto reader = pv::openVolume(loc, {});
    CHECK(reader->lattice().dims == pv::Dims{kNx, kNy, 4});
    CHECK(reader->lattice().spacing[2] == Approx(0.1));
    CHECK(reader->lattice().origin[2] == Approx(0).margin(1e-12));
    CHECK_THAT(reader->description(), Contains("4 points inside the solid"));
    const pv::Grid v = pv::readVolume(*reader);
    for (std::size_t n = 0; n < nodes; ++n) {
        REQUIRE(v.data[3 * (3 * nodes + n)] == last[2 * n]);
        REQUIRE(v.data[3 * (3 * nodes + n) + 1] == last[2 * n + 1]);
        REQUIRE(v.data[3 * (3 * nodes + n) + 2] == 1.f);
    }
}

TEST_CASE("a hand-made Gerris file reads with its solid point filled, in any line order", "[gerris]") {
    TempDir dir;
    auto lines = smallLines();
    writeBytes(dir.file("ok.txt"), joined(kHeader, lines));
    const pv::GerrisLocation g = pv::readGerrisLocation(dir.file("ok.txt"), {});
    CHECK(g.lattice.dims == pv::Dims{4, 3, 1});
    CHECK(g.lattice.spacing[0] == 0.5);
    CHECK(g.filled == 1);
    REQUIRE(g.times == std::vector<double>{0, 0.5});
    // Node (2, 1) of the second step: U = 1 + x = 2, V = y - t = 0; node (1, 1) is the filled solid point.
    CHECK(g.values[2 * 12 + 2 * (1 * 4 + 2)] == 2.f);
    CHECK(g.values[2 * 12 + 2 * (1 * 4 + 2) + 1] == 0.f);
    CHECK(g.values[2 * 12 + 2 * (1 * 4 + 1)] == 0.f);

    std::reverse(lines.begin(), lines.begin() + 11);  // one step's lines in another order, as MPI writes them
    writeBytes(dir.file("reordered.dat"), joined(kHeader, lines));
    CHECK(pv::readGerrisLocation(dir.file("reordered.dat"), {}).values == g.values);
    // Found by its header even when named like a raw file.
    CHECK(pv::openVolume(dir.file("reordered.dat"), {})->lattice().dims == pv::Dims{4, 3, 2});

    // With an explicit lattice the points must sit on it; a wider grid makes the missing border an error.
    pv::ReaderOptions o;
    o.haveDims = true;
    o.dims = {4, 3, 1};
    o.spacing = {0.5, 0.5, 1};
    CHECK(pv::readGerrisLocation(dir.file("ok.txt"), o).values == g.values);
    o.dims = {5, 3, 1};
    CHECK_THAT(readError(dir.file("ok.txt"), o), Contains("lacks the border point (2, 0)"));
}

TEST_CASE("malformed Gerris files fail with one clear line each", "[gerris]") {
    TempDir dir;
    const auto lines = smallLines();
    struct Row {
        const char* what;
        std::string text;
        const char* error;
    };
    auto with = [&](std::size_t i, const std::string& line) {
        auto l = lines;
        l[i] = line;
        return joined(kHeader, l);
    };
    auto without = [&](std::vector<std::size_t> drop) {
        std::vector<std::string> l;
        for (std::size_t i = 0; i < lines.size(); ++i)
            if (std::find(drop.begin(), drop.end(), i) == drop.end()) l.push_back(lines[i]);
        return joined(kHeader, l);
    };
    std::vector<std::string> swapped = lines;
    std::swap(swapped[0], swapped[12]);  // a t = 0.5 line among the t = 0 ones
    const std::vector<Row> rows = {
        {"empty", "", "empty file"},
        {"no header", joined("0 0 0 0 1 0 1 0 0", lines), "the first line is not a header"},
        {"wrong header", joined("# 1:t 2:y 3:x 4:z 5:U 6:V", lines), "header column 2 is 'y', not 'x'"},
        {"bad header entry", joined("# 1:t 2:x 3:y 4:z U V", lines), "header entry 'U' is not '5:NAME'"},
        {"no U", joined("# 1:t 2:x 3:y 4:z 5:P 6:Pmac 7:u 8:V 9:T", lines), "names no U column"},
        {"no V", joined("# 1:t 2:x 3:y 4:z 5:P 6:Pmac 7:U 8:T", lines), "names no V column"},
        {"header only", std::string(kHeader) + "\n", "no data lines"},
        {"non-numeric", with(3, "0 1.5 0 0 0.25 0 2.5 abc 0"), "line 5: field 8 (V) 'abc' is not a number"},
        {"short line", with(3, "0 1.5 0 0 0.25 0 2.5"), "line 5 has 7 fields; the header names 9"},
        {"NaN", with(3, "0 1.5 0 0 0.25 0 nan 0 0"), "line 5: U is nan"},
        {"off grid", with(3, "0 1.3 0 0 0.25 0 2.5 0 0"), "is not on a regular grid"},
        {"duplicate", with(3, lines[2]), "point (1, 0) appears twice in the step at t = 0"},
        {"missing border point", without({3, 14}), "lacks the border point (1.5, 0)"},
        {"ragged", without({14}), "ragged steps: t = 0.5 has 10 points (ending at line 22) but t = 0 has 11"},
        {"time out of order", joined(kHeader, swapped), "time 0 comes after 0.5"},
    };
    for (const Row& r : rows) {
        SECTION(r.what) {
            writeBytes(dir.file("bad.txt"), r.text);
            const std::string e = readError(dir.file("bad.txt"));
            INFO(e);
            CHECK_THAT(e, Contains(r.error));
            CHECK(e.find('\n') == std::string::npos);
        }
    }
    SECTION("a point of a later step that the first step lacks") {
        writeBytes(dir.file("bad.txt"), with(15, "0.5 0.5 0.5 0 0.25 0 1.5 0 0"));
        CHECK_THAT(readError(dir.file("bad.txt")), Contains("point (0.5, 0.5) is in the step at t = 0.5 but missing from"));
    }
    SECTION("off an explicit lattice") {
        pv::ReaderOptions o;
        o.haveDims = true;
        o.dims = {4, 3, 1};
        o.spacing = {0.25, 0.5, 1};
        o.origin = {0.1, 0, 0};
        writeBytes(dir.file("bad.txt"), joined(kHeader, lines));
        CHECK_THAT(readError(dir.file("bad.txt"), o), Contains("line 2: point (0, 0) is not a node of the grid"));
    }
}

TEST_CASE("Gerris steps as converter input: one step per frame, time step checked", "[gerris]") {
    TempDir dir;
    const auto lines = smallLines();
    std::vector<std::string> step0(lines.begin(), lines.begin() + 11), step1(lines.begin() + 11, lines.end());
    writeBytes(dir.file("both.txt"), joined(kHeader, lines));
    writeBytes(dir.file("f0.txt"), joined(kHeader, step0));
    writeBytes(dir.file("f1.txt"), joined(kHeader, step1));

    pv::ReaderOptions o;
    o.dt = 0.5;
    auto series = pv::openTimeSeries({dir.file("f0.txt"), dir.file("f1.txt")}, o);
    const pv::Grid a = pv::readVolume(*series);
    const pv::Grid b = pv::readVolume(*pv::openVolume(dir.file("both.txt"), {}));
    CHECK(a.data == b.data);
    CHECK(series->lattice().sameAs(b.lattice));

    o.dt = 1;  // the default: wrong for frames 0.5 apart, and silently wrong a and b if not caught
    REQUIRE_THROWS_WITH(pv::openTimeSeries({dir.file("f0.txt"), dir.file("f1.txt")}, o),
                        Contains("0.5 after the frame before it, but the time step (--dt) is 1"));
    REQUIRE_THROWS_WITH(pv::openTimeSeries({dir.file("both.txt"), dir.file("f1.txt")}, o),
                        Contains("holds 2 time steps; a frame of a --time-series must hold one"));
    REQUIRE_THROWS_WITH(pv::openVolume(dir.file("f0.txt"), {}), Contains("holds a single time step (t = 0)"));
}

TEST_CASE("Gerris points or --dims implying a huge grid fail before anything is allocated", "[gerris]") {
    TempDir dir;
    // Ten points whose coordinates span 10001 x 10000 nodes: 0.8 GB of (u, v) for a 200-byte file.
    std::string text = std::string(kHeader) + "\n";
    for (auto [x, y] : {std::pair{0, 0}, {1, 0}, {10000, 0}, {0, 1}, {0, 9999}, {1, 1}, {5, 5}, {7, 3}, {2, 2}, {3, 3}})
        text += "0 " + std::to_string(x) + " " + std::to_string(y) + " 0 0.25 0 1 0 0\n";
    writeBytes(dir.file("bomb.txt"), text);
    CHECK_THAT(readError(dir.file("bomb.txt")),
               Contains("10 points are too few for the 10001x10000 grid they span (100010000 nodes)"));
    // The same guard holds for a grid from the command line; absurd --dims never reach the allocation.
    writeBytes(dir.file("ok.txt"), joined(kHeader, smallLines()));
    pv::ReaderOptions o;
    o.haveDims = true;
    o.spacing = {0.5, 0.5, 1};
    o.dims = {100000, 100000, 1};
    CHECK_THAT(readError(dir.file("ok.txt"), o), Contains("too few for the 100000x100000 grid of --dims"));
    o.dims = {1, 3, 1};
    CHECK_THAT(readError(dir.file("ok.txt"), o), Contains("a 2D frame needs dims NX NY 1"));
    o.dims = {4, 3, 1};
    o.spacing = {0.5, std::nan(""), 1};
    CHECK_THAT(readError(dir.file("ok.txt"), o), Contains("spacing along axis 1 is nan"));
}
