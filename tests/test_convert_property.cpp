// Every container the converter writes opens in its own reader, and extract and render read it as the dense input:
// random analytic fields (tests/convert_property.h), 120 small ones here (about 10 s of CPU), as many as wanted in
// `./run proptest`. A failure prints the case's seed, which reruns it alone.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "container/pvb_file.h"
#include "convert_property.h"

namespace {

double envNumber(const char* name, double otherwise) {
    const char* v = std::getenv(name);
    return v && *v ? std::strtod(v, nullptr) : otherwise;
}

}  // namespace

TEST_CASE("random analytic fields convert into containers that info, extract and render read as the dense input",
          "[container][proptest]") {
    const auto seed = std::uint64_t(envNumber("PVCAST_PROPTEST_SEED", 21));
    const int cases = int(envNumber("PVCAST_PROPTEST_CASES", 120));
    const double maxNodes = envNumber("PVCAST_PROPTEST_MAX_NODES", 1e5);
    std::size_t withLines = 0, drawn = 0, failed = 0;
    for (int i = 0; i < cases; ++i) {
        pvtest::Scratch s;
        const pvprop::Case c = pvprop::drawCase(seed + std::uint64_t(i), maxNodes);
        const pvprop::Outcome o = pvprop::runCase(s, c);
        withLines += o.lines > 0;
        drawn += o.drawn;
        if (o.error.empty()) continue;
        ++failed;
        FAIL_CHECK(c.describe() << ": " << o.error << "\n  rerun it alone: PVCAST_PROPTEST_SEED=" << c.seed
                                << " PVCAST_PROPTEST_CASES=1 PVCAST_PROPTEST_MAX_NODES=" << maxNodes
                                << " bin/pvcast-tests '[proptest]' (in build/)");
    }
    // The comparisons mean something only when the fields have lines to compare.
    INFO(cases << " cases from seed " << seed << ": " << withLines << " with lines, " << drawn << " drawn, " << failed
               << " failed");
    CHECK(withLines * 2 >= std::size_t(cases));
    CHECK(drawn * 3 >= std::size_t(cases));
}

TEST_CASE("the helix container whose lower nodes hold only halo leaves opens and reads as the dense input",
          "[container]") {
    // Issue 21's field at its size: its active cells end below x, y = 128, so the lower nodes beyond hold halo leaves
    // only, and NanoVDB stores an empty bounding box for them, which the mask check once took for a wrong origin.
    pvtest::Scratch s;
    pvprop::Case c;
    c.seed = 0;
    c.field = "helix";
    c.lattice.dims = {140, 140, 150};
    c.lattice.origin = {-2, -2, 0};
    c.lattice.spacing = {4.0 / 139, 4.0 / 139, 4 * M_PI / 3 / 149};
    c.w = "b";
    const pvprop::Outcome o = pvprop::runCase(s, c);
    INFO(o.error);
    CHECK(o.error.empty());
    CHECK(o.lines > 0);
    const pv::PvbFile f(s / "c.pvb");
    std::size_t empty = 0;
    const auto& tree = f.mask().tree();
    for (std::uint32_t n = 0; n < tree.nodeCount(1); ++n) empty += tree.getFirstLower()[n].bbox().empty();
    CHECK(empty > 0);  // else this case no longer tests what it is for
}
