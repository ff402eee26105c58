// The refinement schedule, its accumulating image, and the nearest-filled preview of a partly rendered frame.
#include "render/progressive.h"

#include <cstring>

#include "core/error.h"

namespace pv {

std::vector<PixelSubset> refinementPasses(int coarsest) {
    if (coarsest < 1 || coarsest > 16 || (coarsest & (coarsest - 1)) != 0)
        throw Error("the coarsest refinement stride must be 1, 2, 4, 8 or 16, not " + std::to_string(coarsest));
    std::vector<PixelSubset> passes{{coarsest, 0, 0}};
    for (int s = coarsest; s > 1; s /= 2) {
        const int h = s / 2;
        passes.push_back({s, h, h});
        passes.push_back({s, h, 0});
        passes.push_back({s, 0, h});
    }
    return passes;
}

ProgressiveFrame::ProgressiveFrame(int coarsest) : passes_(refinementPasses(coarsest)) {}

FrameStats ProgressiveFrame::step(FrameRenderer& r, const RenderOptions& o) {
    if (!started_ || o != frame_) {
        frame_ = o;
        next_ = 0;
        started_ = true;
        work_ = RenderStats{};
        done_.assign(std::size_t(o.width) * std::size_t(o.height), 0);
        schedule_ = passes_;
    }
    if (next_ == schedule_.size()) return FrameStats{};
    const PixelSubset sub = schedule_[next_];
    FrameStats st = r.renderInto(frame_, sub, image_);
    // A paged frame reads its bricks again in every pass, each pass's rays reaching about all of them: after the
    // coarse pass, the rest of the frame is one pass over the whole frame, which reads each brick once in its bands
    // (starting among those the coarse pass read last). Its rays include the coarse pass's again, 1/stride² of them,
    // with the same bytes.
    if (next_ == 0 && st.paging.paged && schedule_.size() > 2) schedule_.assign({passes_.front(), PixelSubset{1, 0, 0}});
    for (int y = sub.y; y < o.height; y += sub.stride)
        for (int x = sub.x; x < o.width; x += sub.stride) done_[std::size_t(y) * std::size_t(o.width) + std::size_t(x)] = 1;
    ++next_;
    renderer_ = &r;
    if (converged()) r.annotate(frame_, image_.rgba, image_.depth);
    work_.samples += st.work.samples;
    work_.seeds += st.work.seeds;
    work_.hits += st.work.hits;
    work_.seconds += st.work.seconds;
    return st;
}

const std::vector<std::uint8_t>& ProgressiveFrame::preview() {
    const int w = image_.width, h = image_.height;
    // Before this frame's first pass (it failed, say) there is nothing of it to fill from.
    if (converged() || next_ == 0) return image_.rgba;
    preview_.resize(image_.rgba.size());
    previewDepth_.resize(image_.depth.size());
    const int coarsest = passes_.front().stride;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            // The finest block size b whose top-left corner around (x, y) is rendered; the coarsest always is.
            std::size_t from = 0;
            for (int b = 1; b <= coarsest; b *= 2) {
                from = std::size_t(y & ~(b - 1)) * std::size_t(w) + std::size_t(x & ~(b - 1));
                if (done_[from]) break;
            }
            std::memcpy(&preview_[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4], &image_.rgba[from * 4], 4);
            previewDepth_[std::size_t(y) * std::size_t(w) + std::size_t(x)] = image_.depth[from];
        }
    // The annotations go over the coarse frame as they will over the converged one.
    if (renderer_) renderer_->annotate(frame_, preview_, previewDepth_);
    return preview_;
}

}  // namespace pv
