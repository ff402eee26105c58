// Tests the benchmarks' option parsing: defaults, --quick's sizes, explicit options winning over --quick in either
// order, and the messages of bad command lines.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "bench_options.h"

namespace {

template <class Options>
Options parse(std::vector<const char*> args) {
    args.insert(args.begin(), "pvcast-bench");
    return pvbench::parseOptions<Options>(int(args.size()), args.data());
}

}  // namespace

TEST_CASE("bench_outofcore: --quick sets what was not given, in either order", "[bench]") {
    using O = pvbench::OutOfCoreOptions;
    const O plain = parse<O>({});
    CHECK(plain.sizes == std::vector<int>{256, 512});
    CHECK(plain.pools == std::vector<double>{64, 256});
    CHECK(plain.width == 1000);
    const O quick = parse<O>({"--quick"});
    CHECK(quick.sizes == std::vector<int>{128, 256});
    CHECK(quick.pools == std::vector<double>{8, 32});
    CHECK(quick.width == 400);
    CHECK(quick.height == 400);
    for (const O& o : {parse<O>({"--sizes", "96,160", "--quick"}), parse<O>({"--quick", "--sizes", "96,160"})}) {
        CHECK(o.sizes == std::vector<int>{96, 160});  // was overridden by a later --quick before CLI11
        CHECK(o.pools == std::vector<double>{8, 32});
        CHECK(o.width == 400);
    }
    for (const O& o : {parse<O>({"--size", "640", "--pools", "16", "--quick"}),
                       parse<O>({"--quick", "--pools", "16", "--size", "640"})}) {
        CHECK(o.width == 640);
        CHECK(o.height == 640);
        CHECK(o.pools == std::vector<double>{16});
        CHECK(o.sizes == std::vector<int>{128, 256});
    }
    CHECK(parse<O>({"--backend", "vulkan", "--keep", "--json", "x.json"}).backend == "vulkan");
    REQUIRE_THROWS_WITH(parse<O>({"--backend", "gpu"}), Catch::Contains("--backend") && Catch::Contains("gpu"));
    REQUIRE_THROWS_WITH(parse<O>({"--sizes", "256,4"}), Catch::Contains("--sizes: must be >= 8, got 4"));
    REQUIRE_THROWS_WITH(parse<O>({"--size"}), Catch::Contains("--size"));
}

TEST_CASE("bench_table1: explicit sizes and timing survive --quick, in either order", "[bench]") {
    using O = pvbench::Table1Options;
    const O plain = parse<O>({});
    CHECK(plain.dims == 128);
    CHECK(plain.size == 1000);
    CHECK(plain.timing.repeat == 3);
    CHECK(plain.timing.longSeconds == 10);
    CHECK(plain.timing.minSeconds == 1.0);
    CHECK(plain.sparse);
    CHECK(plain.vulkan);
    const O quick = parse<O>({"--quick"});
    CHECK(quick.dims == 64);
    CHECK(quick.size == 128);
    CHECK(quick.timing.longSeconds == 2);
    CHECK(quick.timing.minSeconds == 0.5);
    for (const O& o : {parse<O>({"--dims", "96", "--long", "7", "--repeat", "5", "--quick"}),
                       parse<O>({"--quick", "--repeat", "5", "--long", "7", "--dims", "96"})}) {
        CHECK(o.dims == 96);
        CHECK(o.size == 128);
        CHECK(o.timing.repeat == 5);
        CHECK(o.timing.longSeconds == 7);
        CHECK(o.timing.minSeconds == 0.5);
    }
    const O lists = parse<O>({"--datasets", "stuart,abc", "--no-vulkan", "--no-sparse", "--time-series",
                              "cyl=frames/loc-*.txt:0.1", "--time-series", "b=x/*.vti:2"});
    CHECK(lists.datasets == std::vector<std::string>{"stuart", "abc"});
    CHECK_FALSE(lists.vulkan);
    CHECK_FALSE(lists.sparse);
    REQUIRE(lists.series.size() == 2);
    CHECK(lists.series[0].name == "cyl");
    CHECK(lists.series[0].glob == "frames/loc-*.txt");
    CHECK(lists.series[0].dt == 0.1);
    CHECK(lists.series[1].glob == "x/*.vti");
    REQUIRE_THROWS_WITH(parse<O>({"--time-series", "frames/*.txt"}),
                        Catch::Contains("--time-series: wants NAME=GLOB:DT") && Catch::Contains("frames/*.txt"));
    REQUIRE_THROWS_WITH(parse<O>({"--dims", "4"}), Catch::Contains("--dims: must be >= 8, got 4"));
    REQUIRE_THROWS_WITH(parse<O>({"--repeat", "0"}), Catch::Contains("--repeat: must be >= 1, got 0"));
    REQUIRE_THROWS_WITH(parse<O>({"--frobnicate"}), Catch::Contains("--frobnicate"));
}

TEST_CASE("bench_adaptive: explicit lists survive --quick, in either order, and sections are checked", "[bench]") {
    using O = pvbench::AdaptiveOptions;
    const O quick = parse<O>({"--quick"});
    CHECK(quick.radii == std::vector<double>{0.5, 1, 2, 4, 8});
    CHECK(quick.viewports == std::vector<int>{128, 256, 512});
    CHECK(quick.grids == std::vector<int>{32, 64, 128});
    CHECK(quick.dims == 64);
    for (const O& o : {parse<O>({"--radii", "3", "--grids", "48", "--min-seconds", "0.1", "--quick"}),
                       parse<O>({"--quick", "--min-seconds", "0.1", "--grids", "48", "--radii", "3"})}) {
        CHECK(o.radii == std::vector<double>{3});
        CHECK(o.grids == std::vector<int>{48});
        CHECK(o.viewports == std::vector<int>{128, 256, 512});
        CHECK(o.timing.minSeconds == 0.1);
        CHECK(o.timing.longSeconds == 2);
    }
    const O two = parse<O>({"--sections", "grid,quality"});
    CHECK(two.wants("grid"));
    CHECK_FALSE(two.wants("radius"));
    CHECK(two.grids == std::vector<int>{64, 128, 256, 512});  // no --quick: the defaults
    REQUIRE_THROWS_WITH(parse<O>({"--sections", "radius,speed"}), Catch::Contains("--sections") && Catch::Contains("speed"));
}

TEST_CASE("the other benches parse their options, and refuse bad ones with a message", "[bench]") {
    const auto f = parse<pvbench::FoundationOptions>({"--dataset", "abc", "--repeat", "2"});
    CHECK(f.datasets == std::vector<std::string>{"abc"});
    CHECK(f.repeat == 2);
    CHECK_FALSE(f.maskOnly);
    CHECK(parse<pvbench::FoundationOptions>({"--all"}).all);
    CHECK(parse<pvbench::FoundationOptions>({"--all", "--mask-only"}).maskOnly);
    REQUIRE_THROWS_WITH(parse<pvbench::FoundationOptions>({"--all", "--dataset", "abc"}), Catch::Contains("excludes"));

    const auto c = parse<pvbench::ConvertBenchOptions>({"--sizes", "64,128", "--dataset", "abc"});
    CHECK(c.sizes == std::vector<int>{64, 128});
    CHECK(c.dataset == "abc");
    REQUIRE_THROWS_WITH(parse<pvbench::ConvertBenchOptions>({"--sizes", "64,x"}), Catch::Contains("--sizes"));

    const auto s = parse<pvbench::SkipParityOptions>({"--dataset", "stuart", "--dataset", "abc", "--size", "64"});
    CHECK(s.datasets == std::vector<std::string>{"stuart", "abc"});
    CHECK(s.size == 64);
    CHECK(parse<pvbench::SkipParityOptions>({}).datasets.empty());

    const auto e = parse<pvbench::ExportFieldsOptions>({"--extract", "--repeat", "5", "--out", "d", "--dims", "32"});
    CHECK(e.extract);
    CHECK(e.repeat == 5);
    CHECK(e.out == "d");
    CHECK(e.dims == 32);
    REQUIRE_THROWS_WITH(parse<pvbench::ExportFieldsOptions>({"--dims", "3"}), Catch::Contains("--dims: must be >= 8, got 3"));

    const auto fr = parse<pvbench::FramesOptions>({"--backends", "cpu", "--paged-fraction", "0.5"});
    CHECK(fr.backends == std::vector<std::string>{"cpu"});
    CHECK(fr.pagedFraction == 0.5);
    REQUIRE_THROWS_WITH(parse<pvbench::FramesOptions>({"--backends", "cpu,gpu"}), Catch::Contains("gpu"));
}
