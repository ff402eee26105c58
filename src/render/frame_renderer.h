// The frame API every front end renders through: built once from a scene and options, then asked for frames.
#pragma once
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/grid.h"
#include "core/time_axis.h"
#include "render/brick_pager.h"
#include "render/image.h"
#include "render/memory_budget.h"
#include "render/pixel_subset.h"
#include "render/render_options.h"
#include "render/vulkan_renderer.h"

namespace pv {

class PvbFile;
struct FieldSet;

// What a renderer draws: an opened container, or dense fields.
struct Scene {
    Lattice lattice;  // known before any data is loaded (a reader's header, or the container's)
    std::shared_ptr<const PvbFile> container;
    // Dense inputs: the CPU backend renders the fields themselves, loaded once on demand.
    std::function<std::shared_ptr<const FieldSet>()> fields;
    // Dense inputs on Vulkan: the device renders bricks, so the input becomes a container whose mask is dilated by
    // `radius` and holds the lines of strength criterion `minStrength` (its hysteresis needs the whole field, so
    // another criterion converts again). Conversion is the converter's job, a layer this library does not link; the
    // front end that opened the input hands it in (src/input does). Null keeps dense inputs on the CPU backend.
    std::function<std::shared_ptr<const PvbFile>(double radius, double minStrength)> convert;
    // A time series: its stored times, and the scene of step k (a container, or fields) opened when a frame asks
    // for that step's time. Only one step is resident at a time, so a series' memory is one step's.
    TimeAxis times;
    std::function<Scene(std::size_t k)> step;
};

struct RendererOptions {
    std::string backend = "auto";  // vulkan, cpu, or auto: a Vulkan GPU when one opens, else the CPU backend
    std::string device;            // Vulkan device index or name substring
    double vramBudgetMiB = 0;      // memory for bricks, topology and frame buffers; 0 = the backend's default
    double hostCacheMiB = 256;     // decoded bricks kept on the host while paging
    bool progress = false;         // progress lines (decoding, rendering) on a terminal
    std::function<void(const std::string&)> log;   // verbose lines; null = silent
    std::function<void(const std::string&)> note;  // what a user should hear (the backend auto fell back); null = silent
    VulkanOptions vulkan;          // validation, band size and the tests' forced paths; device and log come from above
};

// What a frame did, for -v, --stats-json, benchmarks and the viewer's overlay.
struct FrameStats {
    std::string backend;          // "cpu" or "vulkan"
    std::string device, driver;   // what rendered it
    int threads = 0;              // CPU worker threads
    RenderStats work;             // ray-casting counters and seconds
    PoolPlan plan;                // the memory plan the frame ran under
    PagingStats paging;           // this frame's paging (an in-core frame counts what its data loaded, once)
    double prepareSeconds = 0;    // making data resident before the rays ran: 0 when the last frame left it so
    double activeFraction = 0;    // cells the mask lets seed Newton
    double rawFraction = 0;       // the same before the dilation by the radius (dense input; 0 for containers)
};

struct Frame {
    Image image;
    FrameStats stats;
};

class FrameRenderer {
public:
    // Chooses the backend and opens the device; loads nothing yet. Throws pv::Error on bad options.
    FrameRenderer(Scene scene, RendererOptions options);
    ~FrameRenderer();
    FrameRenderer(const FrameRenderer&) = delete;
    FrameRenderer& operator=(const FrameRenderer&) = delete;

    // Renders one frame. Safe to call from several threads at once: frames are rendered one at a time (a lock
    // around each frame), each exactly as if it were the only one. What the previous frame made resident (fields, mask, decoded or uploaded bricks, the
    // pager's pool) stays so unless this frame needs more: a wider radius on dense input recomputes the mask
    // (and the device's container), a new image size that changes the memory plan re-plans the pool. A series
    // renders the step stored nearest to frame.time (the first without one); another step replaces what is
    // resident. A time asked of a scene without a time axis is refused. The frame's annotations (--outline,
    // --legend, --axes) are drawn over the finished image (render/annotate.h).
    Frame render(const RenderOptions& frame);
    // Draws frame's annotations over pixels of the last frame rendered or rendered into (rgba and the tubes' depths,
    // as Image holds them): what render() adds, for images assembled from renderInto's passes.
    void annotate(const RenderOptions& frame, std::vector<std::uint8_t>& rgba, const std::vector<float>& depth) const;

    // Progressive refinement (render/progressive.h): renders only the pixels of `subset` into `into`, a frame-sized
    // image (made so, and cleared, when it is not), and leaves its other pixels as they are. Each rendered pixel
    // gets the bytes render() gives it, so the passes of a subset schedule add up to render()'s frame exactly.
    FrameStats renderInto(const RenderOptions& frame, const PixelSubset& subset, Image& into);

    // Makes resident what frame `o` needs before its rays run (its step's fields and the mask dilated for it, or
    // dense input converted for the device), rendering nothing: a renderer made on a worker thread to replace
    // another (the viewer's new observer radius) then shows its first frame without that wait. The cancel scope
    // of the calling thread (core/cancel.h) stops it between passes.
    void prepare(const RenderOptions& o);

    // A series: starts reading the bricks of the step stored nearest to `time` on a worker thread, at most the host
    // cache's size of them, those where this step's frame needed its own first; a later frame of that step then finds
    // them decoded. Another prefetch, or a frame of another step, drops what was read ahead. Nothing for a single
    // field, the step shown, or dense input.
    void prefetch(double time);
    // Bricks read ahead and not yet used (tests, the viewer's overlay).
    std::size_t prefetchedBricks() const;

    const Lattice& lattice() const;
    // The series' stored times (null for a single field) and the step the last frame rendered.
    const TimeAxis* times() const;
    std::size_t step() const;
    // The widest tube radius a frame may ask for: a container's mask dilation; unbounded for dense input.
    double maxRadius() const;
    // The radius a frame with radius 0 gets: a container's own, else one voxel.
    double defaultRadius() const;
    const std::string& backend() const;  // "cpu" or "vulkan"
    std::string deviceName() const;
    std::string driverName() const;
    // Bytes copied to the device so far (0 on the CPU): a second frame over resident data adds none.
    std::uint64_t deviceBytesUploaded() const;
    // Vulkan validation messages so far (tests; empty without validation or on the CPU).
    std::vector<std::string> validationMessages() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace pv
