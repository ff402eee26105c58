// Tiles the image over TBB workers; each pixel is one call of the kernel's pv_trace.
#include "render/cpu_renderer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>


#include "core/cancel.h"
#include "core/clock.h"
#include "core/progress.h"

namespace pv {


Image renderCpu(const pvk::FieldSource& src, const pvk::pv_grid& grid, const pvk::pv_render_params& p,
                RenderStats* stats, bool progress, const PixelSubset& sub) {
    auto start = Clock::now();
    checkSubset(sub);
    const int w = sub.width(p.width), h = sub.height(p.height);
    Image img(w, h);
    tbb::combinable<RenderStats> partial;
    Progress bar("render", std::size_t(h), progress);
    tbb::parallel_for(tbb::blocked_range2d<int>(0, h, 8, 0, w, 32), [&](const tbb::blocked_range2d<int>& r) {
        pvk::pv_ray_stats rs;
        rs.samples = rs.seeds = rs.hits = 0;
        for (int y = r.rows().begin(); y != r.rows().end(); ++y) {
            // Per row, not per body: the auto partitioner hands a thread blocks of many tiles at once (seconds of
            // work at 2048^2 without skipping), and Ctrl-C must not wait for one to end.
            checkCancelled();
            for (int x = r.cols().begin(); x != r.cols().end(); ++x) {
                const pvk::vec3 d = pvk::pv_camera_ray(p, sub.x + x * sub.stride, sub.y + y * sub.stride);
                pvk::pv_pixel px = pvk::pv_trace(&src, grid, p, p.cam_pos, d, rs);
                img.set(std::size_t(y) * w + x, px.rgba, px.cls, px.depth);
            }
        }
        RenderStats& acc = partial.local();
        acc.samples += std::uint64_t(rs.samples);
        acc.seeds += std::uint64_t(rs.seeds);
        acc.hits += std::uint64_t(rs.hits);
        // A tile covers all its rows only for its column span; count row-fractions so the bar reaches 100%.
        if (r.cols().begin() == 0) bar.add(std::size_t(r.rows().size()));
    });
    if (stats) {
        *stats = RenderStats{};
        partial.combine_each([&](const RenderStats& s) {
            stats->samples += s.samples;
            stats->seeds += s.seeds;
            stats->hits += s.hits;
        });
        stats->seconds = since(start);
    }
    return img;
}

}  // namespace pv
