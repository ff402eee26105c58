// Tests of the frame API on Vulkan (lavapipe in CI): a second frame re-uploads nothing; refinement adds up to the frame.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>

#include "progressive_checks.h"
#include "converter/memory_reader.h"
#include "core/generators.h"
#include "input/scene.h"

namespace {

// Without a usable Vulkan device the process exits with 77: CTest reports the vulkan tests as skipped.
void requireVulkan() {
    std::string why;
    if (pv::vulkanAvailable(&why)) return;
    std::cout << "SKIP: no Vulkan device: " << why << std::endl;
    std::exit(77);
}

}  // namespace

TEST_CASE("vulkan: a second frame over a resident container reads and uploads nothing", "[vulkan][frame]") {
    requireVulkan();
    pvtest::checkResidentSecondFrame("vulkan");
}

TEST_CASE("vulkan: a paged second frame loads only the bricks the first did not leave resident", "[vulkan][frame]") {
    requireVulkan();
    pvtest::checkPagedSecondFrame("vulkan");
}

TEST_CASE("vulkan: one renderer shared by 4 threads gives each frame the image it renders alone", "[vulkan][frame][hostile]") {
    requireVulkan();
    SECTION("in core") { pvtest::checkSharedAcrossThreads("vulkan", false); }
    SECTION("paged") { pvtest::checkSharedAcrossThreads("vulkan", true); }
}

TEST_CASE("vulkan: a dense input is converted for the device once, again only for a wider radius", "[vulkan][frame]") {
    requireVulkan();
    pv::InputOptions in;
    in.input = "stuart";
    in.dims = {32, 32, 32};
    pv::Scene s = pv::openScene(in, false, false);
    int conversions = 0;
    auto convert = s.convert;
    s.convert = [&](double radius, double minStrength) {
        ++conversions;
        return convert(radius, minStrength);
    };
    pv::FrameRenderer r(s, pvtest::on("vulkan"));
    const double r0 = r.defaultRadius();
    pv::Frame f1 = r.render(pvtest::firstFrame());
    pv::RenderOptions o2 = pvtest::secondFrame(r.lattice(), r0);
    const std::uint64_t uploaded = r.deviceBytesUploaded();
    pv::Frame f2 = r.render(o2);
    CHECK(conversions == 1);
    CHECK(r.deviceBytesUploaded() == uploaded);
    o2.radius = 1.5 * r0;
    pv::Frame f3 = r.render(o2);
    CHECK(conversions == 2);
    CHECK(r.deviceBytesUploaded() > uploaded);
    // The device's frame equals the CPU backend's dense frame in line classes (floating-point contraction may
    // move a few pixels: the parity tests bound it).
    pv::FrameRenderer cpu(s, pvtest::on("cpu"));
    pv::Frame c3 = cpu.render(o2);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < c3.image.cls.size(); ++i) differ += c3.image.cls[i] != f3.image.cls[i];
    CHECK(differ <= c3.image.cls.size() / 500);
    REQUIRE(pvtest::linePixels(f3.image) > 100);
    CHECK(r.validationMessages().empty());
}

TEST_CASE("vulkan: refinement passes add up to the frame, in-core and paged", "[vulkan][progressive]") {
    requireVulkan();
    pvtest::checkRefinement("vulkan");
}

TEST_CASE("vulkan: annotations and a solid look the same on both backends", "[vulkan][annotate][solids]") {
    requireVulkan();
    // The moving center with a ball of NaN (--nan-as-solid) around its line's middle, annotated.
    pv::Grid v = pv::generate("moving-center", {24, 24, 24});
    for (int k = 0; k < 24; ++k)
        for (int j = 0; j < 24; ++j)
            for (int i = 0; i < 24; ++i) {
                const pv::Vec3d x = v.lattice.world(i, j, k);
                if (std::hypot(x[0] - 0.5, x[1] - 0.5, x[2] - 2.0) < 0.6)
                    for (int c = 0; c < 3; ++c) v.at(i, j, k)[c] = std::numeric_limits<float>::quiet_NaN();
            }
    const pv::MemoryVolume m{v.data.data(), pv::SampleType::Float32, v.lattice, 3, {24 * 24 * 12, 24 * 12, 12, 4}, "v"};
    const pv::Scene scene = pv::readerScene([m] { return pv::openMemoryVolume(m); }, "v", pv::WChoice::parse("a"),
                                            nullptr, false, true);
    pv::RenderOptions o;
    o.width = 120;
    o.height = 90;
    o.camera.position = pv::Vec3d{4.5, -3.5, 2.0};
    o.camera.target = pv::Vec3d{0.5, 0.5, 2.0};
    o.outline = o.legend = o.axes = true;
    pv::FrameRenderer gpu(scene, pvtest::on("vulkan")), cpu(scene, pvtest::on("cpu"));
    const pv::Frame g = gpu.render(o), c = cpu.render(o);
    REQUIRE(pvtest::linePixels(c.image) > 50);
    // Where the kernel's pixels agree (all but a few, floating-point contraction), so do the annotated ones.
    std::size_t clsDiffer = 0, rgbaDiffer = 0;
    for (std::size_t i = 0; i < c.image.cls.size(); ++i) {
        clsDiffer += c.image.cls[i] != g.image.cls[i];
        if (c.image.cls[i] == g.image.cls[i] && c.image.depth[i] == g.image.depth[i] && c.image.cls[i] == 0)
            for (int q = 0; q < 3; ++q) rgbaDiffer += c.image.rgba[i * 4 + q] != g.image.rgba[i * 4 + q];
    }
    CHECK(clsDiffer <= c.image.cls.size() / 500);
    CHECK(rgbaDiffer == 0);
    CHECK(gpu.validationMessages().empty());
}
