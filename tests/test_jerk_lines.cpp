// Explicit lines for w = b = (grad a) v against the exact lines of the analytic fields (issue 22 item 6).
//
// Stuart's w = b lines from the float32 samples miss 0.01 voxel: its b is a second difference of float32 samples,
// whose rounding sets the floor at 128^3 (bench/results/2026-12-18-bline). Given an accurate b as the user's w, the
// extraction itself reaches the bound; on the fields whose b the differences get right, the derived one does.
#include <catch2/catch.hpp>

#include <string>

#include "core/fields.h"
#include "core/generators.h"
#include "line_accuracy.h"

namespace {

void requireWithin(const pvbench::LineAccuracy& a, const std::string& what, std::size_t minPoints) {
    INFO(what << ": " << a.onExact << " points on the exact lines (" << a.elsewhere << " elsewhere), p50 " << a.p50
              << " p95 " << a.p95 << " max " << a.max << " voxel");
    // Not vacuous: the exact lines are found along their length.
    REQUIRE(a.onExact >= minPoints);
    CHECK(a.p95 <= 0.01);
}

}  // namespace

TEST_CASE("w = b lines of the derived b: moving center and the Burgers axis within 0.01 voxel at p95", "[extract][jerk]") {
    for (const char* name : {"moving-center", "burgers"}) {
        const pv::FieldSet fs = pv::deriveFields(pv::generate(name, {64, 64, 64}), pv::WChoice::parse("b"));
        for (bool cubic : {true, false})
            requireWithin(pvbench::lineAccuracy(fs, pvbench::exactLinesOf(name), cubic),
                          std::string(name) + (cubic ? " cubic" : " linear"), 60);
    }
}

TEST_CASE("w = b lines of Stuart's exact b, given as the user's w, within 0.01 voxel at p95", "[extract][jerk]") {
    // The lines of w = b are the lines of w = c b for any c, so the unit the user's w is stored in does not matter.
    for (int n : {64, 128}) {
        const pv::Grid v = pv::generate("stuart", {n, n, n});
        const pv::Grid b = pvbench::exactJerk("stuart", v.lattice);
        const pv::FieldSet fs = pv::deriveFields(v, pv::WChoice::parse("exact-b"), &b);
        for (bool cubic : {true, false})
            requireWithin(pvbench::lineAccuracy(fs, pvbench::exactLinesOf("stuart"), cubic),
                          "Stuart " + std::to_string(n) + (cubic ? " cubic" : " linear"), std::size_t(2 * n));
    }
}
