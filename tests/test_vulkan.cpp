// Tests of the Vulkan backend (lavapipe in CI): pixel parity with the CPU backend, the frame layout, banding.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "render/brick_pager.h"
#include "core/error.h"
#include "core/json.h"
#include "container/pvb_file.h"
#include "container/sparse_source.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"
#include "render/vk_check.h"
#include "render/vk_context.h"
#include "render/vulkan_renderer.h"
#include "pvb_crafts.h"

namespace fs = std::filesystem;

namespace {

// Without a usable Vulkan device the test process exits with 77, which CTest (SKIP_RETURN_CODE 77 on the
// vulkan tests) reports as skipped: visible, unlike a silent pass.
void requireVulkan() {
    std::string why;
    if (pv::vulkanAvailable(&why)) return;
    WARN("no Vulkan device: " << why);
    std::cout << "SKIP: no Vulkan device: " << why << std::endl;
    std::exit(77);
}

struct TempDir {
    fs::path dir;
    TempDir() {
        static int serial = 0;
        dir = fs::temp_directory_path() / ("pvcast-vk-" + std::to_string(::getpid()) + "-" + std::to_string(serial++));
        fs::create_directories(dir);
    }
    ~TempDir() { fs::remove_all(dir); }
    std::string operator/(const std::string& n) const { return (dir / n).string(); }
};

// A generator data set converted to .pvb with default options, opened, and decoded for the CPU backend.
struct DataSet {
    TempDir tmp;
    std::unique_ptr<pv::PvbFile> file;
    std::unique_ptr<pv::SparseSource> src;
    DataSet(const std::string& name, pv::Dims dims) {
        std::string path = tmp / (name + ".pvb");
        pv::convertToPvb([&] { return pv::openGenerator(name, dims, 0.0); }, path, pv::ConvertOptions{});
        file = std::make_unique<pv::PvbFile>(path);
        src = std::make_unique<pv::SparseSource>(*file);
    }
    pvk::pv_render_params params(const pv::RenderOptions& o) const {
        const pv::PvbInfo& info = file->info();
        return pv::makeRenderParams(o, info.lattice, pv::dataScales(info));
    }
};

pv::VulkanOptions withValidation(int bandRows = 0, bool forceStaging = false, bool forcePoolAddress = false) {
    pv::VulkanOptions o;
    o.validation = true;
    o.bandRows = bandRows;
    o.forceStaging = forceStaging;
    o.forcePoolAddress = forcePoolAddress;
    return o;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
}

bool within(std::uint64_t a, std::uint64_t b, double rel) {
    double d = std::fabs(double(a) - double(b));
    return d <= rel * double(std::max(a, b));
}

// Parity of one frame. Tolerances: a different compiler (LLVM in lavapipe, or a GPU's) may contract a*b+c
// into an FMA or round a transcendental differently, which can flip a silhouette pixel or a Newton root at
// the accept threshold. So at most 0.1% of pixels may change class, colours of agreeing pixels stay within
// 2/255 except for 0.1% outliers (shading at grazing angles), and the work counters agree within 0.1%, but for the
// hits within 2%: the seeds of a ray settle on the same point of a tube by design (pv_try_seed), so whether a later
// seed's first local hit lies behind the best one is a near tie that such a rounding flips, and the hit it then
// counts or not lands on the best one, changing no pixel.
void checkParity(const pv::Image& cpu, const pv::Image& gpu, const pv::RenderStats& cs, const pv::RenderStats& gs) {
    REQUIRE(gpu.width == cpu.width);
    REQUIRE(gpu.height == cpu.height);
    REQUIRE(gpu.cls.size() == cpu.cls.size());
    const std::size_t n = cpu.cls.size();
    std::size_t classDiff = 0, colourOutliers = 0, tubes = 0;
    for (std::size_t i = 0; i < n; ++i) {
        tubes += cpu.cls[i] != pvk::PV_CLASS_NONE;
        if (cpu.cls[i] != gpu.cls[i]) {
            ++classDiff;
            continue;
        }
        int d = 0;
        for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(cpu.rgba[i * 4 + c]) - int(gpu.rgba[i * 4 + c])));
        colourOutliers += d > 2;
    }
    INFO("tube pixels " << tubes << " of " << n << ", class differs " << classDiff << ", colour outliers "
                        << colourOutliers);
    INFO("samples " << cs.samples << " / " << gs.samples << ", seeds " << cs.seeds << " / " << gs.seeds << ", hits "
                    << cs.hits << " / " << gs.hits);
    CHECK(classDiff * 1000 <= n);
    CHECK(colourOutliers * 1000 <= n);
    CHECK(within(cs.samples, gs.samples, 1e-3));
    CHECK(within(cs.seeds, gs.seeds, 1e-3));
    CHECK(within(cs.hits, gs.hits, 2e-2));
}

// Every mode (cylinders, spheres, context DVR) under every skip strategy, CPU against Vulkan with validation.
void checkDataSet(const std::string& name, pv::Dims dims, std::uint64_t minTubePixels) {
    requireVulkan();
    DataSet ds(name, dims);
    pv::VulkanRenderer vk(withValidation());
    pv::uploadContainer(vk, *ds.file);
    struct Mode {
        const char* name;
        bool spheres, dvr;
    };
    for (Mode mode : {Mode{"cylinder", false, false}, Mode{"sphere", true, false}, Mode{"dvr", false, true}})
        for (int skip : {pvk::PV_SKIP_NONE, pvk::PV_SKIP_MASK, pvk::PV_SKIP_HDDA}) {
            INFO(name << " " << mode.name << " skip " << skip);
            pv::RenderOptions o;
            o.width = 160;
            o.height = 120;
            o.radius = ds.file->info().radius;
            o.spheres = mode.spheres;
            o.dvr = mode.dvr;
            o.skip = skip;
            pvk::pv_render_params p = ds.params(o);
            pv::RenderStats cs, gs;
            pv::Image cpu = pv::renderCpu(*ds.src, ds.src->grid(), p, &cs);
            pv::Image gpu = vk.render(ds.src->grid(), p, &gs);
            checkParity(cpu, gpu, cs, gs);
            // The comparison means little on a nearly empty frame.
            std::uint64_t tubes = 0;
            for (auto c : cpu.cls) tubes += c != pvk::PV_CLASS_NONE;
            CHECK(tubes >= minTubePixels);
        }
    INFO(joined(vk.validationMessages()));
    CHECK(vk.validationMessages().empty());
}

}  // namespace

TEST_CASE("vulkan matches the cpu backend on stuart", "[vulkan]") { checkDataSet("stuart", {64, 48, 40}, 200); }
TEST_CASE("vulkan matches the cpu backend on moving-center", "[vulkan]") {
    checkDataSet("moving-center", {40, 40, 40}, 200);
}
TEST_CASE("vulkan matches the cpu backend on tornado", "[vulkan]") { checkDataSet("tornado", {48, 48, 48}, 400); }
TEST_CASE("vulkan matches the cpu backend on abc", "[vulkan]") { checkDataSet("abc", {40, 40, 40}, 1000); }
// Half of what 40^3 Borromean showed were tubes about roots not converged in position (its far field, where v and w
// are tiny and |f| is small without v and w being parallel); roots must now be (PV_ROOT_SETTLED).
TEST_CASE("vulkan matches the cpu backend on borromean", "[vulkan]") { checkDataSet("borromean", {40, 40, 40}, 400); }

// Out-of-core Vulkan frames against the in-core Vulkan frame on the same device: the same shader and data,
// so the same bytes, whatever the pool size; and the same paging decisions as the CPU backend's pager.
void checkPagedPools(const std::string& name, pv::Dims dims, const pv::RenderOptions& o, bool forceStaging, int bandRows = 0) {
    requireVulkan();
    DataSet ds(name, dims);
    pvk::pv_render_params p = ds.params(o);
    // The staged run also reads its bricks through the pool's device address (the path of pools too large for one
    // texel buffer); the other reads texels. Both must give the bytes of the texel path's in-core frame.
    pv::VulkanRenderer vk(withValidation(bandRows, forceStaging, forceStaging));
    pv::uploadContainer(vk, *ds.file);
    pv::RenderStats rs;
    pv::Image ref = vk.render(ds.src->grid(), p, &rs);
    {
        pv::VulkanRenderer texels(withValidation());
        pv::uploadContainer(texels, *ds.file);
        pv::Image t = texels.render(ds.src->grid(), p);
        CHECK(t.rgba == ref.rgba);
        CHECK(t.cls == ref.cls);
        CHECK(t.depth == ref.depth);
        CHECK(texels.validationMessages().empty());
    }
    std::size_t tubes = 0;
    for (auto c : ref.cls) tubes += c != pvk::PV_CLASS_NONE;
    REQUIRE(tubes >= 50);
    const std::size_t leaves = ds.file->leafCount();
    const std::size_t tiny = std::max<std::size_t>(16, pv::minPoolSlots(p.newton.max_wander, ds.file->info().lattice));
    for (std::size_t slots : {leaves, leaves * 35 / 100, leaves * 12 / 100, tiny}) {
        INFO(name << ": pool of " << slots << " slots for " << leaves << " bricks");
        pv::BrickPager pager(*ds.file, slots, 4u << 20);
        vk.uploadPaged(ds.file->maskBytes(), slots);
        pv::RenderStats ps;
        pv::Image img = vk.renderPaged(ds.src->grid(), p, pager, &ps);
        INFO(pv::jsonText(pager.stats().json()));
        std::size_t diff = 0;
        for (std::size_t i = 0; i < ref.rgba.size(); ++i) diff += ref.rgba[i] != img.rgba[i];
        for (std::size_t i = 0; i < ref.cls.size(); ++i) diff += ref.cls[i] != img.cls[i] || ref.depth[i] != img.depth[i];
        CHECK(diff == 0);
        CHECK(ps.samples == rs.samples);
        CHECK(ps.seeds == rs.seeds);
        CHECK(ps.hits == rs.hits);
        CHECK(pager.stats().passes >= 2);
        // Resumed passes run only the rays still waiting, never the whole frame again.
        const std::uint64_t pixels = std::uint64_t(p.width) * std::uint64_t(p.height);
        CHECK(pager.stats().rayRuns > pixels);  // nothing is resident at first, so some ray waits for a second pass
        CHECK(pager.stats().rayRuns < pixels * std::uint64_t(pager.stats().passes));
        if (slots == leaves) CHECK(pager.stats().loaded == pager.stats().distinct);
        if (slots < leaves) CHECK(pager.stats().loaded > slots);
    }
    // The in-core path still works after out-of-core frames replaced its buffers.
    pv::uploadContainer(vk, *ds.file);
    pv::Image again = vk.render(ds.src->grid(), p);
    CHECK(again.rgba == ref.rgba);
    INFO(joined(vk.validationMessages()));
    CHECK(vk.validationMessages().empty());
}

TEST_CASE("vulkan out-of-core frames equal the in-core frame byte for byte at every pool size", "[vulkan]") {
    pv::RenderOptions o;
    o.width = 96;
    o.height = 72;
    o.dvr = true;
    checkPagedPools("stuart", {64, 48, 40}, o, false);
    o.dvr = false;
    o.spheres = true;
    o.skip = pvk::PV_SKIP_MASK;
    checkPagedPools("tornado", {48, 48, 48}, o, true);  // staged brick uploads (discrete-GPU path), device-address reads
    // Bands of 16 rows: resumed passes map listed rays back to pixels below the first band, lists restart per band.
    checkPagedPools("tornado", {48, 48, 48}, o, false, 16);
}

TEST_CASE("vulkan frame layout: a 1x1 ray onto a known tube hits at the cpu's depth", "[vulkan]") {
    requireVulkan();
    DataSet ds("moving-center", {40, 40, 40});
    pv::VulkanRenderer vk(withValidation());
    // The exact line x = 3/2 - t/2, y = t/2 - 1/2 passes (0.5, 0.5, 2) along (-1/2, 1/2, 1); (1, 1, 0) is normal
    // to it, so a ray from 3 units out along that normal meets the tube at depth 3 - radius.
    pv::RenderOptions o;
    o.width = o.height = 1;
    o.radius = ds.file->info().radius;
    double s = 3 / std::sqrt(2.0);
    o.camera.position = pv::Vec3d{0.5 + s, 0.5 + s, 2};
    o.camera.target = pv::Vec3d{0.5, 0.5, 2};
    pvk::pv_render_params p = ds.params(o);
    CHECK_THROWS_WITH(vk.render(ds.src->grid(), p), Catch::Contains("called before upload"));  // nothing uploaded yet
    pv::uploadContainer(vk, *ds.file);
    pv::RenderStats cs, gs;
    pv::Image cpu = pv::renderCpu(*ds.src, ds.src->grid(), p, &cs);
    pv::Image gpu = vk.render(ds.src->grid(), p, &gs);
    REQUIRE(cpu.cls[0] == pvk::PV_CLASS_CORE);
    CHECK(gpu.cls[0] == cpu.cls[0]);
    CHECK(cpu.depth[0] == Approx(3 - o.radius).margin(0.05 * o.radius));
    CHECK(gpu.depth[0] == Approx(cpu.depth[0]).margin(1e-4));
    CHECK(gpu.rgba == cpu.rgba);
    CHECK(gs.samples == cs.samples);
    CHECK(gs.seeds == cs.seeds);
    CHECK(gs.hits == cs.hits);
    INFO(joined(vk.validationMessages()));
    CHECK(vk.validationMessages().empty());
}

// The filter only skips seeds that cannot yield a hit (see test_skip_parity.cpp), on the device as on the CPU:
// per pixel the three skip modes agree exactly. Tiny frames keep lavapipe's unfiltered march short.
TEST_CASE("vulkan skip none, mask and hdda give the same image", "[vulkan]") {
    requireVulkan();
    for (const char* name : {"tornado", "borromean"}) {
        DataSet ds(name, {32, 32, 32});
        pv::VulkanRenderer vk(withValidation());
        pv::uploadContainer(vk, *ds.file);
        pv::RenderOptions o;
        o.width = 48;
        o.height = 36;
        o.radius = ds.file->info().radius;
        pv::Image img[3];
        pv::RenderStats st[3];
        for (int skip : {pvk::PV_SKIP_NONE, pvk::PV_SKIP_MASK, pvk::PV_SKIP_HDDA}) {
            o.skip = skip;
            img[skip] = vk.render(ds.src->grid(), ds.params(o), &st[skip]);
        }
        std::size_t tubes = 0;
        for (auto c : img[0].cls) tubes += c != pvk::PV_CLASS_NONE;
        INFO(name << ": tube pixels " << tubes << ", hits " << st[0].hits << " / " << st[1].hits);
        CHECK(tubes >= 40);
        for (int skip : {pvk::PV_SKIP_MASK, pvk::PV_SKIP_HDDA}) {
            CHECK(img[skip].cls == img[0].cls);
            CHECK(img[skip].rgba == img[0].rgba);
            CHECK(img[skip].depth == img[0].depth);
            CHECK(st[skip].hits == st[0].hits);
        }
        INFO(joined(vk.validationMessages()));
        CHECK(vk.validationMessages().empty());
    }
}

TEST_CASE("vulkan row bands and staging copies give exactly the plain image and counts", "[vulkan]") {
    requireVulkan();
    DataSet ds("stuart", {64, 48, 40});
    pv::RenderOptions o;
    o.width = 160;
    o.height = 120;
    o.dvr = true;
    pvk::pv_render_params p = ds.params(o);
    // 16-row bands: seven full bands and a half one, each with its own counters. Staging copies are the path
    // of discrete GPUs, whose device memory the host cannot map; lavapipe runs it only when forced.
    pv::VulkanRenderer banded(withValidation(16, true)), whole(withValidation());
    pv::uploadContainer(banded, *ds.file);
    pv::uploadContainer(whole, *ds.file);
    pv::RenderStats bs, ws;
    pv::Image b = banded.render(ds.src->grid(), p, &bs), w = whole.render(ds.src->grid(), p, &ws);
    CHECK(b.rgba == w.rgba);
    CHECK(b.cls == w.cls);
    CHECK(b.depth == w.depth);
    CHECK(bs.samples == ws.samples);
    CHECK(bs.seeds == ws.seeds);
    CHECK(bs.hits == ws.hits);
    CHECK(ws.hits > 0);
    INFO(joined(banded.validationMessages()) << joined(whole.validationMessages()));
    CHECK(banded.validationMessages().empty());
    CHECK(whole.validationMessages().empty());
}

TEST_CASE("vulkan refuses inconsistent uploads", "[vulkan]") {
    requireVulkan();
    DataSet ds("moving-center", {16, 16, 16});
    pv::VulkanRenderer vk(withValidation());
    std::vector<std::uint8_t> mask = ds.file->maskBytes();
    std::size_t leaves = ds.file->leafCount();
    std::vector<float> pool(leaves * pv::kBrickFloats);
    std::vector<std::int32_t> pages(leaves, 0);
    CHECK_NOTHROW(vk.upload(mask, pages, pool.data(), pool.size()));
    std::vector<std::int32_t> shortTable(leaves - 1, 0);
    CHECK_THROWS_WITH(vk.upload(mask, shortTable, pool.data(), pool.size()),
                      Catch::Contains("the page table has " + std::to_string(leaves - 1) + " entries for " + std::to_string(leaves) + " leaves"));
    pages[0] = std::int32_t(leaves);  // one past the last slot
    CHECK_THROWS_WITH(vk.upload(mask, pages, pool.data(), pool.size()),
                      Catch::Contains("the page table names pool slot " + std::to_string(leaves) + " of " + std::to_string(leaves)));
    pages[0] = 0;
    CHECK_THROWS_WITH(vk.upload(mask, pages, pool.data(), pool.size() - 1), Catch::Contains("not a whole number of bricks"));
    std::vector<std::uint8_t> notAGrid(mask.size(), 0);
    CHECK_THROWS_WITH(vk.upload(notAGrid, pages, pool.data(), pool.size()), Catch::Contains("lacks the NanoVDB magic number"));
    CHECK(vk.validationMessages().empty());
}

TEST_CASE("vulkan validation messages are collected", "[vulkan]") {
    requireVulkan();
    pv::VulkanContext::Options o;
    o.validation = true;
    pv::VulkanContext ctx(o);
    CHECK(ctx.messages().empty());
    // A wrong sType is harmless to the driver but a validation error: proof that the empty lists above mean
    // something, i.e. that the layer is loaded and its messenger reaches us.
    VkFenceCreateInfo bad{};
    bad.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
    VkFence fence = VK_NULL_HANDLE;
    vkCreateFence(ctx.device(), &bad, nullptr, &fence);
    if (fence) vkDestroyFence(ctx.device(), fence, nullptr);
    std::vector<std::string> m = ctx.messages();
    REQUIRE(!m.empty());
    CHECK_THAT(m[0], Catch::Contains("VUID-VkFenceCreateInfo-sType"));
}

TEST_CASE("vulkan devices are listed and chosen by index or name", "[vulkan]") {
    requireVulkan();
    std::vector<std::string> devices = pv::listVulkanDevices();
    REQUIRE(!devices.empty());
    CHECK(devices[0].rfind("0: ", 0) == 0);
    pv::VulkanContext::Options o;
    o.device = "0";
    pv::VulkanContext byIndex(o);
    CHECK(!byIndex.info().name.empty());
    // Any part of the name, in any case, picks the same device.
    o.device = byIndex.info().name.substr(0, 3);
    for (char& c : o.device) c = char(std::toupper(static_cast<unsigned char>(c)));
    pv::VulkanContext byName(o);
    CHECK(byName.info().name == byIndex.info().name);
    // The default prefers hardware, so a CPU device (lavapipe) as default means there is no GPU.
    std::string why;
    pv::VulkanContext byDefault{pv::VulkanContext::Options{}};
    CHECK(pv::vulkanGpuAvailable(&why) == (byDefault.info().type != VK_PHYSICAL_DEVICE_TYPE_CPU));
    o.device = "no-such-device-xyz";
    CHECK_THROWS_WITH(pv::VulkanContext(o), Catch::Contains("matches no Vulkan device"));
    o.device = "99";
    CHECK_THROWS_WITH(pv::VulkanContext(o), Catch::Contains("no such Vulkan device"));
}

TEST_CASE("vulkan result codes are named in errors", "[vulkan]") {
    CHECK(pv::vkResultName(VK_ERROR_OUT_OF_DEVICE_MEMORY) == "VK_ERROR_OUT_OF_DEVICE_MEMORY");
    CHECK(pv::vkResultName(VK_ERROR_DEVICE_LOST) == "VK_ERROR_DEVICE_LOST");
    CHECK(pv::vkResultName(VkResult(-1234567)) == "VkResult(-1234567)");
    CHECK_NOTHROW(PV_VK_CHECK(VK_SUCCESS));
    CHECK_THROWS_WITH(PV_VK_CHECK(VK_ERROR_OUT_OF_HOST_MEMORY),
                      Catch::Contains("VK_ERROR_OUT_OF_HOST_MEMORY") && Catch::Contains("Vulkan:"));
}

TEST_CASE("the Vulkan render refuses crafted containers with one line, never a blank image", "[vulkan][hostile]") {
    requireVulkan();
    pvcraft::Scratch s;
    const std::string base = pvcraft::baseContainer(s);
    for (const pvcraft::Craft& c : pvcraft::crafts()) {
        INFO(c.what);
        const std::string path = pvcraft::craftFile(s, base, c);
        pvtest::requireCleanFailure(pvtest::pvcast(s, "render " + path + " --backend vulkan --device llvmpipe --width 16 "
                                                      "--height 16 -o " + (s / "x.png")),
                                    c.message);
        CHECK_FALSE(fs::exists(s / "x.png"));
    }
}
