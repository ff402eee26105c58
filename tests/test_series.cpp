// 3D time series: the time axis, the material acceleration Da on an unsteady field with known lines, series
// containers (conversion, resumption, steps), the CLI's --time and extract --all-times with track ids.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.h"
#include "container/pvb_series.h"
#include "container/sparse_source.h"
#include "converter/field_io.h"
#include "converter/series_convert.h"
#include "core/error.h"
#include "core/extract.h"
#include "core/json.h"
#include "core/line_tracks.h"
#include "core/mask.h"
#include "input/convert_input.h"
#include "input/extract_input.h"
#include "input/input.h"
#include "input/scene.h"
#include "render/frame_renderer.h"
#include "test_bytes.h"

namespace fs = std::filesystem;
using Catch::Contains;

namespace {

// The moving center seen as a 3D series: at time t, v(x, y, z) = (-y + t/2 - 1, x + t/2 - 1, 1) on about [-2, 2]^2 x [0, 1].
// dv/dt = (1/2, 1/2, 0) and Jv = (-x - t/2 + 1, -y + t/2 - 1, 0), so Da = (3/2 - t/2 - x, t/2 - 1/2 - y, 0): v x Da
// vanishes exactly where Da does, on the line x = 3/2 - t/2, y = t/2 - 1/2 parallel to z (the space-time moving
// center's line, seen one time at a time). The steady criterion's a = Jv vanishes elsewhere: x = 1 - t/2, y = t/2 - 1.
// v is linear in x, y and t, so every finite difference is exact and the lines are the closed form's.
constexpr double kDt = 0.25;
constexpr int kSteps = 5;

pv::Grid movingCenterAt(double t) {
    pv::Lattice L;
    L.dims = {33, 33, 9};
    L.origin = {-1.97, -1.94, 0};  // off the lines: a line along a lattice edge would lie in faces
    L.spacing = {0.125, 0.125, 0.125};
    pv::Grid g(L, 3);
    for (int k = 0; k < 9; ++k)
        for (int j = 0; j < 33; ++j)
            for (int i = 0; i < 33; ++i) {
                const pv::Vec3d x = L.world(i, j, k);
                float* p = g.at(i, j, k);
                p[0] = float(-x[1] + t / 2 - 1);
                p[1] = float(x[0] + t / 2 - 1);
                p[2] = 1.f;
            }
    return g;
}

std::vector<std::string> writeFrames(const pvtest::TempDir& dir) {
    std::vector<std::string> paths;
    for (int k = 0; k < kSteps; ++k) {
        paths.push_back(dir.file("mc-" + std::to_string(k) + ".nhdr"));
        pv::writeNrrd(paths.back(), movingCenterAt(k * kDt));
    }
    return paths;
}

// The largest distance, in voxels of the xy spacing, of any line point from the vertical line through (x, y).
double worstDistance(const pv::ExtractResult& r, double x, double y) {
    double worst = 0;
    for (const pv::PolyLine& l : r.lines)
        for (const pv::Vec3d& p : l.points) worst = std::max(worst, std::hypot(p[0] - x, p[1] - y) / 0.125);
    return worst;
}

std::size_t pointCount(const pv::ExtractResult& r) {
    std::size_t n = 0;
    for (const pv::PolyLine& l : r.lines) n += l.points.size();
    return n;
}

pv::ExtractResult linesOfContainer(const std::string& path) {
    pv::PvbFile file(path);
    pv::SparseSource src(file);
    pv::FieldSet fs = pv::denseFields(src);
    pv::FaceFlags faces = pv::computeFaceFlags(fs);
    pv::restrictToActive(faces, src);
    return pv::extractLines(fs, faces);
}

pv::InputOptions seriesInput(const std::string& glob, const std::string& w) {
    pv::InputOptions in;
    in.input = glob;
    in.series = true;
    in.dt = kDt;
    in.w = w;
    return in;
}

}  // namespace

TEST_CASE("the time axis picks the nearest step and refuses times outside it", "[series]") {
    const pv::TimeAxis axis({0, 0.5, 1.5, 2}, "test");
    CHECK(axis.nearest(0) == 0);
    CHECK(axis.nearest(0.26) == 1);
    CHECK(axis.nearest(1.0) == 1);  // equally near 0.5 and 1.5: the earlier
    CHECK(axis.nearest(1.01) == 2);
    CHECK(axis.nearest(2) == 3);
    CHECK_THROWS_WITH(axis.nearest(2.1), Contains("outside the series' t = 0 .. 2 (4 steps)"));
    CHECK_THROWS_WITH(axis.nearest(-0.1), Contains("outside"));
    CHECK_THROWS_WITH(axis.nearest(std::nan("")), Contains("outside"));
    CHECK_THROWS_WITH(pv::TimeAxis({0, 1, 1}, "f"), Contains("step 2 is at t = 1, not after step 1"));
    CHECK_THROWS_AS(pv::TimeAxis({}, "f"), pv::Error);
}

TEST_CASE("time-derivative stencils are exact for quadratics on uneven steps", "[series]") {
    const std::vector<double> t{0, 0.3, 1.0, 1.2, 2.5};
    const pv::TimeAxis axis(t, "test");
    auto f = [](double x) { return 2 + 3 * x - 1.5 * x * x; };
    auto df = [](double x) { return 3 - 3 * x; };
    for (std::size_t k = 0; k < t.size(); ++k) {
        const pv::TimeStencil s = pv::timeDerivativeStencil(axis, k);
        REQUIRE(s.count == 3);
        double d = 0;
        for (int a = 0; a < 3; ++a) d += s.weight[a] * f(t[s.step[a]]);
        CHECK(d == Approx(df(t[k])).epsilon(1e-12));
    }
    // Even steps: central differences weigh the middle step nothing, and the ends are one-sided.
    const pv::TimeStencil mid = pv::timeDerivativeStencil(pv::TimeAxis({0, 1, 2}, "t"), 1);
    CHECK(mid.weight[0] == Approx(-0.5));
    CHECK(mid.weight[1] == Approx(0).margin(1e-15));
    CHECK(mid.weight[2] == Approx(0.5));
    const pv::TimeStencil end = pv::timeDerivativeStencil(pv::TimeAxis({0, 1, 2}, "t"), 0);
    CHECK(end.weight[0] == Approx(-1.5));
    CHECK(end.weight[1] == Approx(2));
    CHECK(end.weight[2] == Approx(-0.5));
    const pv::TimeStencil two = pv::timeDerivativeStencil(pv::TimeAxis({1, 3}, "t"), 1);
    CHECK(two.count == 2);
    CHECK(two.weight[1] == Approx(0.5));
    CHECK_THROWS_WITH(pv::timeDerivativeStencil(pv::TimeAxis({1}, "t"), 0), Contains("at least 2 steps"));
}

TEST_CASE("Da lines of the unsteady moving center are the closed form's at every step, a lines are not", "[series]") {
    pvtest::TempDir dir;
    writeFrames(dir);
    const std::string index = dir.file("mc.pvb");
    const pv::SeriesFrames frames = pv::seriesFrames(dir.file("mc-*.nhdr"), pv::readerOptions(seriesInput("", "Da")), false);
    REQUIRE(frames.axis.size() == kSteps);
    CHECK(frames.axis.times()[4] == Approx(1.0));
    pv::ConvertOptions o;
    o.w = pv::WChoice::parse("Da");
    REQUIRE(o.w.kind == pv::WChoice::Material);
    const pv::SeriesConvertStats st = pv::convertSeries(frames, pv::readerOptions(seriesInput("", "Da")), index, o);
    CHECK(st.converted == std::size_t(kSteps));

    pv::PvbSeries series(index);
    REQUIRE(series.size() == std::size_t(kSteps));
    CHECK(series.index().w == "Da");
    CHECK(series.lattice().dims == pv::Dims{33, 33, 9});
    for (int k = 0; k < kSteps; ++k) {
        const double t = k * kDt;
        CHECK(series.axis().times()[std::size_t(k)] == Approx(t));
        auto step = series.openStep(std::size_t(k));
        CHECK(step->info().wKind == 3);
        CHECK_THAT(step->info().provenance, Contains("w: Da"));
        // The first and last steps take one-sided differences, exact here as well.
        const pv::ExtractResult r = linesOfContainer(series.stepPath(std::size_t(k)));
        INFO("step " << k);
        REQUIRE(pointCount(r) >= 9);
        CHECK(worstDistance(r, 1.5 - t / 2, t / 2 - 0.5) < 1e-3);
        for (const pv::PolyLine& l : r.lines)
            for (int c : l.cls) CHECK(c == 1);  // J's eigenvalues are +-i: a vortex coreline

        // The dense path over the snapshots gives the container's lines.
        pv::InputOptions in = seriesInput(dir.file("mc-*.nhdr"), "Da");
        in.time = t;
        in.timeGiven = true;
        pv::FieldSet fs = pv::loadFields(in, false);
        pv::ExtractResult dense = pv::extractLines(fs, pv::computeFaceFlags(fs));
        CHECK(pointCount(dense) == pointCount(r));
        CHECK(worstDistance(dense, 1.5 - t / 2, t / 2 - 0.5) < 1e-3);

        // The steady criterion finds the other line: Da is not a.
        in.w = "a";
        fs = pv::loadFields(in, false);
        pv::ExtractResult steady = pv::extractLines(fs, pv::computeFaceFlags(fs));
        REQUIRE(pointCount(steady) >= 9);
        CHECK(worstDistance(steady, 1 - t / 2, t / 2 - 1) < 1e-3);
        CHECK(worstDistance(r, 1 - t / 2, t / 2 - 1) > 5);
    }
}

TEST_CASE("a series conversion resumes: unchanged steps are kept, a changed snapshot converts its neighbours again", "[series]") {
    pvtest::TempDir dir;
    const std::vector<std::string> paths = writeFrames(dir);
    const std::string index = dir.file("mc.pvb");
    const pv::ReaderOptions ro = pv::readerOptions(seriesInput("", "Da"));
    pv::ConvertOptions o;
    o.w = pv::WChoice::parse("Da");
    pv::convertSeries(pv::seriesFrames(dir.file("mc-*.nhdr"), ro, false), ro, index, o);
    const std::string firstStep = pv::seriesStepPath(index, 0);
    const auto before = fs::last_write_time(firstStep);
    pv::SeriesConvertStats again = pv::convertSeries(pv::seriesFrames(dir.file("mc-*.nhdr"), ro, false), ro, index, o);
    CHECK(again.reused == std::size_t(kSteps));
    CHECK(again.converted == 0);
    CHECK(fs::last_write_time(firstStep) == before);

    // Snapshot 3 changes (rewritten): dv/dt at steps 2 and 4 reads it, and so does step 3 itself.
    pv::writeNrrd(paths[3], movingCenterAt(3 * kDt));
    std::vector<std::size_t> converted;
    pv::convertSeries(pv::seriesFrames(dir.file("mc-*.nhdr"), ro, false), ro, index, o,
                      [&](std::size_t k, const pv::ConvertStats&, bool reused) {
                          if (!reused) converted.push_back(k);
                      });
    CHECK(converted == std::vector<std::size_t>{2, 3, 4});
    // Other options convert everything again; a shorter series removes the steps it no longer names.
    o.w = pv::WChoice::parse("a");
    fs::remove(paths[4]);
    fs::remove(fs::path(paths[4]).replace_extension(".raw"));
    pv::SeriesConvertStats shorter = pv::convertSeries(pv::seriesFrames(dir.file("mc-*.nhdr"), ro, false), ro, index, o);
    CHECK(shorter.converted == 4);
    CHECK(pv::PvbSeries(index).size() == 4);
    CHECK(!fs::exists(pv::seriesStepPath(index, 4)));
}

TEST_CASE("one renderer moves across a series' steps, reads the next one ahead, and draws what fresh ones do", "[series]") {
    pvtest::TempDir dir;
    writeFrames(dir);
    const std::string index = dir.file("mc.pvb");
    const pv::ReaderOptions ro = pv::readerOptions(seriesInput("", "Da"));
    pv::ConvertOptions o;
    o.w = pv::WChoice::parse("Da");
    pv::convertSeries(pv::seriesFrames(dir.file("mc-*.nhdr"), ro, false), ro, index, o);
    pv::InputOptions in;
    in.input = index;
    for (double budget : {0.0, 1.55}) {  // in core, and paged through a pool of 4 bricks
        INFO("budget " << budget << " MiB");
        pv::RendererOptions opts;
        opts.backend = "cpu";
        opts.vramBudgetMiB = budget;
        pv::FrameRenderer r(pv::openScene(in, false, false), opts);
        REQUIRE(r.times());
        CHECK(r.times()->size() == std::size_t(kSteps));
        pv::RenderOptions f;
        f.width = 48, f.height = 36;
        f.time = 0;
        CHECK(r.render(f).stats.paging.paged == (budget > 0));
        CHECK(r.step() == 0);
        r.prefetch(0.3);  // step 1, read ahead on a worker
        for (int i = 0; i < 400 && r.prefetchedBricks() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        const std::size_t ahead = r.prefetchedBricks();
        CHECK(ahead > 0);
        f.time = 0.25;
        const pv::Image moved = r.render(f).image;
        CHECK(r.step() == 1);
        // The frame took what was read ahead: all of it in core, the bricks its rays reached when paged.
        if (budget == 0) CHECK(r.prefetchedBricks() == 0);
        else CHECK(r.prefetchedBricks() < ahead);
        pv::FrameRenderer fresh(pv::openScene(in, false, false), opts);
        CHECK(fresh.render(f).image.rgba == moved.rgba);
        // Back to a step read before, and a time outside the series.
        f.time = 0;
        CHECK(r.render(f).image.rgba == fresh.render(f).image.rgba);
        f.time = 2;
        CHECK_THROWS_WITH(r.render(f), Contains("outside the series' t = 0 .. 1"));
    }
    // A single field has no time to pick.
    pv::InputOptions single;
    single.input = dir.file("mc-0.nhdr");
    pv::RendererOptions cpu;
    cpu.backend = "cpu";
    pv::FrameRenderer one(pv::openScene(single, false, false), cpu);
    pv::RenderOptions f;
    f.width = 16, f.height = 16;
    f.time = 0;
    CHECK_THROWS_WITH(one.render(f), Contains("this input is a single field"));
}

TEST_CASE("series inputs refuse what has no meaning for them, in one line", "[series]") {
    pvtest::TempDir dir;
    pv::writeNrrd(dir.file("one.nhdr"), movingCenterAt(0));
    const pv::ReaderOptions ro = pv::readerOptions(seriesInput("", "Da"));
    pv::ConvertOptions o;
    o.w = pv::WChoice::parse("Da");
    CHECK_THROWS_WITH(pv::convertSeries(pv::seriesFrames(dir.file("one.nhdr"), ro, false), ro, dir.file("s.pvb"), o),
                      Contains("at least 2 steps"));
    CHECK(!fs::exists(dir.file("s.pvb")));
    // Da on a single field: there is no dv/dt.
    pv::InputOptions single;
    single.input = dir.file("one.nhdr");
    single.w = "Da";
    CHECK_THROWS_WITH(pv::loadFields(single, false), Contains("w = Da needs a time series"));
    // A damaged index is named.
    std::ofstream(dir.file("bad.pvb")) << "PVSERIES\n{\"version\": 1, \"dims\": [2, 2]}";
    CHECK(pv::isPvbSeries(dir.file("bad.pvb")));
    CHECK_THROWS_WITH(pv::PvbSeries(dir.file("bad.pvb")), Contains("is not a valid series index"));
}

TEST_CASE("track ids follow lines from step to step and new lines get new ids", "[series]") {
    pv::Lattice L;
    L.spacing = {0.1, 0.1, 0.1};
    auto line = [](double x, double y) {
        pv::PolyLine l;
        for (int k = 0; k <= 10; ++k) l.points.push_back({x, y, 0.1 * k});
        return l;
    };
    std::vector<pv::PolyLine> a{line(0, 0), line(1, 0)};
    long long next = 0;
    pv::assignTracks({}, a, L, next);
    CHECK(a[0].track == 0);
    CHECK(a[1].track == 1);
    // Both lines move by 0.2 (2 cells), in the other order; a third appears far from both.
    std::vector<pv::PolyLine> b{line(1.2, 0), line(0.2, 0), line(5, 5)};
    pv::assignTracks(a, b, L, next);
    CHECK(b[0].track == 1);
    CHECK(b[1].track == 0);
    CHECK(b[2].track == 2);
    // A line that moved 5 cells is a new one; the nearer of two candidates wins the track.
    std::vector<pv::PolyLine> c{line(0.7, 0), line(0.3, 0)};
    pv::assignTracks(b, c, L, next);
    CHECK(c[1].track == 0);  // 1 cell from the line at 0.2
    CHECK(c[0].track == 3);  // 5 cells from 0.2 and 1.2: new
    // Scaling the domain (spacing and lines) changes nothing.
    pv::Lattice L10 = L;
    L10.spacing = {1, 1, 1};
    std::vector<pv::PolyLine> a10{line(0, 0), line(10, 0)}, b10{line(12, 0), line(2, 0), line(50, 50)};
    long long n10 = 0;
    pv::assignTracks({}, a10, L10, n10);
    pv::assignTracks(a10, b10, L10, n10);
    CHECK(b10[0].track == 1);
    CHECK(b10[1].track == 0);
    CHECK(b10[2].track == 2);
}

TEST_CASE("the CLI converts a series, lists its times, renders a time and extracts every step with tracks", "[series][cli]") {
    pvtest::Scratch s;
    for (int k = 0; k < kSteps; ++k) pv::writeNrrd(s / ("mc-" + std::to_string(k) + ".nhdr"), movingCenterAt(k * kDt));
    const std::string glob = "'" + (s / "mc-*.nhdr") + "'";
    pvtest::Run c = pvtest::pvcast(s, "convert " + glob + " --series --dt 0.25 --w Da -o " + (s / "mc.pvb"));
    INFO(c.err);
    REQUIRE(c.status == 0);
    CHECK_THAT(c.out, Contains("step 5/5 (t = 1)"));

    pvtest::Run info = pvtest::pvcast(s, "info " + (s / "mc.pvb") + " --json");
    REQUIRE(info.status == 0);
    const pv::Json j = pv::Json::parse(info.out);
    REQUIRE(j["times"].size() == std::size_t(kSteps));
    CHECK(j["times"][2].get<double>() == Approx(0.5));
    CHECK(j["provenance_w"] == "Da");
    CHECK(j["steps"] == kSteps);

    pvtest::Run r = pvtest::pvcast(s, "render " + (s / "mc.pvb") + " --time 0.6 --width 64 --height 48 -q -o " + (s / "t.png"));
    INFO(r.err);
    CHECK(r.status == 0);
    pvtest::requireCleanFailure(
        pvtest::pvcast(s, "render " + (s / "mc.pvb") + " --time 1.5 -o " + (s / "late.png")), "outside the series' t = 0 .. 1");
    CHECK(!fs::exists(s / "late.png"));
    pvtest::requireCleanFailure(pvtest::pvcast(s, "render " + (s / "mc-0.nhdr") + " --time 1 -o " + (s / "x.png")),
                                "is a single field");
    pvtest::requireCleanFailure(pvtest::pvcast(s, "extract " + (s / "mc-0.nhdr") + " --w Da -o " + (s / "x.vtk")),
                                "w = Da needs a time series");

    pvtest::Run e = pvtest::pvcast(s, "extract " + (s / "mc.pvb") + " --all-times -o " + (s / "lines.vtk"));
    INFO(e.err);
    REQUIRE(e.status == 0);
    CHECK_THAT(e.out, Contains("1 continuing a line of the step before"));
    const pv::Json files = pv::Json::parse(pvtest::slurp(s / "lines.vtk.series"));
    CHECK(files["file-series-version"] == "1.0");
    REQUIRE(files["files"].size() == std::size_t(kSteps));
    CHECK(files["files"][4]["time"].get<double>() == Approx(1.0));
    for (int k = 0; k < kSteps; ++k) {
        const std::string vtk = pvtest::slurp(s / files["files"][std::size_t(k)]["name"].get<std::string>());
        REQUIRE_THAT(vtk, Contains("SCALARS track_id int 1"));
        // One line, tracked from the first step to the last: every point carries track 0.
        const std::string ids = vtk.substr(vtk.find("SCALARS track_id"));
        CHECK(ids.find("\n1\n") == std::string::npos);
        CHECK(ids.find("\n0\n") != std::string::npos);
    }
    // The snapshots themselves, without a container, give the same lines at a time.
    pvtest::Run d = pvtest::pvcast(s, "extract " + glob + " --series --dt 0.25 --w Da --time 0.5 -o " + (s / "d.vtk"));
    pvtest::Run p = pvtest::pvcast(s, "extract " + (s / "mc.pvb") + " --time 0.5 -o " + (s / "p.vtk"));
    REQUIRE(d.status == 0);
    REQUIRE(p.status == 0);
    CHECK(pvtest::slurp(s / "d.vtk") == pvtest::slurp(s / "p.vtk"));
    // VTK XML line files per step carry the tracks too.
    pvtest::Run x = pvtest::pvcast(s, "extract " + (s / "mc.pvb") + " --all-times -q -o " + (s / "xml.vtp"));
    REQUIRE(x.status == 0);
    CHECK_THAT(pvtest::slurp(s / "xml-00004.vtp"), Contains("Name=\"track_id\""));
    CHECK(pv::Json::parse(pvtest::slurp(s / "xml.vtp.series"))["files"][0]["name"] == "xml-00000.vtp");
}

TEST_CASE("every step through the one library call: snapshots and their container give the same lines and tracks", "[series]") {
    pvtest::TempDir dir;
    writeFrames(dir);
    const pv::InputOptions snaps = seriesInput(dir.file("mc-*.nhdr"), "Da");
    pv::ConvertOptions co = pv::convertOptions(snaps, pv::ConvertParams{});
    pv::convertSeries(pv::inputFrames(snaps), pv::readerOptions(snaps), dir.file("mc.pvb"), co);
    pv::InputOptions index;
    index.input = dir.file("mc.pvb");
    std::vector<pv::ExtractResult> dense, sparse;
    std::vector<double> times;
    pv::extractAllTimes(snaps, pv::LineOptions{}, [&](std::size_t k, double t, pv::ExtractResult& r, std::size_t continued) {
        CHECK(k == dense.size());
        CHECK(continued == (k == 0 ? 0u : r.lines.size()));  // the one line continues from step to step
        times.push_back(t);
        dense.push_back(r);
    });
    pv::extractAllTimes(index, pv::LineOptions{}, [&](std::size_t, double, pv::ExtractResult& r, std::size_t) {
        sparse.push_back(r);
    });
    REQUIRE(dense.size() == std::size_t(kSteps));
    REQUIRE(sparse.size() == std::size_t(kSteps));
    for (int k = 0; k < kSteps; ++k) {
        const pv::ExtractResult& a = dense[std::size_t(k)];
        const pv::ExtractResult& b = sparse[std::size_t(k)];
        CHECK(times[std::size_t(k)] == Approx(k * kDt));
        REQUIRE(a.lines.size() == 1);
        REQUIRE(b.lines.size() == 1);
        CHECK(a.lines[0].track == 0);
        CHECK(b.lines[0].track == 0);
        CHECK(pointCount(a) == pointCount(b));
        const double t = k * kDt;
        CHECK(worstDistance(b, 1.5 - t / 2, t / 2 - 0.5) < 0.01);
        // One step at its time is the same call's step: extractInput with --time.
        pv::InputOptions at = index;
        at.time = t;
        at.timeGiven = true;
        CHECK(pointCount(pv::extractInput(at, false, pv::LineOptions{})) == pointCount(b));
    }
    index.timeGiven = true;
    CHECK_THROWS_WITH(pv::extractAllTimes(index, pv::LineOptions{}, [](std::size_t, double, pv::ExtractResult&, std::size_t) {}),
                      "--all-times extracts every step; --time picks one");
}
