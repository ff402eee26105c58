// Crafted containers with valid checksums: every front end refuses them with one line, before walking the mask.
#include <catch2/catch.hpp>

#include <string>

#include "cli_run.h"
#include "core/error.h"
#include "pvb_crafts.h"

using namespace pvcraft;

TEST_CASE("the crafting generator leaves a container intact when it changes nothing", "[container][hostile]") {
    Scratch s;
    const std::string base = baseContainer(s);
    std::string same = base;
    pvcraft::fixChecksums(same);
    REQUIRE(same == base);  // the checksums it computes are the writer's, NanoVDB's included
    REQUIRE(pv::PvbFile(s / "base.pvb").leafCount() == 27);
}

TEST_CASE("crafted containers with valid checksums are refused with what is wrong", "[container][hostile]") {
    Scratch s;
    const std::string base = baseContainer(s);
    for (const Craft& c : crafts()) {
        INFO(c.what);
        const std::string path = craftFile(s, base, c);
        // Reading every brick is what the renderers and the extraction do; a corrupt one must fail there too.
        REQUIRE_THROWS_WITH(([&] {
                                pv::PvbFile f(path);
                                pv::Brick b;
                                for (std::size_t i = 0; i < f.leafCount(); ++i) f.readBrick(i, b);
                            }()),
                            Catch::Contains("'" + path + "'") && Catch::Contains(c.message));
    }
}

TEST_CASE("info, extract and the CPU render refuse crafted containers with one line", "[cli][hostile]") {
    Scratch s;
    const std::string base = baseContainer(s);
    for (const Craft& c : crafts()) {
        INFO(c.what);
        const std::string path = craftFile(s, base, c);
        if (c.inBricks)
            CHECK(pvtest::pvcast(s, "info " + path).status == 0);
        else
            pvtest::requireCleanFailure(pvtest::pvcast(s, "info " + path), c.message);
        pvtest::requireCleanFailure(pvtest::pvcast(s, "extract " + path + " -o " + (s / "x.vtk")), c.message);
        const pvtest::Run r = pvtest::pvcast(s, "render " + path + " --backend cpu --width 16 --height 16 -o " + (s / "x.png"));
        pvtest::requireCleanFailure(r, c.message);
        CHECK(r.err.find("--radius") == std::string::npos);  // the container is at fault, not an option never given
        CHECK(s.fileCount() == 2);  // base.pvb and crafted.pvb: no output, no temporary
    }
}

TEST_CASE("a header claiming a lattice the machine cannot hold is refused before the dense extraction allocates",
          "[cli][hostile]") {
    // A sparse container may rightly span far more lattice than its leaves (its leaves need only lie inside), so
    // info describes it; the dense path refuses it from the header, before allocating.
    Scratch s;
    std::string b = baseContainer(s);
    editHeader(b, [](pv::PvbHeader& h) {
        h.dims[0] = 1 << 20;
        h.dims[1] = 1 << 12;
    });
    pvcraft::fixChecksums(b);
    std::ofstream(s / "huge.pvb", std::ios::binary).write(b.data(), std::streamsize(b.size()));
    pvtest::Run info = pvtest::pvcast(s, "info " + (s / "huge.pvb"));
    INFO(info.err);
    REQUIRE(info.status == 0);
    CHECK(info.out.find("[1048576, 4096, 24]") != std::string::npos);
    pvtest::requireCleanFailure(pvtest::pvcast(s, "extract " + (s / "huge.pvb") + " -o " + (s / "x.vtk")), "refusing");
}
