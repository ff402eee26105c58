// The out-of-core pass loop: the pager plans each pass's loads from the requests its predecessor recorded.
#include "render/paged_frame.h"

#include <algorithm>
#include <cstdio>

#include "core/cancel.h"
#include "core/clock.h"
#include "core/progress.h"

namespace pv {

Image renderPagedFrame(PagedPasses& passes, BrickPager& pager, int width, int height, int rowsPerBand, RenderStats* stats,
                       Progress* progress, const std::function<void(const std::string&)>& log) {
    const auto start = Clock::now();
    PagingStats& ps = pager.stats();
    ps.paged = true;
    RenderStats total;
    Image img(width, height);
    std::vector<std::uint32_t> keys, usage;
    const int bands = (height + rowsPerBand - 1) / rowsPerBand;
    const bool upward = pager.nextBandsUpward();
    for (int b = 0; b < bands; ++b) {
        const int y0 = (upward ? bands - 1 - b : b) * rowsPerBand;
        const int rows = std::min(rowsPerBand, height - y0);
        for (bool resume = false;; resume = true) {
            checkCancelled();
            const std::uint32_t pass = pager.nextPass();
            const auto t = Clock::now();
            const PassResult r = passes.runPass(y0, rows, pass, resume, img);
            const double seconds = since(t);
            ps.dispatchSeconds += seconds;
            ++ps.passes;
            ps.rayRuns += r.ran;
            total.samples += r.work.samples;
            total.seeds += r.work.seeds;
            total.hits += r.work.hits;
            if (progress) progress->add(std::size_t(r.ran - r.waiting));
            if (log) {
                char line[160];
                std::snprintf(line, sizeof line, "pass %d (rows %d-%d): %llu rays in %.3f s, %llu left waiting", ps.passes,
                              y0, y0 + rows - 1, static_cast<unsigned long long>(r.ran), seconds,
                              static_cast<unsigned long long>(r.waiting));
                log(line);
            }
            if (r.waiting == 0) break;
            passes.readRequests(keys, usage);
            passes.load(pager.planPass(keys, usage, pass, r.waiting), pager);
        }
        passes.endBand(y0, rows, img);
    }
    total.seconds = since(start);
    if (stats) *stats = total;
    if (log)
        log("out-of-core frame: " + std::to_string(ps.passes) + " passes, " + std::to_string(ps.loaded) + " bricks loaded (" +
            std::to_string(ps.distinct) + " distinct)");
    return img;
}

}  // namespace pv
