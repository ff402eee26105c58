// A small real Gerris vortex street: smooth corelines at one cell per slice, zig-zags coarser, same lines for c v.
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "converter/volume_reader.h"
#include "container/extract_lines.h"
#include "core/fields.h"
#include "core/line_stats.h"
#include "core/mask.h"
#include "gerris_util.h"
#include "scale_check.h"

namespace {

using pvtest::TempDir;

// The data set's set-up (datasets/cylinder), shrunk to seconds: 4 unit boxes at uniform level 5 (h = 1/32), a
// cylinder of diameter 0.25 (8 cells) at Re = 160, slightly off the centre line so it sheds early (periodic from
// t ~ 3), sampled at the level's cell centres every h / U = 1/32 from t = 3 to 5, nine significant digits.
const int kLevel = 5, kNx = 4 << kLevel, kNy = 1 << kLevel;
const double kH = 1.0 / (1 << kLevel);

void runStreet(const TempDir& dir) {
    pvtest::writeCylinder(dir, 0.125, 0.01);
    std::ostringstream pts;
    pts.precision(9);
    for (int j = 0; j < kNy; ++j)
        for (int i = 0; i < kNx; ++i) pts << -0.5 + (i + 0.5) * kH << " " << -0.5 + (j + 0.5) * kH << " 0\n";
    pvtest::writeBytes(dir.file("points.txt"), pts.str());
    std::ostringstream s;
    s << "4 3 GfsSimulation GfsBox GfsGEdge {} {\n"
         "  Time { end = 5.01 }\n"
         "  Refine " << kLevel << "\n"
         "  Solid cylinder.gts\n"
         "  Init {} { U = 1 }\n"
         "  SourceDiffusion {} U 0.0015625\n"
         "  SourceDiffusion {} V 0.0015625\n"
         "  OutputLocation { start = 3 step = " << kH << " } loc-%010.6f.txt points.txt { precision = %.9g }\n"
         "}\n"
         "GfsBox { left = Boundary { BcDirichlet U 1 } }\nGfsBox {}\nGfsBox {}\nGfsBox { right = BoundaryOutflow }\n"
         "1 2 right\n2 3 right\n3 4 right\n";
    pvtest::writeBytes(dir.file("sim.gfs"), s.str());
    pvtest::runIn(dir, "gerris2D sim.gfs");
}

// The corelines of frames `every` apart, with the default strength criterion, measured over a physical window of
// 8 fine cells (the roughness' window is in voxels of the largest spacing, here the time step) in the street,
// downstream of the formation region (x >= 0.5, where the shed cores bend as they form) and 2 diameters clear of
// the outflow.
pv::CorelineRoughness roughness(const std::vector<std::string>& frames, int every, std::size_t& lines) {
    std::vector<std::string> picked;
    for (std::size_t k = 0; k < frames.size(); k += std::size_t(every)) picked.push_back(frames[k]);
    pv::ReaderOptions ro;
    ro.dt = kH * every;
    const pv::FieldSet fs = pv::deriveFields(pv::readVolume(*pv::openTimeSeries(picked, ro)), pv::WChoice::parse("a"));
    const pv::ExtractResult r = pv::extractFieldLines(fs, {});
    lines = r.lines.size();
    return pv::corelineRoughness(r.lines, fs.v.lattice, 8.0 / every, {0.5, -1, 0}, {3.0, 1, 10});
}

}  // namespace

TEST_CASE("a Gerris vortex street sampled one cell per slice has smooth corelines", "[gerris]") {
    pvtest::requireGerris();
    TempDir dir;
    runStreet(dir);
    const std::vector<std::string> frames = pv::expandFrameList(dir.file("loc-*.txt"));
    REQUIRE(frames.size() == 65);

    std::size_t fineLines = 0, coarseLines = 0;
    const pv::CorelineRoughness fine = roughness(frames, 1, fineLines);
    // Four times coarser in time: a shed vortex (convecting at ~0.85 U) moves ~3.4 cells between slices, and
    // trilinear interpolation in t blends two displaced vortices instead of moving one.
    const pv::CorelineRoughness coarse = roughness(frames, 4, coarseLines);
    INFO("fine: " << fine.rmsCells << " cells over " << fine.lines << " corelines (" << fineLines << " lines); coarse: "
                  << coarse.rmsCells << " cells over " << coarse.lines << " corelines (" << coarseLines << " lines)");
    CHECK(fine.lines >= 4);
    CHECK(coarse.lines >= 4);
    CHECK(fine.rmsCells < 0.02);
    CHECK(coarse.rmsCells > 10 * fine.rmsCells);

    // Real solver output in its own units: v -> c v still gives the same lines and the same image.
    pv::ReaderOptions ro;
    ro.dt = kH;
    // Its image is as sensitive to one rounding of v as to a change of units: the check measures that first.
    pvtest::checkScaling(pv::readVolume(*pv::openTimeSeries(frames, ro)), "a", "the Gerris street", true);
}
