// Progressive refinement over the frame API: a coarse interleaved subset of a frame's pixels at once, the rest
// in later passes, until the image is the frame render() gives, byte for byte.
#pragma once
#include <cstdint>
#include <vector>

#include "render/frame_renderer.h"
#include "render/pixel_subset.h"

namespace pv {

// The passes that refine a frame from every `coarsest`-th pixel in x and y (a power of two, 1 to 16) to all of
// them, in Adam7's order: the coarsest lattice, then per level the three subsets that halve its spacing, the
// diagonal one first. Together they hold every pixel once. coarsest = 1 is one pass: the whole frame.
std::vector<PixelSubset> refinementPasses(int coarsest);

class ProgressiveFrame {
public:
    explicit ProgressiveFrame(int coarsest = 4);

    // Renders the next pass of frame `o` into the accumulating image. A frame that differs from the one being
    // refined (camera, size, any parameter) starts over with the coarsest pass. When that pass was paged out of core,
    // the rest of the frame is one more pass (see passes()). Returns what the pass did.
    FrameStats step(FrameRenderer& r, const RenderOptions& o);
    // Forgets the frame: the next step starts over (after the data's own state changed, say).
    void restart() { next_ = 0; started_ = false; }

    bool converged() const { return started_ && next_ == schedule_.size(); }
    int passesDone() const { return int(next_); }
    // This frame's passes: refinementPasses(coarsest), or for a paged frame the coarse pass and the whole frame.
    int passes() const { return int(started_ ? schedule_.size() : passes_.size()); }
    // The stride of the pass that ran last (0 before any).
    int lastStride() const { return next_ ? schedule_[next_ - 1].stride : 0; }
    // The stride of the pass the next step runs (the coarsest once a frame changes; 0 when converged).
    int nextStride() const {
        if (!started_) return passes_.front().stride;
        return next_ < schedule_.size() ? schedule_[next_].stride : 0;
    }
    // Work counters and ray-casting seconds summed over this frame's passes so far.
    const RenderStats& work() const { return work_; }

    // The accumulating image: exact at the pixels rendered so far; once converged, the frame itself, annotations
    // included (FrameRenderer::render's image).
    const Image& image() const { return image_; }
    // What to show now (RGBA, row 0 on top): every pixel not rendered yet takes the colour of the top-left pixel
    // of the finest lattice block around it that is (the coarsest pass rendered every block's corner).
    const std::vector<std::uint8_t>& preview();

private:
    std::vector<PixelSubset> passes_;
    std::vector<PixelSubset> schedule_;  // this frame's
    std::size_t next_ = 0;
    bool started_ = false;
    RenderOptions frame_;
    const FrameRenderer* renderer_ = nullptr;  // the last step's: it draws the annotations
    Image image_;
    std::vector<float> previewDepth_;
    std::vector<std::uint8_t> done_;  // per pixel: rendered in this frame
    std::vector<std::uint8_t> preview_;
    RenderStats work_;
};

}  // namespace pv
