// Tests of the frame API on Vulkan (lavapipe in CI): a second frame re-uploads nothing; refinement adds up to the frame.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <iostream>

#include "progressive_checks.h"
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
    s.convert = [&](double radius) {
        ++conversions;
        return convert(radius);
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
