// Checks of the frame API shared by the CPU test binary and the Vulkan one: what a second frame may not redo.
#pragma once
#include <catch2/catch.hpp>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "container/pvb_file.h"
#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "render/frame_renderer.h"

namespace pvtest {

// A data set converted into a container in a scratch folder, open as the frame API takes it.
struct FrameContainer {
    std::filesystem::path dir;
    std::shared_ptr<const pv::PvbFile> file;
    FrameContainer(const std::string& name, pv::Dims dims) {
        static int serial = 0;
        dir = std::filesystem::temp_directory_path() /
              ("pvcast-frames-" + std::to_string(::getpid()) + "-" + std::to_string(serial++));
        std::filesystem::create_directories(dir);
        const std::string path = (dir / (name + ".pvb")).string();
        pv::convertToPvb([&] { return pv::openGenerator(name, dims, 0.0); }, path, pv::ConvertOptions{});
        file = std::make_shared<const pv::PvbFile>(path);
    }
    ~FrameContainer() {
        file.reset();
        std::filesystem::remove_all(dir);
    }
    pv::Scene scene() const {
        pv::Scene s;
        s.container = file;
        return s;
    }
};

inline std::size_t linePixels(const pv::Image& img) {
    std::size_t n = 0;
    for (auto c : img.cls) n += c != pvk::PV_CLASS_NONE;
    return n;
}

inline void requireSameFrame(const pv::Image& a, const pv::Image& b) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    std::size_t rgba = 0, cls = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) rgba += a.rgba[i] != b.rgba[i];
    for (std::size_t i = 0; i < a.cls.size(); ++i) cls += a.cls[i] != b.cls[i];
    INFO("bytes differing: rgba " << rgba << ", class " << cls);
    CHECK(rgba == 0);
    CHECK(cls == 0);
}

// The far view at 96x72, then a close-up with every per-frame parameter changed.
inline pv::RenderOptions firstFrame() {
    pv::RenderOptions o;
    o.width = 96;
    o.height = 72;
    return o;
}
inline pv::RenderOptions secondFrame(const pv::Lattice& L, double radius) {
    pv::RenderOptions o = firstFrame();
    o.width = 80;
    o.height = 64;
    const pv::Vec3d lo = L.origin, hi = L.upper();
    o.camera.position = pv::Vec3d{lo[0] + 0.2 * (hi[0] - lo[0]), lo[1] - 0.6 * (hi[1] - lo[1]), lo[2] + 0.7 * (hi[2] - lo[2])};
    o.camera.target = pv::Vec3d{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    o.camera.fovDeg = 45;
    o.radius = 0.6 * radius;
    o.minSwirl = 0.05;
    o.iterations = 6;
    o.stepVoxels = 0.7;
    o.skip = pvk::PV_SKIP_MASK;
    o.spheres = true;
    o.dvr = true;
    o.dvrOpacity = 0.1;
    o.background = {0.3, 0.2, 0.1};
    return o;
}

inline pv::RendererOptions on(const std::string& backend, double budgetMiB = 0) {
    pv::RendererOptions r;
    r.backend = backend;
    r.vramBudgetMiB = budgetMiB;
    r.vulkan.validation = backend == "vulkan";
    return r;
}

// In-core: the second frame, with a new camera, size and parameters, reads, decodes and uploads nothing, and
// equals what a fresh renderer draws for it.
inline void checkResidentSecondFrame(const std::string& backend) {
    FrameContainer c("stuart", {40, 40, 40});
    pv::FrameRenderer r(c.scene(), on(backend));
    const pv::Frame f1 = r.render(firstFrame());
    CHECK(f1.stats.backend == backend);
    CHECK_FALSE(f1.stats.paging.paged);
    CHECK(c.file->bricksRead() == c.file->leafCount());
    CHECK(f1.stats.paging.loaded == c.file->leafCount());
    const std::uint64_t uploaded = r.deviceBytesUploaded();
    if (backend == "vulkan") CHECK(uploaded >= c.file->leafCount() * pv::kBrickFloats * sizeof(float));

    const pv::RenderOptions o2 = secondFrame(r.lattice(), r.defaultRadius());
    const pv::Frame f2 = r.render(o2);
    CHECK(c.file->bricksRead() == c.file->leafCount());
    CHECK(r.deviceBytesUploaded() == uploaded);
    CHECK(f2.stats.paging.loaded == 0);
    REQUIRE(linePixels(f2.image) > 100);

    pv::FrameRenderer fresh(c.scene(), on(backend));
    requireSameFrame(f2.image, fresh.render(o2).image);
    CHECK(r.validationMessages().empty());
}

// Paged: a pool one brick short of the container. The close-up's bricks fit it, so the same view again loads
// nothing; a new view loads fewer bricks than a fresh session does, and both equal the in-core frames.
inline void checkPagedSecondFrame(const std::string& backend) {
    FrameContainer c("stuart", {48, 48, 48});
    const pv::RenderOptions close = secondFrame(c.file->info().lattice, c.file->info().radius);
    const std::size_t leaves = c.file->leafCount();
    const double budget = double(pv::frameOverheadBytes(leaves, c.file->header().maskSize, close.width, close.height) +
                                 (leaves - 1) * (pv::kBrickFloats * sizeof(float) + 4)) / double(1 << 20);
    pv::FrameRenderer r(c.scene(), on(backend, budget));
    const pv::Frame f1 = r.render(close);
    REQUIRE(f1.stats.paging.paged);
    REQUIRE(f1.stats.plan.slots < leaves);
    REQUIRE(f1.stats.paging.distinct <= f1.stats.plan.slots);
    const std::uint64_t reads = c.file->bricksRead(), uploaded = r.deviceBytesUploaded();

    const pv::Frame f2 = r.render(close);
    CHECK(f2.stats.paging.loaded == 0);
    CHECK(c.file->bricksRead() == reads);
    CHECK(r.deviceBytesUploaded() == uploaded);
    requireSameFrame(f1.image, f2.image);

    pv::RenderOptions far = close;
    far.camera = pv::CameraSpec{};
    far.radius = 0;
    far.minSwirl = 0;
    const pv::Frame f3 = r.render(far);
    pv::FrameRenderer freshPaged(c.scene(), on(backend, budget));
    const pv::Frame ref = freshPaged.render(far);
    CHECK(f3.stats.paging.loaded < ref.stats.paging.loaded);
    pv::FrameRenderer inCore(c.scene(), on(backend));
    requireSameFrame(f3.image, inCore.render(far).image);
    REQUIRE(linePixels(f3.image) > 100);
    CHECK(r.validationMessages().empty());
}

// One renderer shared by 4 threads asking for frames at once (a pvcast.Renderer in a thread pool gave 135 of 160
// wrong images on Vulkan, and "rays wait without requesting a brick" when paged): every frame must equal what a
// renderer of its own draws for it. `paged`: a pool of a third of the container's bricks.
inline void checkSharedAcrossThreads(const std::string& backend, bool paged) {
    FrameContainer c("stuart", {40, 40, 40});
    const std::size_t leaves = c.file->leafCount();
    std::vector<pv::RenderOptions> frames;
    for (int i = 0; i < 6; ++i) {
        pv::RenderOptions o = i % 2 ? secondFrame(c.file->info().lattice, c.file->info().radius) : firstFrame();
        o.width += 8 * i;
        o.minSwirl = 0.02 * (i % 3);
        frames.push_back(o);
    }
    double budget = 0;
    if (paged)
        budget = double(pv::frameOverheadBytes(leaves, c.file->header().maskSize, 128, 72) +
                        (leaves / 3) * (pv::kBrickFloats * sizeof(float) + 4)) / double(1 << 20);
    std::vector<pv::Image> alone;
    {
        pv::FrameRenderer solo(c.scene(), on(backend, budget));
        for (const auto& f : frames) alone.push_back(solo.render(f).image);
    }
    pv::FrameRenderer shared(c.scene(), on(backend, budget));
    std::vector<pv::Frame> got(frames.size() * 4);
    std::vector<std::string> errors(4);
    std::atomic<int> next{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            try {
                for (int q; (q = next++) < int(got.size());) got[std::size_t(q)] = shared.render(frames[std::size_t(q) % frames.size()]);
            } catch (const std::exception& e) {
                errors[std::size_t(t)] = e.what();
            }
        });
    for (auto& t : threads) t.join();
    for (const std::string& e : errors) CHECK(e == "");
    std::size_t wrong = 0, pagedFrames = 0;
    for (std::size_t q = 0; q < got.size(); ++q) {
        wrong += got[q].image.rgba != alone[q % frames.size()].rgba || got[q].image.cls != alone[q % frames.size()].cls;
        pagedFrames += got[q].stats.paging.paged;
    }
    CHECK(wrong == 0);
    CHECK(pagedFrames == (paged ? got.size() : 0));
    CHECK(shared.validationMessages().empty());
}

}  // namespace pvtest
