// Tests the benchmarks' timing policy: who repeats how often, and that configurations stay interleaved.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "bench_common.h"

namespace {

// A backend whose "frames" take the seconds of a script, one per call, and that logs the order it was called in.
struct Scripted {
    std::vector<int> order;
    pvbench::Backend backend(int id, double seconds) {
        pvbench::Backend b;
        b.name = std::to_string(id);
        b.render = [this, id, seconds](const pv::RenderOptions&) {
            order.push_back(id);
            pvbench::Frame f;
            f.stats.seconds = seconds;
            return f;
        };
        return b;
    }
};

}  // namespace

TEST_CASE("bench timing repeats short frames to the minimum time, long ones once, and interleaves the rest") {
    Scripted s;
    // 5 ms, 0.2 s, 3 s: with repeat 3, min 0.5 s, long 1 s, cap 15.
    std::vector<pvbench::Backend> bs{s.backend(0, 0.005), s.backend(1, 0.2), s.backend(2, 3.0)};
    std::vector<pvbench::Config> cs;
    for (auto& b : bs) cs.push_back({&b, pvk::PV_SKIP_HDDA, {}, {}});
    pvbench::Timing t{3, 1.0, 0.5, 15};
    pvbench::runInterleaved(cs, [](const pvbench::Config&) { return pv::RenderOptions{}; }, t);

    CHECK(cs[0].seconds.size() == 15);  // 15 x 5 ms never reaches 0.5 s: the cap stops it
    CHECK(cs[1].seconds.size() == 3);   // 3 x 0.2 s = 0.6 s: the repeat count is enough
    CHECK(cs[2].seconds.size() == 1);   // over --long: once
    // Round-robin: the first round runs everyone in order, the second the two that repeat.
    REQUIRE(s.order.size() >= 5);
    CHECK(s.order[0] == 0);
    CHECK(s.order[1] == 1);
    CHECK(s.order[2] == 2);
    CHECK(s.order[3] == 0);
    CHECK(s.order[4] == 1);
}

TEST_CASE("bench timing stops a repeating frame as soon as its frames reach the minimum time") {
    Scripted s;
    std::vector<pvbench::Backend> bs{s.backend(0, 0.1)};
    std::vector<pvbench::Config> cs{{&bs[0], pvk::PV_SKIP_NONE, {}, {}}};
    pvbench::runInterleaved(cs, [](const pvbench::Config&) { return pv::RenderOptions{}; }, {2, 10.0, 0.45, 15});
    CHECK(cs[0].seconds.size() == 5);  // 0.1 s frames: four add up to 0.4 < 0.45, five to 0.5
}
