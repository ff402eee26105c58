// The frame API's state: the chosen backend and what is resident, kept across frames until a frame needs more.
#include "render/frame_renderer.h"

#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <mutex>
#include <optional>

#include "container/halo.h"
#include "container/pvb_file.h"
#include "container/sparse_source.h"
#include "container/strength.h"
#include "core/clock.h"
#include "core/dense_source.h"
#include "core/error.h"
#include "core/fields.h"
#include "core/mask.h"
#include "core/printable.h"
#include "core/value_histogram.h"
#include "render/annotate.h"
#include "render/cpu_renderer.h"
#include "render/frame_backend.h"

namespace pv {

namespace {

// An in-core frame in paging terms: every brick loaded once (by the frame that made them resident).
PagingStats inCoreStats(const PvbFile& file, const PoolPlan& plan, bool loadedNow) {
    PagingStats s;
    s.slots = plan.slots;
    s.leaves = file.leafCount();
    s.passes = 1;
    if (loadedNow) {
        s.loaded = s.distinct = s.leaves;
        s.bytesDecoded = s.bytesUploaded = std::uint64_t(s.leaves) * kBrickFloats * sizeof(float);
    }
    return s;
}

}  // namespace

struct FrameRenderer::Impl {
    // One frame at a time: what a frame makes resident (fields, mask, pager, device pool) is shared state, so
    // frames asked from several threads (one pvcast.Renderer in a thread pool) are rendered in turn.
    mutable std::mutex frameMutex;
    Scene series;  // a time series' scene (times and step opener); empty for a single field
    std::size_t step = 0;
    Scene scene;   // what renders: the single field, or the series' current step
    RendererOptions opt;
    std::string backend;  // device's name

    // Dense input on the CPU: the fields and the mask, dilated by maskRadius.
    std::shared_ptr<const FieldSet> fields;
    std::unique_ptr<PvMask> mask;
    std::unique_ptr<DenseSource> dense;
    double maskRadius = 0;
    float maskRate = -1;  // the strength criterion's rate the mask was computed with

    // A container (the scene's, or the dense input converted for the device at fileRadius) and what of it is
    // resident under `plan`: the backend's bricks or pool, and the pager when paging.
    std::shared_ptr<const PvbFile> file;
    double fileRadius = 0, fileStrength = -1;
    bool contextLogged = false;
    pvk::pv_render_params lastParams{};  // the last frame's kernel block: what its annotations draw
    // What the context volume's default transfer function spans, once per renderer (-v).
    void logContext(double high, double peak) {
        log("context: vorticity magnitude 0 .. " + formatted("%.4g", high) + " (" + formatted("%g", 100 * kContextQuantile) +
            "% of the fluid nodes lie below; peak " + formatted("%.4g", peak) + "), --context-max sets the top");
        contextLogged = true;
    }
    bool planned = false;
    PoolPlan plan;
    std::unique_ptr<BrickPager> pager;
    // Chosen once, at construction; declared last, so what it holds of `file` goes before the file does.
    std::unique_ptr<FrameBackend> device;

    void log(const std::string& line) const {
        if (opt.log) opt.log(line);
    }

    // A step read ahead (prefetch): its scene, the worker decoding its bricks and the flag that stops it.
    struct Ahead {
        std::size_t step = 0;
        Scene scene;
        std::shared_ptr<std::atomic<bool>> stop;
        std::future<void> job;
    };
    std::optional<Ahead> ahead;
    void dropAhead() {
        if (!ahead) return;
        ahead->stop->store(true);
        if (ahead->job.valid()) ahead->job.wait();
        ahead.reset();
    }
    // The leaves of `next` at the places of this step's resident bricks (the current view's), then the rest.
    std::vector<std::size_t> aheadOrder(const PvbFile& next) const;

    void chooseBackend();
    // Makes step k the scene; what the previous step held resident is released first.
    void selectStep(std::size_t k);
    // The step frame o shows (a series), or the refusal of a time asked of a single field.
    void selectFor(const RenderOptions& o) {
        if (series.step) selectStep(o.time ? series.times.nearest(*o.time) : 0);
        else if (o.time)
            throw Error("--time picks a step of a time series; this input is a single field (no time axis)");
    }
    // Dense input on the CPU: the fields and a mask for frame o, loaded or recomputed where o needs more; o's
    // kernel block.
    pvk::pv_render_params denseResident(const RenderOptions& o, Clock::time_point t0);
    void dropResident() {
        device->drop();
        pager.reset();
        planned = false;
    }
    // The frame's pixels of `sub`, as an image of the subset's grid (the whole frame for the default subset).
    Frame renderPixels(const RenderOptions& o, const PixelSubset& sub);
    Image renderDense(const RenderOptions& o, FrameStats& st, Clock::time_point t0, const PixelSubset& sub);
    Image renderContainer(const RenderOptions& o, FrameStats& st, Clock::time_point t0, const PixelSubset& sub);
    const PvbFile& containerFor(const RenderOptions& o);
    void replan(const pvk::pv_render_params& p);
};

// Vulkan always for "vulkan" (failing loudly), never for "cpu". auto takes a GPU when one opens: a CPU
// implementation such as lavapipe renders slower than the CPU backend on the same cores (bench), so auto prefers
// the CPU backend there, and says so when there is no Vulkan device at all.
void FrameRenderer::Impl::chooseBackend() {
    const std::string& b = opt.backend;
    if (b != "auto" && b != "cpu" && b != "vulkan") throw Error("--backend must be vulkan, cpu or auto, not '" + b + "'");
    bool vulkan = b == "vulkan";
    if (vulkan && !scene.container && !scene.convert) throw Error("this input cannot be rendered on Vulkan (no converter given)");
    if (b == "auto" && (scene.container || scene.convert)) {
        std::string why;
        if (vulkanGpuAvailable(&why)) vulkan = true;
        else if (vulkanAvailable()) log("backend: CPU (" + why + ")");
        else if (opt.note) opt.note("no Vulkan device (" + why + "); rendering on the CPU");
    }
    device = vulkan ? makeVulkanBackend(opt) : makeCpuBackend(opt);
    backend = device->name();
}

FrameRenderer::FrameRenderer(Scene scene, RendererOptions options) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    if (scene.step) {
        if (scene.times.size() == 0) throw Error("internal: a series scene needs its times");
        m.series = std::move(scene);
        scene = m.series.step(0);
        if (scene.step) throw Error("internal: a series step cannot be a series");
    }
    if (!scene.container && !scene.fields) throw Error("internal: a scene needs a container or fields");
    if (scene.container) scene.lattice = scene.container->info().lattice;
    if (!(options.vramBudgetMiB >= 0 && options.vramBudgetMiB < 1e9))
        throw Error("--vram-budget must be a number of MiB between 0 and 1e9");
    if (!(options.hostCacheMiB >= 0 && options.hostCacheMiB < 1e9))
        throw Error("--host-cache must be a number of MiB between 0 and 1e9");
    m.scene = std::move(scene);
    m.opt = std::move(options);
    m.file = m.scene.container;
    m.chooseBackend();
}

FrameRenderer::~FrameRenderer() { impl_->dropAhead(); }

std::vector<std::size_t> FrameRenderer::Impl::aheadOrder(const PvbFile& next) const {
    std::vector<std::size_t> order;
    std::vector<bool> taken(next.leafCount(), false);
    if (file) {
        const auto* leaves = file->mask().tree().getFirstLeaf();
        const pnanovdb_buf_t buf = maskBuffer(next);
        auto take = [&](std::size_t i) {
            const nanovdb::Coord o = leaves[i].origin();
            int leaf = -1, active = 0;
            pvk::pv_topo_lookup(buf, pvk::ivec3(o[0], o[1], o[2]), leaf, active);
            if (leaf >= 0 && !taken[std::size_t(leaf)]) taken[std::size_t(leaf)] = true, order.push_back(std::size_t(leaf));
        };
        if (pager) {
            const std::vector<std::int32_t>& table = pager->pageTable();
            for (std::size_t i = 0; i < table.size(); ++i)
                if (table[i] >= 0) take(i);
        } else {
            for (std::size_t i = 0; i < file->leafCount(); ++i) take(i);
        }
    }
    for (std::size_t i = 0; i < taken.size(); ++i)
        if (!taken[i]) order.push_back(i);
    return order;
}

void FrameRenderer::prefetch(double time) {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.frameMutex);  // the step shown and the one ahead change under a frame's lock
    if (!m.series.step) return;
    const std::size_t k = m.series.times.nearest(time);
    if (k == m.step || (m.ahead && m.ahead->step == k)) return;
    m.dropAhead();
    Scene next = m.series.step(k);
    if (!next.container) return;  // dense input: its fields are derived when shown
    Impl::Ahead a;
    a.step = k;
    a.stop = std::make_shared<std::atomic<bool>>(false);
    auto file = next.container;
    a.scene = std::move(next);
    const std::uint64_t bytes = std::uint64_t(m.opt.hostCacheMiB * double(1 << 20));
    a.job = std::async(std::launch::async, [file, order = m.aheadOrder(*file), bytes, stop = a.stop] {
        try {
            file->prefetch(order, bytes, stop.get());
        } catch (const Error&) {
            // A damaged brick is reported when the step is shown and reads it itself.
        }
    });
    m.log("step " + std::to_string(k) + ": reading ahead up to " + std::to_string(bytes >> 20) + " MiB of its bricks");
    m.ahead = std::move(a);
}

std::size_t FrameRenderer::prefetchedBricks() const {
    const Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.frameMutex);
    if (m.ahead && m.ahead->scene.container) return m.ahead->scene.container->prefetchedBricks();
    return m.file ? m.file->prefetchedBricks() : 0;
}

void FrameRenderer::Impl::selectStep(std::size_t k) {
    if (k == step) return;
    const auto t = Clock::now();
    dropResident();
    fields.reset();
    dense.reset();
    mask.reset();
    file.reset();
    fileRadius = 0;
    maskRadius = 0;
    maskRate = -1;
    Scene next;
    if (ahead && ahead->step == k) {
        ahead->stop->store(true);  // what it has decoded so far stays with the file
        if (ahead->job.valid()) ahead->job.wait();
        next = std::move(ahead->scene);
        log("step " + std::to_string(k) + ": " + std::to_string(next.container ? next.container->prefetchedBricks() : 0) +
            " bricks read ahead");
        ahead.reset();
    } else {
        dropAhead();
        next = series.step(k);
    }
    if (next.container) next.lattice = next.container->info().lattice;
    if (!next.lattice.sameAs(scene.lattice))
        throw Error("step " + std::to_string(k) + " of the series is not on the lattice of its other steps");
    scene = std::move(next);
    file = scene.container;
    step = k;
    log("step " + std::to_string(k) + " (t = " + formatted("%g", series.times.times()[k]) + ") opened in " + formatted("%.3f s", since(t)));
}

const Lattice& FrameRenderer::lattice() const { return impl_->scene.lattice; }
const TimeAxis* FrameRenderer::times() const { return impl_->series.step ? &impl_->series.times : nullptr; }
std::size_t FrameRenderer::step() const { return impl_->step; }

double FrameRenderer::maxRadius() const {
    const Impl& m = *impl_;
    return m.scene.container ? m.scene.container->info().radius : std::numeric_limits<double>::infinity();
}

double FrameRenderer::defaultRadius() const {
    const Impl& m = *impl_;
    return m.scene.container ? m.scene.container->info().radius : tubeRadius(RenderOptions{}, m.scene.lattice);
}

const std::string& FrameRenderer::backend() const { return impl_->backend; }
std::string FrameRenderer::deviceName() const { return impl_->device->deviceName(); }
std::string FrameRenderer::driverName() const { return impl_->device->driverName(); }
std::uint64_t FrameRenderer::deviceBytesUploaded() const {
    std::lock_guard<std::mutex> lock(impl_->frameMutex);
    return impl_->device->bytesUploaded();
}
std::vector<std::string> FrameRenderer::validationMessages() const {
    std::lock_guard<std::mutex> lock(impl_->frameMutex);
    return impl_->device->validationMessages();
}

Frame FrameRenderer::render(const RenderOptions& o) {
    Frame f = impl_->renderPixels(o, PixelSubset{});
    annotate(o, f.image.rgba, f.image.depth);
    return f;
}

void FrameRenderer::annotate(const RenderOptions& o, std::vector<std::uint8_t>& rgba, const std::vector<float>& depth) const {
    if (!wantsAnnotations(o)) return;
    const pvk::pv_render_params& p = impl_->lastParams;
    if (p.width != o.width || p.height != o.height || rgba.size() != std::size_t(o.width) * o.height * 4) return;
    pv::annotate(rgba, depth, p, o);
}

FrameStats FrameRenderer::renderInto(const RenderOptions& o, const PixelSubset& subset, Image& into) {
    checkSubset(subset);
    Frame f = impl_->renderPixels(o, subset);  // checks the options, the frame size among them
    if (into.width != o.width || into.height != o.height) into = Image(o.width, o.height);
    scatterSubset(f.image, subset, into);
    return f.stats;
}

Frame FrameRenderer::Impl::renderPixels(const RenderOptions& o, const PixelSubset& sub) {
    std::lock_guard<std::mutex> lock(frameMutex);
    selectFor(o);
    const auto t0 = Clock::now();
    Frame f;
    FrameStats& st = f.stats;
    st.backend = backend;
    st.device = device->deviceName();
    st.driver = device->driverName();
    st.threads = tbb::info::default_concurrency();
    // A subset that misses a small frame altogether (an offset past its edge) has no pixel to render.
    if (sub.width(o.width) < 1 || sub.height(o.height) < 1) {
        makeRenderParams(o, scene.lattice, DataScales{});  // still refuse bad options
        f.image = Image(sub.width(o.width), sub.height(o.height));
        return f;
    }
    f.image = scene.container || device->needsContainer() ? renderContainer(o, st, t0, sub) : renderDense(o, st, t0, sub);
    return f;
}

void FrameRenderer::prepare(const RenderOptions& o) {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.frameMutex);
    m.selectFor(o);
    if (m.scene.container) return;  // a user's container has nothing to compute; its bricks load with the frame
    if (m.device->needsContainer()) m.containerFor(o);
    else m.denseResident(o, Clock::now());
}

pvk::pv_render_params FrameRenderer::Impl::denseResident(const RenderOptions& o, Clock::time_point t0) {
    if (!fields) {
        fields = scene.fields();
        log("fields: " + formatted("%.3f s", since(t0)));
        logContext(fields->contextHigh, fields->contextMax);
    }
    const pvk::pv_render_params p = makeRenderParams(o, *fields);
    // A mask dilated further than the tubes need gives the same image (Newton accepts only roots within the
    // radius of their seed), so it is recomputed only for a wider radius.
    const double r = tubeRadius(o, fields->v.lattice);
    // The mask holds only cells that pass the strength criterion, so another criterion recomputes it too.
    if (!mask || r > maskRadius || p.newton.min_rate != maskRate) {
        const auto t = Clock::now();
        dense.reset();
        mask = std::make_unique<PvMask>(computeMask(*fields, r, p.newton.min_rate));
        dense = std::make_unique<DenseSource>(*fields, mask.get());
        maskRadius = r;
        maskRate = p.newton.min_rate;
        log("mask: " + formatted("%.3f s", since(t)) + ", active fraction " + formatted("%.4f", mask->activeFraction) +
            " (before dilation " + formatted("%.4f", mask->rawFraction) + "); " + std::to_string(mask->solidCells) +
            " cells with no fluid, " + std::to_string(mask->droppedCells) + " of weak lines dropped");
    }
    return p;
}

Image FrameRenderer::Impl::renderDense(const RenderOptions& o, FrameStats& st, Clock::time_point t0, const PixelSubset& sub) {
    const pvk::pv_render_params p = denseResident(o, t0);
    lastParams = p;
    st.activeFraction = mask->activeFraction;
    st.rawFraction = mask->rawFraction;
    st.prepareSeconds = since(t0);
    return renderCpu(*dense, dense->grid(), p, &st.work, opt.progress, sub);
}

// The container a frame renders: the scene's, or the dense input converted for the device at a radius at least
// the frame's (a wider radius converts again).
const PvbFile& FrameRenderer::Impl::containerFor(const RenderOptions& o) {
    if (scene.container) return *scene.container;
    const double r = tubeRadius(o, scene.lattice);
    const double strength = minStrengthOf(o, DataScales{});
    if (!file || r > fileRadius || strength != fileStrength) {
        const auto t = Clock::now();
        dropResident();
        file.reset();
        file = scene.convert(r, strength);
        fileRadius = r;
        fileStrength = strength;
        log("converted for the device in " + formatted("%.3f s", since(t)));
    }
    return *file;
}

// Bricks are paged only when the container's bricks do not fit the budget beside the frame's other buffers; a
// frame whose plan differs from the resident one (another image size) starts over.
void FrameRenderer::Impl::replan(const pvk::pv_render_params& p) {
    const std::uint64_t budget =
        opt.vramBudgetMiB > 0 ? std::uint64_t(opt.vramBudgetMiB * double(1 << 20)) : device->defaultBudget();
    const std::uint64_t overhead = frameOverheadBytes(file->leafCount(), file->header().maskSize, p.width, p.height);
    const PoolPlan next = planPool(budget, overhead, file->leafCount(), minPoolSlots(sampleReach(p, file->info().lattice), file->info().lattice));
    if (planned && next.inCore == plan.inCore && next.slots == plan.slots) return;
    dropResident();
    plan = next;
    planned = true;
    log("memory: budget " + formatted("%.1f MiB", double(budget) / (1 << 20)) + ", " +
        (plan.inCore ? "every brick resident (" + std::to_string(file->leafCount()) + ")"
                     : "paging " + std::to_string(file->leafCount()) + " bricks through " + std::to_string(plan.slots) +
                           " pool slots"));
}

Image FrameRenderer::Impl::renderContainer(const RenderOptions& o, FrameStats& st, Clock::time_point t0,
                                           const PixelSubset& sub) {
    const PvbFile& c = containerFor(o);
    const PvbInfo& info = c.info();
    if (!contextLogged) logContext(info.contextHigh, info.contextMax);
    RenderOptions oo = o;
    if (oo.radius <= 0) oo.radius = info.radius;
    if (oo.radius > info.radius * (1 + 1e-9))
        throw Error("a tube radius of " + formatted("%g", oo.radius) + " exceeds the " + formatted("%g", info.radius) +
                    " the container's mask was dilated by, so tubes would be cut where the mask ends; convert again with "
                    "--radius " + formatted("%g", oo.radius));
    // A container converted here for the device holds the frame's own criterion (see containerFor); a user's
    // container holds only the lines its recorded criterion kept.
    DataScales scales = dataScales(info);
    if (!scene.container) scales.maskStrength = -1;
    else if (opt.note && !strengthNote(oo.minStrength, info.minStrength).empty())
        opt.note(strengthNote(oo.minStrength, info.minStrength));
    pvk::pv_render_params p = makeRenderParams(oo, info.lattice, scales);
    lastParams = p;
    // The container's halo holds what a descent within its recorded wander bound reads; never reach further.
    p.newton.max_wander = std::min(p.newton.max_wander, float(descentWander(info.wander, info.lattice, oo.cubic)));
    replan(p);
    st.plan = plan;
    const Dims& n = info.lattice.dims;
    st.activeFraction = double(c.header().activeVoxels) /
                        (double(std::max(n[0] - 1, 1)) * double(std::max(n[1] - 1, 1)) * double(std::max(n[2] - 1, 1)));
    const pvk::pv_grid g = toKernelGrid(info.lattice);
    if (plan.inCore) {
        st.paging = inCoreStats(c, plan, device->loadAll(c));
        st.prepareSeconds = since(t0);
        return device->render(g, p, &st.work, sub);
    }
    if (!pager) pager = std::make_unique<BrickPager>(c, plan.slots, std::uint64_t(opt.hostCacheMiB * double(1 << 20)));
    device->preparePaged(c, plan.slots);
    pager->beginFrame();
    st.prepareSeconds = since(t0);
    Image img = device->renderPaged(g, p, *pager, &st.work, sub);
    st.paging = pager->stats();
    return img;
}

}  // namespace pv
