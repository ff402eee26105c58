// Objective cores and Liutex lines through the front ends: --observer optimal on snapshots of a steady vortex seen by
// a turning, drifting observer (dv/dt from the neighbouring snapshots) gives the turned axis at every step where
// --w a and --w Da do not; a steady series gives its Sujudi-Haimes cores back; --w liutex finds the Burgers axis;
// extract, render and convert take the options and refuse what has no meaning in one line.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_run.h"
#include "container/pvb_series.h"
#include "converter/field_io.h"
#include "core/extract.h"
#include "core/vtk_write.h"
#include "input/extract_input.h"
#include "input/input.h"
#include "observer_fields.h"
#include "test_bytes.h"

using Catch::Contains;

namespace {

constexpr double kDt = 0.05;
constexpr int kSteps = 5;
const pv::Dims kDims{36, 36, 36};

// The snapshots of `f` at t = k kDt, written as NRRD (no time recorded: --dt gives the axis).
void writeSnapshots(const pvtest::TurningVortex& f, const std::string& dir) {
    for (int k = 0; k < kSteps; ++k) pv::writeNrrd(dir + "/tv-" + std::to_string(k) + ".nhdr", f.sample(k * kDt, kDims));
}

pv::InputOptions series(const std::string& dir, const std::string& w, const std::string& observer, int step) {
    pv::InputOptions in;
    in.input = dir + "/tv-*.nhdr";
    in.series = true;
    in.dt = kDt;
    in.dtGiven = true;
    in.w = w;
    in.observer = observer;
    in.time = step * kDt;
    in.timeGiven = true;
    return in;
}

// The p95 distance, in voxels, from the line through p along unit a of the points within `near` voxels of it.
struct Near {
    double p95 = INFINITY;
    std::size_t count = 0;
};
Near nearLine(const pv::ExtractResult& r, const pv::Vec3d& p, const pv::Vec3d& a, double voxel, double near = 3) {
    std::vector<double> d;
    for (const auto& l : r.lines)
        for (const auto& x : l.points) {
            const pv::Vec3d q{x[0] - p[0], x[1] - p[1], x[2] - p[2]};
            const double t = q[0] * a[0] + q[1] * a[1] + q[2] * a[2];
            const double e =
                std::sqrt(std::pow(q[0] - t * a[0], 2) + std::pow(q[1] - t * a[1], 2) + std::pow(q[2] - t * a[2], 2)) / voxel;
            if (e < near) d.push_back(e);
        }
    Near n;
    n.count = d.size();
    if (!d.empty()) {
        std::sort(d.begin(), d.end());
        n.p95 = d[std::min(d.size() - 1, std::size_t(0.95 * double(d.size())))];
    }
    return n;
}

std::vector<pv::Vec3d> pointsOf(const pv::ExtractResult& r) {
    std::vector<pv::Vec3d> p;
    for (const auto& l : r.lines) p.insert(p.end(), l.points.begin(), l.points.end());
    return p;
}

// The largest distance from a point of `a` to the nearest point of `b`.
double worstNearest(const std::vector<pv::Vec3d>& a, const std::vector<pv::Vec3d>& b) {
    double worst = 0;
    for (const auto& x : a) {
        double best = INFINITY;
        for (const auto& y : b) best = std::min(best, std::hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2]));
        worst = std::max(worst, best);
    }
    return worst;
}

}  // namespace

TEST_CASE("objective cores of snapshots seen by a turning, drifting observer lie on the turned axis at every step", "[observer][series]") {
    const pvtest::TurningVortex f;
    pvtest::TempDir dir;
    writeSnapshots(f, dir.path.string());
    const double voxel = 2.0 / (kDims[0] - 1);
    for (int k = 0; k < kSteps; ++k) {
        const double t = k * kDt;
        const pv::Vec3d p = f.axisPoint(t), a = f.axisDirection(t);
        const Near objective = nearLine(pv::extractInput(series(dir.path.string(), "Da", "optimal", k), false, pv::lineOptions(pv::Settings{})), p, a, voxel);
        INFO("step " << k << ": objective p95 " << objective.p95 << " voxel over " << objective.count << " points");
        CHECK(objective.count > 35);  // the axis crosses about 40 cell layers
        CHECK(objective.p95 <= 0.1);
        // The observer's own cores (v || a, v || Da) are elsewhere: off by more than half a voxel, or mostly absent.
        const Near plain = nearLine(pv::extractInput(series(dir.path.string(), "a", "none", k), false, pv::lineOptions(pv::Settings{})), p, a, voxel);
        const Near material = nearLine(pv::extractInput(series(dir.path.string(), "Da", "none", k), false, pv::lineOptions(pv::Settings{})), p, a, voxel);
        INFO("v || a p95 " << plain.p95 << " over " << plain.count << ", v || Da p95 " << material.p95 << " over "
                           << material.count);
        CHECK((plain.p95 > 0.5 || plain.count < objective.count / 2));
        CHECK((material.p95 > 0.5 || material.count < objective.count / 2));
    }
}

TEST_CASE("a steady series gives its Sujudi-Haimes cores back under the optimal observer", "[observer][series]") {
    pvtest::TurningVortex f;
    f.omega = 0, f.drift = f.bend = {0, 0, 0};  // the lab frame: every snapshot is the same field
    pvtest::TempDir dir;
    writeSnapshots(f, dir.path.string());
    const pv::ExtractResult sh = pv::extractInput(series(dir.path.string(), "a", "none", 2), false, pv::lineOptions(pv::Settings{}));
    const pv::ExtractResult objective = pv::extractInput(series(dir.path.string(), "a", "optimal", 2), false, pv::lineOptions(pv::Settings{}));
    const std::vector<pv::Vec3d> a = pointsOf(sh), b = pointsOf(objective);
    REQUIRE(a.size() > 35);
    CHECK(b.size() == a.size());
    const double voxel = 2.0 / (kDims[0] - 1);
    // dv/dt is exactly 0, so the observer is the identity: w~ = Jv, in double against the derivation's float, so
    // the points move by rounding only (measured 0.003 voxel: the cubic polish moves a root with w's last bits).
    CHECK(worstNearest(a, b) <= 0.01 * voxel);
    CHECK(worstNearest(b, a) <= 0.01 * voxel);
}

TEST_CASE("Liutex core lines of the burgers data set lie on its axis, through extract and a container", "[liutex][cli]") {
    pv::InputOptions in;
    in.input = "burgers";
    in.w = "liutex";
    // The strength criterion weighs |grad R|, which vanishes by symmetry on a Liutex core: it is given as 0.
    pv::Settings settings;
    settings.render.minStrength = 0;
    const pv::LineOptions lo = pv::lineOptions(settings);
    const pv::ExtractResult r = pv::extractInput(in, false, lo);
    const double voxel = 2.0 / 63;
    const Near n = nearLine(r, {0, 0, 0}, {0, 0, 1}, voxel);
    INFO("p95 " << n.p95 << " voxel over " << n.count << " points");
    CHECK(n.count > 55);  // the axis crosses 63 cell layers
    CHECK(n.p95 <= 0.1);
    // Every point lies on the axis: where R = 0 there is no Liutex (its nodes are left out as no fluid), so the rim
    // of the rotating core, where R falls to 0, has no lines either.
    CHECK(n.count == pointsOf(r).size());
    // With the default criterion the axis is gone (its cells' corners see one R): the reason for 0 above.
    CHECK(nearLine(pv::extractInput(in, false, pv::lineOptions(pv::Settings{})), {0, 0, 0}, {0, 0, 1}, voxel).count == 0);

    pvtest::Scratch s;
    pvtest::Run e = pvtest::pvcast(s, "extract burgers --w liutex --min-strength 0 -q -o " + (s / "l.vtk"));
    INFO(e.err);
    REQUIRE(e.status == 0);
    pv::writeVtkLines(s / "lib.vtk", r);
    CHECK(pvtest::slurp(s / "l.vtk") == pvtest::slurp(s / "lib.vtk"));
    // Through the streaming converter: the pair is made first and converted as v and a w file.
    pvtest::Run c = pvtest::pvcast(s, "convert burgers --w liutex --min-strength 0 -q -o " + (s / "l.pvb"));
    INFO(c.err);
    REQUIRE(c.status == 0);
    pv::InputOptions box;
    box.input = s / "l.pvb";
    const Near fromContainer = nearLine(pv::extractInput(box, false, lo), {0, 0, 0}, {0, 0, 1}, voxel);
    CHECK(fromContainer.count > 55);
    CHECK(fromContainer.p95 <= 0.1);
    pvtest::Run rr = pvtest::pvcast(s, "render burgers --w liutex --min-strength 0 --backend cpu --width 64 --height 48 -q -o " + (s / "l.png"));
    INFO(rr.err);
    CHECK(rr.status == 0);
}

TEST_CASE("extract, render and convert take --observer on series snapshots and refuse it where it has no meaning", "[observer][cli]") {
    const pvtest::TurningVortex f;
    pvtest::Scratch s;
    const std::string dir = s / "snap";
    std::filesystem::create_directories(dir);
    writeSnapshots(f, dir);
    const std::string glob = "'" + dir + "/tv-*.nhdr' --series --dt 0.05";
    pvtest::Run e = pvtest::pvcast(s, "extract " + glob + " --time 0.1 --observer optimal --observer-radius 2 -q -o " + (s / "o.vtk"));
    INFO(e.err);
    REQUIRE(e.status == 0);
    pv::writeVtkLines(s / "lib.vtk", pv::extractInput(series(dir, "a", "optimal", 2), false, pv::lineOptions(pv::Settings{})));
    CHECK(pvtest::slurp(s / "o.vtk") == pvtest::slurp(s / "lib.vtk"));
    // Another radius is another observer: other (here: nearby) lines.
    pvtest::Run e4 = pvtest::pvcast(s, "extract " + glob + " --time 0.1 --observer optimal --observer-radius 4 -q -o " + (s / "o4.vtk"));
    REQUIRE(e4.status == 0);
    CHECK(pvtest::slurp(s / "o4.vtk") != pvtest::slurp(s / "o.vtk"));

    pvtest::Run r = pvtest::pvcast(s, "render " + glob + " --time 0.1 --observer optimal --backend cpu --width 64 --height 48 -q -o " + (s / "o.png"));
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK(std::filesystem::exists(s / "o.png"));

    // A series converts step by step, each step's pair from its neighbouring snapshots; the index says which w.
    pvtest::Run c = pvtest::pvcast(s, "convert " + glob + " --observer optimal -q -o " + (s / "o.pvb"));
    INFO(c.err);
    REQUIRE(c.status == 0);
    const pv::PvbSeries idx(s / "o.pvb");
    CHECK_THAT(idx.index().w, Contains("--observer optimal, radius 2"));
    pv::InputOptions box;
    box.input = s / "o.pvb";
    box.time = 0.1;
    box.timeGiven = true;
    const Near fromContainer = nearLine(pv::extractInput(box, false, pv::lineOptions(pv::Settings{})), f.axisPoint(0.1), f.axisDirection(0.1),
                                        2.0 / (kDims[0] - 1));
    CHECK(fromContainer.count > 35);
    CHECK(fromContainer.p95 <= 0.1);

    pvtest::requireCleanFailure(pvtest::pvcast(s, "extract '" + dir + "/tv-0.nhdr' --observer optimal -o " + (s / "x.vtk")),
                                "needs a time series of 3D snapshots");
    pvtest::requireCleanFailure(pvtest::pvcast(s, "extract " + (s / "o.pvb") + " --observer optimal -o " + (s / "x.vtk")),
                                "a container keeps it only near the plain cores");
    pvtest::requireCleanFailure(pvtest::pvcast(s, "render " + glob + " --observer optimal --w b -o " + (s / "x.png")),
                                "takes w = a or Da");
    pvtest::requireCleanFailure(pvtest::pvcast(s, "extract " + glob + " --observer optimal --observer-radius 0 -o " + (s / "x.vtk")),
                                "--observer-radius");
    pvtest::requireCleanFailure(pvtest::pvcast(s, "extract " + glob + " --observer sideways -o " + (s / "x.vtk")), "--observer");
    pvtest::requireCleanFailure(pvtest::pvcast(s, "convert " + glob + " --time 0.1 --observer optimal -o " + (s / "x.nrrd")),
                                "--time");
    CHECK(!std::filesystem::exists(s / "x.vtk"));
    CHECK(!std::filesystem::exists(s / "x.png"));
}
