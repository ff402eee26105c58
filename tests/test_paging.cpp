// Tests of out-of-core rendering on the CPU backend: byte-identical images at every pool size, the pager's
// service order, pinning and eviction, the host cache, and a pool too small to make progress.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <memory>

#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "container/brick_cache.h"
#include "render/brick_pager.h"
#include "core/error.h"
#include "core/json.h"
#include "container/pvb_file.h"
#include "container/sparse_source.h"
#include "render/cpu_renderer.h"
#include "render/paged_cpu_renderer.h"
#include "render/render_options.h"

namespace fs = std::filesystem;

namespace {

struct Container {
    fs::path dir;
    std::unique_ptr<pv::PvbFile> file;
    Container(const std::string& name, pv::Dims dims, double radius = 0) {
        static int serial = 0;
        dir = fs::temp_directory_path() / ("pvcast-paging-" + std::to_string(::getpid()) + "-" + std::to_string(serial++));
        fs::create_directories(dir);
        std::string path = (dir / (name + ".pvb")).string();
        pv::ConvertOptions o;
        o.radius = radius;
        pv::convertToPvb([&] { return pv::openGenerator(name, dims, 0.0); }, path, o);
        file = std::make_unique<pv::PvbFile>(path);
    }
    ~Container() {
        file.reset();
        fs::remove_all(dir);
    }
    pvk::pv_render_params params(const pv::RenderOptions& o) const {
        const pv::PvbInfo& i = file->info();
        return pv::makeRenderParams(o, i.lattice, pv::dataScales(i));
    }
};

void requireSameImage(const pv::Image& a, const pv::Image& b) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    std::size_t rgba = 0, cls = 0, depth = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) rgba += a.rgba[i] != b.rgba[i];
    for (std::size_t i = 0; i < a.cls.size(); ++i) {
        cls += a.cls[i] != b.cls[i];
        depth += a.depth[i] != b.depth[i];
    }
    INFO("bytes differing: rgba " << rgba << ", class " << cls << ", depth " << depth);
    CHECK(rgba == 0);
    CHECK(cls == 0);
    CHECK(depth == 0);
}

std::size_t tubePixels(const pv::Image& img) {
    std::size_t n = 0;
    for (auto c : img.cls) n += c != pvk::PV_CLASS_NONE;
    return n;
}

// In-core reference against paged frames with pools of 100%, 35% and 12% of the bricks and of 16 slots.
void checkPools(const Container& c, const pv::RenderOptions& o, std::size_t minTubes) {
    pv::SparseSource in(*c.file);
    pvk::pv_render_params p = c.params(o);
    pv::RenderStats rs;
    pv::Image ref = pv::renderCpu(in, in.grid(), p, &rs);
    REQUIRE(tubePixels(ref) >= minTubes);
    const std::size_t leaves = c.file->leafCount();
    // 16 slots: Stuart's reach spans 24 leaves at this size (anisotropic spacing), so it pages lazily.
    const std::size_t tiny = std::max<std::size_t>(16, pv::minPoolSlots(p.newton.max_wander, c.file->info().lattice));
    for (std::size_t want : {leaves, leaves * 35 / 100, leaves * 12 / 100, tiny}) {
        const std::size_t slots = std::max(want, tiny);
        INFO("pool of " << slots << " slots for " << leaves << " bricks");
        pv::BrickPager pager(*c.file, slots, 8u << 20);
        pv::RenderStats ps;
        pv::Image img = pv::renderCpuPaged(*c.file, in.grid(), p, pager, &ps);
        requireSameImage(ref, img);
        // Only completed samples count, so the work counters match the uninterrupted frame exactly.
        CHECK(ps.samples == rs.samples);
        CHECK(ps.seeds == rs.seeds);
        CHECK(ps.hits == rs.hits);
        const pv::PagingStats& st = pager.stats();
        INFO(pv::jsonText(st.json()));
        CHECK(st.passes >= 2);
        // Resumed passes run only the rays still waiting, never the whole frame again.
        const std::uint64_t pixels = std::uint64_t(p.width) * std::uint64_t(p.height);
        CHECK(st.rayRuns > pixels);  // nothing is resident at first, so some ray waits for a second pass
        CHECK(st.rayRuns < pixels * std::uint64_t(st.passes));
        CHECK(st.distinct <= leaves);
        CHECK(st.loaded >= st.distinct);
        CHECK(st.bytesUploaded == st.loaded * pv::kBrickFloats * sizeof(float));
        // A pool holding every brick never evicts, so nothing is loaded twice.
        if (slots == leaves) CHECK(st.loaded == st.distinct);
        if (slots < leaves / 2) CHECK(st.passes >= 3);
        if (slots < leaves) CHECK(st.loaded > st.slots);
    }
}

}  // namespace

TEST_CASE("paged cpu frames equal the in-core frame byte for byte at every pool size", "[paging]") {
    SECTION("stuart, hdda, cylinders with context DVR") {
        Container c("stuart", {64, 48, 40});
        pv::RenderOptions o;
        o.width = 96;
        o.height = 72;
        o.dvr = true;
        checkPools(c, o, 80);
    }
    SECTION("tornado, mask, spheres") {
        Container c("tornado", {48, 48, 48});
        pv::RenderOptions o;
        o.width = 80;
        o.height = 80;
        o.skip = pvk::PV_SKIP_MASK;
        o.spheres = true;
        checkPools(c, o, 200);
    }
    SECTION("abc, an image of two row bands") {
        Container c("abc", {32, 32, 32});
        pv::RenderOptions o;
        o.width = 520;
        o.height = 520;
        checkPools(c, o, 2000);
    }
    SECTION("abc, none: every sample seeds, also outside the mask") {
        Container c("abc", {40, 40, 40});
        pv::RenderOptions o;
        o.width = 64;
        o.height = 48;
        o.skip = pvk::PV_SKIP_NONE;
        checkPools(c, o, 200);
    }
}

TEST_CASE("the pager serves nearest requests first, pins resident neighbours and evicts the least recently used",
          "[paging]") {
    Container c("stuart", {48, 32, 32});
    const std::size_t leaves = c.file->leafCount();
    REQUIRE(leaves >= 8);
    pv::BrickPager pager(*c.file, 3, 0);
    // Four requests for three slots: the three nearest are loaded, in key order, the farthest waits.
    auto loads = pager.plan({{40, 3}, {10, 1}, {30, 0}, {20, 2}}, {0, 0, 0}, 1);
    REQUIRE(loads.size() == 3);
    CHECK(loads[0].leaf == 1);
    CHECK(loads[1].leaf == 2);
    CHECK(loads[2].leaf == 0);
    CHECK(pager.pageTable()[3] == -1);
    for (const auto& l : loads) CHECK(pager.pageTable()[l.leaf] == std::int32_t(l.slot));
    // Slot of leaf 1 read in pass 5, leaf 2's in pass 4, leaf 0's never since its load: leaf 0 goes first.
    std::vector<std::uint32_t> usage(3, 0);
    usage[std::size_t(pager.pageTable()[1])] = 5;
    usage[std::size_t(pager.pageTable()[2])] = 4;
    const std::int32_t slot0 = pager.pageTable()[0];
    loads = pager.plan({{7, 3}}, usage, 5);
    REQUIRE(loads.size() == 1);
    CHECK(loads[0].leaf == 3);
    CHECK(std::int32_t(loads[0].slot) == slot0);
    CHECK(pager.pageTable()[0] == -1);
    // A sample needing leaves 1 (resident, least recently used now) and 4: leaf 1 is pinned, so leaf 4 takes
    // the slot of leaf 2 instead, though leaf 1 is older.
    usage[std::size_t(pager.pageTable()[3])] = 6;
    usage[std::size_t(pager.pageTable()[2])] = 5;
    usage[std::size_t(pager.pageTable()[1])] = 4;
    loads = pager.plan({{9, 1}, {9, 4}}, usage, 6);
    REQUIRE(loads.size() == 1);
    CHECK(loads[0].leaf == 4);
    CHECK(pager.pageTable()[1] >= 0);
    CHECK(pager.pageTable()[2] == -1);
    const pv::PagingStats& st = pager.stats();
    CHECK(st.loaded == 5);
    CHECK(st.distinct == 5);
    CHECK(st.reloadFactor() == Approx(1.0));
}

TEST_CASE("a pool that cannot hold one sample's bricks is refused instead of looping", "[paging]") {
    Container c("stuart", {64, 48, 40});
    pv::SparseSource in(*c.file);
    pv::RenderOptions o;
    o.width = 48;
    o.height = 36;
    pvk::pv_render_params p = c.params(o);
    // One slot: the first sample whose reach spans two leaves can never have both resident.
    pv::BrickPager pager(*c.file, 1, 0);
    CHECK_THROWS_WITH(pv::renderCpuPaged(*c.file, in.grid(), p, pager), Catch::Contains("cannot hold the bricks one sample needs"));
    CHECK_THROWS_WITH(pv::BrickPager(*c.file, 0, 0), Catch::Contains("the brick pool has no slots"));
}

TEST_CASE("bricksPerSample bounds the leaves within a descent's reach, and minPoolSlots the pool", "[paging]") {
    pv::Lattice L;
    L.dims = {128, 128, 128};
    L.spacing = {1, 1, 1};
    CHECK(pv::bricksPerSample(3.0, L) == 8);    // 7 cells across: two leaves per axis at most
    CHECK(pv::bricksPerSample(4.0, L) == 27);   // 9 cells: three
    L.dims = {128, 128, 8};
    CHECK(pv::bricksPerSample(3.0, L) == 4);    // one leaf deep
    // A reach of up to 8 leaves is requested whole; a wider one pages lazily and 16 slots suffice.
    CHECK(pv::minPoolSlots(3.0, L) == 4);
    L.dims = {128, 128, 128};
    CHECK(pv::minPoolSlots(4.0, L) == 16);
}

TEST_CASE("the host brick cache keeps the most recently used bricks within its capacity", "[paging]") {
    const std::uint64_t brickBytes = pv::kBrickFloats * sizeof(float);
    pv::BrickCache cache(2 * brickBytes + 100);
    REQUIRE(cache.capacity() == 2);
    std::vector<float> a(pv::kBrickFloats, 1.f), b(pv::kBrickFloats, 2.f), d(pv::kBrickFloats, 3.f);
    cache.insert(1, a.data());
    cache.insert(2, b.data());
    REQUIRE(cache.find(1) != nullptr);  // 1 is now the most recent
    cache.insert(3, d.data());          // evicts 2
    CHECK(cache.find(2) == nullptr);
    REQUIRE(cache.find(1) != nullptr);
    CHECK(cache.find(1)[100] == 1.f);
    REQUIRE(cache.find(3) != nullptr);
    CHECK(cache.find(3)[pv::kBrickFloats - 1] == 3.f);
    CHECK(cache.size() == 2);
    pv::BrickCache none(0);
    none.insert(1, a.data());
    CHECK(none.find(1) == nullptr);
}
