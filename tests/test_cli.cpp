// End-to-end tests of the pvcast binary: good runs write their files, bad input gets one line and no output.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "cli/command_line.h"
#include "cli_run.h"
#include "core/json.h"

namespace fs = std::filesystem;

namespace {

using pvtest::Run;
using pvtest::Scratch;
using pvtest::pvcast;
using pvtest::requireCleanFailure;
using pvtest::slurp;
using pvtest::writeFloats;

// What stands at a failing run's output path before the run, and must stand there after it: a failed run neither
// replaces, truncates nor removes an earlier output.
const std::string kPrevious = "an earlier output, which a failing run must leave as it was\n";

void putPrevious(const std::string& path) { std::ofstream(path, std::ios::binary) << kPrevious; }

// A run that fails on `target`: one line mentioning `mentions`, and target's earlier content is still there.
void requireFailureKeeps(const Scratch& s, const std::string& args, const std::string& mentions, const std::string& target) {
    putPrevious(target);
    requireCleanFailure(pvcast(s, args), mentions);
    CHECK(slurp(target) == kPrevious);
}

}  // namespace

TEST_CASE("generate, render and extract write their outputs", "[cli]") {
    Scratch s;
    Run g = pvcast(s, "generate moving-center --dims 24 24 24 -o " + (s / "mc.nhdr"));
    REQUIRE(g.status == 0);
    REQUIRE(fs::exists(s / "mc.nhdr"));
    REQUIRE(fs::exists(s / "mc.raw"));
    Run r = pvcast(s, (s / "mc.nhdr") + " --width 64 --height 48 -o " + (s / "mc.png"));
    CHECK(r.status != 0);  // the subcommand is missing: CLI11 says so
    r = pvcast(s, "render " + (s / "mc.nhdr") + " --width 64 --height 48 -o " + (s / "mc.png"));
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(fs::file_size(s / "mc.png") > 100);
    Run e = pvcast(s, "extract " + (s / "mc.nhdr") + " -o " + (s / "mc.vtk"));
    INFO(e.err);
    REQUIRE(e.status == 0);
    CHECK(e.out.find("1 lines (1 vortex corelines") != std::string::npos);
    CHECK(slurp(s / "mc.vtk").find("POLYDATA") != std::string::npos);
    // The same field as raw float32 with its geometry on the command line renders too.
    Run g2 = pvcast(s, "generate moving-center --dims 24 24 24 -o " + (s / "mc-bare.raw"));
    REQUIRE(g2.status == 0);
    double h = 4.0 / 23;
    Run r2 = pvcast(s, "render " + (s / "mc-bare.raw") + " --dims 24 24 24 --origin -2 -2 0 --spacing " + std::to_string(h) +
                           " " + std::to_string(h) + " " + std::to_string(h) + " --width 32 --height 32 -q -o " + (s / "raw.png"));
    INFO(r2.err);
    CHECK(r2.status == 0);
    CHECK(r2.out.empty());
    CHECK(fs::exists(s / "raw.png"));
}

TEST_CASE("bad input gets one line, a non-zero exit, and an earlier output stays as it was", "[cli]") {
    Scratch s;
    const std::string out = s / "out.png";
    SECTION("missing file") {
        requireFailureKeeps(s, "render " + (s / "nope.raw") + " --dims 8 8 8 -o " + out, "nope.raw", out);
    }
    SECTION("truncated raw file") {
        writeFloats(s / "short.raw", std::vector<float>(8 * 8 * 8 * 3 - 5, 1.0f));
        requireFailureKeeps(s, "render " + (s / "short.raw") + " --dims 8 8 8 -o " + out, "short.raw", out);
    }
    SECTION("dims that do not match the file size") {
        writeFloats(s / "v.raw", std::vector<float>(8 * 8 * 8 * 3, 1.0f));
        requireFailureKeeps(s, "render " + (s / "v.raw") + " --dims 8 8 9 -o " + out, "v.raw", out);
        requireFailureKeeps(s, "render " + (s / "v.raw") + " --dims 8 8 7 -o " + out, "v.raw", out);
    }
    SECTION("raw file without dims") {
        writeFloats(s / "v.raw", std::vector<float>(8 * 8 * 8 * 3, 1.0f));
        requireFailureKeeps(s, "render " + (s / "v.raw") + " -o " + out, "--dims", out);
    }
    SECTION("NaN and Inf values") {
        std::vector<float> v(8 * 8 * 8 * 3, 1.0f);
        v[17] = std::numeric_limits<float>::quiet_NaN();
        v[400] = std::numeric_limits<float>::infinity();
        writeFloats(s / "nan.raw", v);
        requireFailureKeeps(s, "render " + (s / "nan.raw") + " --dims 8 8 8 -o " + out, "2 NaN/Inf", out);
        requireFailureKeeps(s, "extract " + (s / "nan.raw") + " --dims 8 8 8 -o " + (s / "nan.vtk"), "2 NaN/Inf",
                            s / "nan.vtk");
    }
    SECTION("unwritable output path") {
        requireCleanFailure(pvcast(s, "render stuart --dims 16 16 16 -o " + (s / "no/such/dir/out.png")), "no/such/dir");
        requireCleanFailure(pvcast(s, "extract stuart --dims 16 16 16 -o " + (s / "no/such/dir/out.vtk")), "no/such/dir");
        CHECK_FALSE(fs::exists(s / "no"));  // no directory made on the way
    }
    SECTION("unknown data set") {
        requireFailureKeeps(s, "render swirl -o " + out, "swirl", out);
    }
    SECTION("absurd dims are refused before allocating") {
        requireFailureKeeps(s, "render stuart --dims 100000 100000 100000 -o " + out, "refusing", out);
    }
    // Nothing else was left behind either: the runs probed their outputs' directory, but left no temporary file.
    for (const auto& e : fs::directory_iterator(s.dir))
        CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
}

TEST_CASE("command-line options parse into the render options", "[cli]") {
    pv::CommandLine cli;
    const char* argv[] = {"pvcast", "render", "stuart", "-o", "x.png", "--width", "300", "--camera-position", "1", "2",
                          "3", "--filter", "off", "--tubes", "sphere", "--dvr", "on", "--min-swirl", "0.1", "--w", "b"};
    pv::Command c = cli.parse(int(sizeof argv / sizeof *argv), argv);
    CHECK(c.kind == pv::Command::Render);
    CHECK(c.render.width == 300);
    REQUIRE(c.render.camera.position.has_value());
    CHECK((*c.render.camera.position)[2] == 3.0);
    CHECK(c.render.skip == pvk::PV_SKIP_NONE);
    CHECK(c.render.spheres);
    CHECK(c.render.dvr);
    CHECK(c.render.minSwirl == 0.1);
    CHECK(c.in.w == "b");
}

TEST_CASE("bad option values are parse errors", "[cli]") {
    auto parse = [](std::vector<const char*> args) {
        pv::CommandLine cli;
        args.insert(args.begin(), "pvcast");
        return cli.parse(int(args.size()), args.data());
    };
    using Catch::Contains;
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--filter", "maybe"}),
                      Contains("--filter: must be on or off, got 'maybe'"));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--tubes", "cones"}),
                      Contains("--tubes: must be cylinder or sphere, got 'cones'"));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--dims", "8", "8"}), Contains("--dims"));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--dims", "8", "8", "1.5"}),
                      Contains("--dims: must be three positive integers"));
    CHECK_THROWS_WITH(parse({"render", "stuart"}), Contains("--output is required"));
    CHECK_THROWS_WITH(parse({"frobnicate"}), Contains("unknown subcommand 'frobnicate' (pvcast knows generate"));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--skip", "some"}),
                      Contains("--skip: must be none, mask or hdda, got 'some'"));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--filter", "off", "--skip", "hdda"}),
                      Contains("--filter: off contradicts --skip hdda"));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--backend", "gpu"}),
                      Contains("--backend: must be auto, cpu or vulkan, got 'gpu'"));
}

TEST_CASE("convert, info and container renders through the CLI", "[cli]") {
    Scratch s;
    Run c = pvcast(s, "convert moving-center --dims 24 24 24 -q -o " + (s / "mc.pvb"));
    INFO(c.err);
    REQUIRE(c.status == 0);
    Run i = pvcast(s, "info --json " + (s / "mc.pvb"));
    REQUIRE(i.status == 0);
    const pv::Json info = pv::Json::parse(i.out);
    CHECK(info.at("dims") == pv::Json::array({24, 24, 24}));
    CHECK(info.at("bbox_min") == pv::Json::array({-2.0, -2.0, 0.0}));  // the moving centre's domain
    CHECK(info.at("compression_ratio").get<double>() ==
          Approx(info.at("raw_brick_bytes").get<double>() / info.at("compressed_brick_bytes").get<double>()).epsilon(1e-9));
    CHECK(info.at("provenance_w") == "a");
    // Free text (here the input path in the provenance) is quoted as JSON: quotes and backslashes survive.
    const std::string odd = s / "we\"ird\\name.nhdr";
    REQUIRE(pvcast(s, "generate moving-center --dims 8 8 8 -o '" + odd + "'").status == 0);
    REQUIRE(pvcast(s, "convert '" + odd + "' -q -o " + (s / "odd.pvb")).status == 0);
    Run oddInfo = pvcast(s, "info --json " + (s / "odd.pvb"));
    CHECK(pv::Json::parse(oddInfo.out).at("provenance_input") == odd);
    Run t = pvcast(s, "info moving-center");
    CHECK(t.status == 0);
    CHECK(t.out.find("dims:                    [64, 64, 64]\n") != std::string::npos);
    Run r = pvcast(s, "render " + (s / "mc.pvb") + " --backend cpu --width 40 --height 30 -o " + (s / "mc.png"));
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK(fs::exists(s / "mc.png"));
    Run e = pvcast(s, "extract " + (s / "mc.pvb") + " -o " + (s / "mc.vtk"));
    CHECK(e.status == 0);
    CHECK(e.out.find("1 lines (1 vortex corelines") != std::string::npos);
}

TEST_CASE("render --vram-budget pages bricks out-of-core and writes the in-core image", "[cli]") {
    Scratch s;
    REQUIRE(pvcast(s, "convert tornado --dims 48 48 48 -q -o " + (s / "t.pvb")).status == 0);
    const std::string base = "render " + (s / "t.pvb") + " --backend cpu --width 64 --height 64 ";
    Run in = pvcast(s, base + "-o " + (s / "in.png") + " --stats-json " + (s / "in.json"));
    INFO(in.err);
    REQUIRE(in.status == 0);
    const pv::Json inStats = pv::Json::parse(slurp(s / "in.json"));
    CHECK(inStats.at("paging").at("paged") == false);
    CHECK(inStats.at("device") == "CPU (TBB)");
    // 3 MiB: the frame's buffers and a 1 MiB allowance take about 2.2 MiB, which leaves some 35 of the bricks.
    Run out = pvcast(s, base + "--vram-budget 3 --host-cache 0 -v -o " + (s / "out.png") + " --stats-json " + (s / "out.json"));
    INFO(out.err);
    REQUIRE(out.status == 0);
    CHECK(out.err.find("paging: ") != std::string::npos);
    CHECK(out.err.find("reload factor") != std::string::npos);
    const std::string json = slurp(s / "out.json");
    INFO(json);
    const pv::Json paging = pv::Json::parse(json).at("paging");
    CHECK(paging.at("paged") == true);
    CHECK(paging.at("cache_hits") == 0);  // --host-cache 0
    CHECK(paging.at("passes").get<int>() > 1);
    CHECK(paging.at("slots").get<int>() < paging.at("leaves").get<int>());
    CHECK(slurp(s / "out.png") == slurp(s / "in.png"));
    // Too small for even one sample's bricks: one line naming the budget that would work; the earlier image stays.
    requireFailureKeeps(s, base + "--vram-budget 0.5 -o " + (s / "tiny.png"),
                        "--vram-budget 0.5 MiB leaves room for 0 bricks; this frame needs at least", s / "tiny.png");
    Run neg = pvcast(s, base + "--vram-budget -3 -o " + (s / "neg.png"));
    CHECK(neg.status != 0);
    CHECK(neg.err.find("--vram-budget") != std::string::npos);
    // A stats file that cannot be written fails the run before the image is replaced.
    requireFailureKeeps(s, base + "-o " + (s / "x.png") + " --stats-json " + (s / "missing-dir/x.json"),
                        "cannot write '" + (s / "missing-dir/x.json"), s / "x.png");
}

TEST_CASE("bad containers and inputs to convert get one line and leave earlier outputs as they were", "[cli]") {
    Scratch s;
    REQUIRE(pvcast(s, "convert moving-center --dims 24 24 24 -q -o " + (s / "mc.pvb")).status == 0);
    std::string bytes = slurp(s / "mc.pvb");
    SECTION("truncated container") {
        std::ofstream(s / "cut.pvb", std::ios::binary) << bytes.substr(0, bytes.size() - 100);
        requireFailureKeeps(s, "render " + (s / "cut.pvb") + " --backend cpu -o " + (s / "x.png"), "truncated", s / "x.png");
    }
    SECTION("corrupt brick") {
        std::string b = bytes;
        b[400] ^= 0x20;  // inside the first brick frame, which follows the 192-byte header
        std::ofstream(s / "bad.pvb", std::ios::binary) << b;
        requireFailureKeeps(s, "render " + (s / "bad.pvb") + " --backend cpu -o " + (s / "x.png"), "corrupt", s / "x.png");
    }
    SECTION("NaN input is refused with its count, or zeroed on request") {
        std::vector<float> v(8 * 8 * 8 * 3, 1.0f);
        v[5] = std::numeric_limits<float>::quiet_NaN();
        writeFloats(s / "nan.raw", v);
        requireFailureKeeps(s, "convert " + (s / "nan.raw") + " --dims 8 8 8 -o " + (s / "n.pvb"), "1 NaN/Inf", s / "n.pvb");
        Run ok = pvcast(s, "convert " + (s / "nan.raw") + " --dims 8 8 8 --nan zero -q -o " + (s / "n.pvb"));
        INFO(ok.err);
        CHECK(ok.status == 0);
        CHECK(pvcast(s, "info " + (s / "n.pvb")).status == 0);  // the earlier file is replaced by a container now
    }
    SECTION("unwritable container path") {
        requireCleanFailure(pvcast(s, "convert stuart --dims 16 16 16 -o " + (s / "no/dir/x.pvb")), "no/dir");
        CHECK_FALSE(fs::exists(s / "no"));
    }
    for (const auto& e : fs::directory_iterator(s.dir))
        CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
}

TEST_CASE("2D frames stack into a space-time field whose Stuart lines come out", "[cli]") {
    Scratch s;
    // Stuart on [-3, 3] x [-2, 2] sampled at t = 0, 0.2, ..., 1: the core x = t and the saddle x = t - pi.
    for (int k = 0; k < 6; ++k) {
        std::vector<float> f;
        double t = 0.2 * k;
        for (int j = 0; j < 20; ++j)
            for (int i = 0; i < 30; ++i) {
                double x = -3 + 6.0 * i / 29, y = -2 + 4.0 * j / 19, D = 4 * std::cosh(y) - std::cos(x - t);
                f.push_back(float((4 * std::sinh(y) + 4 * std::cosh(y) - std::cos(x - t)) / D));
                f.push_back(float(-std::sin(x - t) / D));
            }
        writeFloats(s / ("frame" + std::to_string(k) + ".raw"), f);
    }
    std::string geometry = " --time-series --components 2 --dims 30 20 1 --spacing " + std::to_string(6.0 / 29) + " " +
                           std::to_string(4.0 / 19) + " 1 --origin -3 -2 0 --dt 0.2 ";
    Run c = pvcast(s, "convert '" + (s / "frame*.raw") + "'" + geometry + "-q -o " + (s / "ts.pvb"));
    INFO(c.err);
    REQUIRE(c.status == 0);
    Run e = pvcast(s, "extract " + (s / "ts.pvb") + " -o " + (s / "ts.vtk"));
    INFO(e.err);
    CHECK(e.out.find("2 lines (1 vortex corelines, 1 bifurcation lines)") != std::string::npos);
    requireCleanFailure(pvcast(s, "info '" + (s / "nothing*.raw") + "'" + geometry), "nothing");
}

TEST_CASE("extract counts lines and isolated points apart, and refuses what it cannot honour", "[cli]") {
    Scratch s;
    Run e = pvcast(s, "extract tornado --dims 24 24 24 -o " + (s / "t.vtk"));
    INFO(e.err);
    REQUIRE(e.status == 0);
    // The counts the file holds: single points are VERTICES, polylines LINES.
    std::istringstream vtk(slurp(s / "t.vtk"));
    std::size_t verts = 0, lines = 0;
    for (std::string w; vtk >> w;) {
        if (w == "VERTICES") vtk >> verts;
        if (w == "LINES") vtk >> lines;
    }
    REQUIRE(verts > 0);
    CHECK(e.out.find("wrote " + std::to_string(lines) + " lines (") == 0);
    CHECK(e.out.find(" and " + std::to_string(verts) + " isolated points to ") != std::string::npos);

    const std::string out = " -o " + (s / "x.vtk");
    requireCleanFailure(pvcast(s, "extract stuart --dims 16 16 16 --tolerance 5e-8" + out),
                        "--tolerance 5e-08 is below 1e-07, float32's resolution");
    REQUIRE(pvcast(s, "generate stuart --dims 16 16 16 -o " + (s / "st.nhdr")).status == 0);
    requireCleanFailure(pvcast(s, "extract " + (s / "st.raw") + " --dims 16 16 16 --spacing 1 1 1e300" + out),
                        "spacing along axis 2 is 1e+300; pvcast computes in float32, so it must lie between 1e-30 and 1e30");
    CHECK(!fs::exists(s / "x.vtk"));

    // Below a container's recorded criterion: the lines are its mask's, and a note says so (render says the same).
    REQUIRE(pvcast(s, "convert stuart --dims 16 16 16 -q -o " + (s / "st.pvb")).status == 0);
    Run n = pvcast(s, "extract " + (s / "st.pvb") + " --min-strength 0.05" + out);
    INFO(n.err);
    CHECK(n.status == 0);
    CHECK(n.err == "pvcast: note: --min-strength 0.05 is below the container's 0.1; its mask holds no weaker lines\n");
    Run q = pvcast(s, "extract " + (s / "st.pvb") + " --min-strength 0.05 -q" + out);
    CHECK(q.err.empty());
}
