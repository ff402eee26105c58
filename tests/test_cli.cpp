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

namespace fs = std::filesystem;

namespace {

using pvtest::Run;
using pvtest::Scratch;
using pvtest::pvcast;
using pvtest::requireCleanFailure;
using pvtest::slurp;
using pvtest::writeFloats;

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
    Run g2 = pvcast(s, "generate moving-center --dims 24 24 24 -o " + (s / "mc.f32"));
    REQUIRE(g2.status == 0);
    double h = 4.0 / 23;
    Run r2 = pvcast(s, "render " + (s / "mc.f32") + " --dims 24 24 24 --origin -2 -2 0 --spacing " + std::to_string(h) +
                           " " + std::to_string(h) + " " + std::to_string(h) + " --width 32 --height 32 -q -o " + (s / "raw.png"));
    INFO(r2.err);
    CHECK(r2.status == 0);
    CHECK(r2.out.empty());
    CHECK(fs::exists(s / "raw.png"));
}

TEST_CASE("bad input gets one line, a non-zero exit and no output file", "[cli]") {
    Scratch s;
    const std::string out = s / "out.png";
    SECTION("missing file") {
        requireCleanFailure(pvcast(s, "render " + (s / "nope.raw") + " --dims 8 8 8 -o " + out), "nope.raw");
    }
    SECTION("truncated raw file") {
        writeFloats(s / "short.raw", std::vector<float>(8 * 8 * 8 * 3 - 5, 1.0f));
        requireCleanFailure(pvcast(s, "render " + (s / "short.raw") + " --dims 8 8 8 -o " + out), "short.raw");
    }
    SECTION("dims that do not match the file size") {
        writeFloats(s / "v.raw", std::vector<float>(8 * 8 * 8 * 3, 1.0f));
        requireCleanFailure(pvcast(s, "render " + (s / "v.raw") + " --dims 8 8 9 -o " + out), "v.raw");
        requireCleanFailure(pvcast(s, "render " + (s / "v.raw") + " --dims 8 8 7 -o " + out), "v.raw");
    }
    SECTION("raw file without dims") {
        writeFloats(s / "v.raw", std::vector<float>(8 * 8 * 8 * 3, 1.0f));
        requireCleanFailure(pvcast(s, "render " + (s / "v.raw") + " -o " + out), "--dims");
    }
    SECTION("NaN and Inf values") {
        std::vector<float> v(8 * 8 * 8 * 3, 1.0f);
        v[17] = std::numeric_limits<float>::quiet_NaN();
        v[400] = std::numeric_limits<float>::infinity();
        writeFloats(s / "nan.raw", v);
        requireCleanFailure(pvcast(s, "render " + (s / "nan.raw") + " --dims 8 8 8 -o " + out), "2 NaN/Inf");
    }
    SECTION("unwritable output path") {
        requireCleanFailure(pvcast(s, "render stuart --dims 16 16 16 -o " + (s / "no/such/dir/out.png")), "no/such/dir");
        requireCleanFailure(pvcast(s, "extract stuart --dims 16 16 16 -o " + (s / "no/such/dir/out.vtk")), "no/such/dir");
    }
    SECTION("unknown data set") {
        requireCleanFailure(pvcast(s, "render swirl -o " + out), "swirl");
    }
    SECTION("absurd dims are refused before allocating") {
        requireCleanFailure(pvcast(s, "render stuart --dims 100000 100000 100000 -o " + out), "refusing");
    }
    CHECK_FALSE(fs::exists(out));
    // Nothing else was left behind either: no temporary files.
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
    CHECK_THROWS_AS(parse({"render", "stuart", "-o", "x.png", "--filter", "maybe"}), CLI::ValidationError);
    CHECK_THROWS_AS(parse({"render", "stuart", "-o", "x.png", "--tubes", "cones"}), CLI::ValidationError);
    CHECK_THROWS_AS(parse({"render", "stuart", "-o", "x.png", "--dims", "8", "8"}), CLI::ParseError);
    CHECK_THROWS_AS(parse({"render", "stuart", "-o", "x.png", "--dims", "8", "8", "1.5"}), CLI::ValidationError);
    CHECK_THROWS_AS(parse({"render", "stuart"}), CLI::RequiredError);
    CHECK_THROWS_AS(parse({"frobnicate"}), CLI::ParseError);
}

TEST_CASE("convert, info and container renders through the CLI", "[cli]") {
    Scratch s;
    Run c = pvcast(s, "convert moving-center --dims 24 24 24 -q -o " + (s / "mc.pvb"));
    INFO(c.err);
    REQUIRE(c.status == 0);
    Run i = pvcast(s, "info --json " + (s / "mc.pvb"));
    REQUIRE(i.status == 0);
    CHECK(i.out.find("\"dims\": [24, 24, 24]") != std::string::npos);
    CHECK(i.out.find("\"compression_ratio\": ") != std::string::npos);
    CHECK(i.out.find("\"provenance_w\": \"a\"") != std::string::npos);
    Run t = pvcast(s, "info moving-center");
    CHECK(t.status == 0);
    CHECK(t.out.find("dims:") != std::string::npos);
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
    CHECK(slurp(s / "in.json").find("\"paged\": false") != std::string::npos);
    CHECK(slurp(s / "in.json").find("\"device\": \"CPU (TBB)\"") != std::string::npos);
    // 3 MiB: the frame's buffers and a 1 MiB allowance take about 2.2 MiB, which leaves some 35 of the bricks.
    Run out = pvcast(s, base + "--vram-budget 3 --host-cache 0 -v -o " + (s / "out.png") + " --stats-json " + (s / "out.json"));
    INFO(out.err);
    REQUIRE(out.status == 0);
    CHECK(out.err.find("paging: ") != std::string::npos);
    CHECK(out.err.find("reload factor") != std::string::npos);
    const std::string json = slurp(s / "out.json");
    INFO(json);
    CHECK(json.find("\"paged\": true") != std::string::npos);
    CHECK(json.find("\"cache_hits\": 0,") != std::string::npos);
    CHECK(json.find("\"passes\": 1,") == std::string::npos);
    CHECK(slurp(s / "out.png") == slurp(s / "in.png"));
    // Too small for even one sample's bricks: one line naming the budget that would work, no image.
    Run tiny = pvcast(s, base + "--vram-budget 0.5 -o " + (s / "tiny.png"));
    CHECK(tiny.status != 0);
    CHECK(tiny.err.find("--vram-budget 0.5 MiB leaves room for 0 bricks; this frame needs at least") != std::string::npos);
    CHECK(std::count(tiny.err.begin(), tiny.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(s / "tiny.png"));
    Run neg = pvcast(s, base + "--vram-budget -3 -o " + (s / "neg.png"));
    CHECK(neg.status != 0);
    Run badStats = pvcast(s, base + "-o " + (s / "x.png") + " --stats-json " + (s / "missing-dir/x.json"));
    CHECK(badStats.status != 0);
    CHECK(badStats.err.find("cannot write") != std::string::npos);
    CHECK_FALSE(fs::exists(s / "x.png"));
}

TEST_CASE("bad containers and inputs to convert get one line and leave nothing", "[cli]") {
    Scratch s;
    REQUIRE(pvcast(s, "convert moving-center --dims 24 24 24 -q -o " + (s / "mc.pvb")).status == 0);
    std::string bytes = slurp(s / "mc.pvb");
    SECTION("truncated container") {
        std::ofstream(s / "cut.pvb", std::ios::binary) << bytes.substr(0, bytes.size() - 100);
        requireCleanFailure(pvcast(s, "render " + (s / "cut.pvb") + " --backend cpu -o " + (s / "x.png")), "truncated");
        CHECK_FALSE(fs::exists(s / "x.png"));
    }
    SECTION("corrupt brick") {
        std::string b = bytes;
        b[400] ^= 0x20;  // inside the first brick frame, which follows the 192-byte header
        std::ofstream(s / "bad.pvb", std::ios::binary) << b;
        requireCleanFailure(pvcast(s, "render " + (s / "bad.pvb") + " --backend cpu -o " + (s / "x.png")), "corrupt");
        CHECK_FALSE(fs::exists(s / "x.png"));
    }
    SECTION("NaN input is refused with its count, or zeroed on request") {
        std::vector<float> v(8 * 8 * 8 * 3, 1.0f);
        v[5] = std::numeric_limits<float>::quiet_NaN();
        writeFloats(s / "nan.raw", v);
        requireCleanFailure(pvcast(s, "convert " + (s / "nan.raw") + " --dims 8 8 8 -o " + (s / "n.pvb")), "1 NaN/Inf");
        CHECK_FALSE(fs::exists(s / "n.pvb"));
        Run ok = pvcast(s, "convert " + (s / "nan.raw") + " --dims 8 8 8 --nan zero -q -o " + (s / "n.pvb"));
        INFO(ok.err);
        CHECK(ok.status == 0);
    }
    SECTION("unwritable container path") {
        requireCleanFailure(pvcast(s, "convert stuart --dims 16 16 16 -o " + (s / "no/dir/x.pvb")), "no/dir");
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
