// 2D time series: frames (u, v) stacked into the 3D space-time field (u, v, 1), frame k as z-slice k.
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "core/error.h"

namespace pv {

namespace {

using text::dimsText;
using text::numberText;

std::string latticeText(const Lattice& l) {
    auto v = [](const Vec3d& x) { return "(" + numberText(x[0]) + ", " + numberText(x[1]) + ", " + numberText(x[2]) + ")"; };
    return "dims " + dimsText(l.dims) + ", origin " + v(l.origin) + ", spacing " + v(l.spacing);
}

class TimeSeriesReader : public VolumeReader {
public:
    TimeSeriesReader(const std::vector<std::string>& frames, FrameOpener open, const ReaderOptions& opts);
    void readSlices(int k0, int k1, float* out) override;
    bool hasSolids() const override { return solids_; }
    void readFluid(int k0, int k1, std::uint8_t* out) override;

private:
    // Opens frame k and checks it still matches frame 0 (files can change between open and read).
    std::unique_ptr<VolumeReader> openFrame(std::size_t k) const;

    std::vector<std::string> frames_;
    FrameOpener open_;
    ReaderOptions opts_;
    Lattice frameLattice_;
    int frameComponents_ = 0;
    bool solids_ = false;  // frame 0 knows nodes that are no fluid (a Gerris solid): the frames' marks are stacked
    std::vector<float> scratch_;
    // The fluid marks of the slices readSlices read last, taken from the frames it opened anyway (a Gerris frame
    // is parsed whole on every open).
    std::vector<std::uint8_t> fluid_;
    int fluidK0_ = -1, fluidK1_ = -1;
};

TimeSeriesReader::TimeSeriesReader(const std::vector<std::string>& frames, FrameOpener open, const ReaderOptions& opts)
    : frames_(frames), open_(std::move(open)), opts_(opts) {
    if (frames.size() < 2)
        throw Error("a 2D time series needs at least 2 frames, got " + std::to_string(frames.size()));
    if (frames.size() > std::size_t(1) << 30) throw Error("a 2D time series of " + std::to_string(frames.size()) + " frames is too long");
    if (!(std::isfinite(opts.dt) && opts.dt > 0))
        throw Error("time series: dt is " + numberText(opts.dt) + "; it must be positive and finite");
    path_ = frames[0];
    auto first = open_(0);
    frameLattice_ = first->lattice();
    frameComponents_ = first->components();
    if (frameComponents_ != 2 && frameComponents_ != 3)
        throw Error("frame '" + frames[0] + "' has " + std::to_string(frameComponents_) +
                    " components per node; a 2D frame needs 2 (u, v) or 3 (u, v, ignored)");
    const std::string kind = first->description();
    const double t0 = first->time();
    solids_ = first->hasSolids();
    first.reset();
    double tPrev = t0;
    for (std::size_t k = 1; k < frames.size(); ++k) {  // validates every frame up front
        const double t = openFrame(k)->time();
        if (std::isnan(t0) != std::isnan(t))
            throw Error("frame '" + frames[k] + (std::isnan(t) ? "' records no time but frame '" : "' records a time but frame '") +
                        frames[0] + (std::isnan(t) ? "' does" : "' does not"));
        // Frames that know their time must agree with dt, or a and b would be scaled wrongly without a word.
        if (!std::isnan(t) && !(std::abs(t - tPrev - opts.dt) <= 1e-3 * opts.dt))
            throw Error("frame '" + frames[k] + "' is at t = " + numberText(t) + ", " + numberText(t - tPrev) +
                        " after the frame before it, but the time step (--dt) is " + numberText(opts.dt));
        tPrev = t;
    }

    lattice_.dims = {frameLattice_.dims[0], frameLattice_.dims[1], int(frames.size())};
    lattice_.origin = frameLattice_.origin;
    if (!std::isnan(t0)) lattice_.origin[2] = t0;
    lattice_.spacing = {frameLattice_.spacing[0], frameLattice_.spacing[1], opts.dt};
    components_ = 3;
    checkLattice(frames[0], lattice_, 3, Shape::Volume);
    description_ = "2D time series of " + std::to_string(frames.size()) + " frames (" + kind + ")";
}

std::unique_ptr<VolumeReader> TimeSeriesReader::openFrame(std::size_t k) const {
    auto r = open_(k);
    if (!r->lattice().sameAs(frameLattice_))
        throw Error("frame '" + frames_[k] + "' has " + latticeText(r->lattice()) + " but frame '" + frames_[0] +
                    "' has " + latticeText(frameLattice_));
    if (r->components() != frameComponents_)
        throw Error("frame '" + frames_[k] + "' has " + std::to_string(r->components()) + " components but frame '" +
                    frames_[0] + "' has " + std::to_string(frameComponents_));
    return r;
}

void TimeSeriesReader::readSlices(int k0, int k1, float* out) {
    checkSliceRange(k0, k1);
    const std::size_t nodes = std::size_t(frameLattice_.dims[0]) * std::size_t(frameLattice_.dims[1]);
    const std::size_t c = std::size_t(frameComponents_);
    scratch_.resize(nodes * c);
    if (solids_) fluid_.resize(nodes * std::size_t(k1 - k0));
    fluidK0_ = solids_ ? k0 : -1;
    fluidK1_ = solids_ ? k1 : -1;
    for (int k = k0; k < k1; ++k) {
        auto frame = openFrame(std::size_t(k));
        frame->readSlices(0, 1, scratch_.data());
        if (solids_) frame->readFluid(0, 1, fluid_.data() + std::size_t(k - k0) * nodes);
        float* dst = out + std::size_t(k - k0) * nodes * 3;
        for (std::size_t i = 0; i < nodes; ++i) {
            dst[3 * i] = scratch_[c * i];
            dst[3 * i + 1] = scratch_[c * i + 1];
            dst[3 * i + 2] = 1.f;  // time advances at unit speed: v = (u, v, 1)
        }
    }
}

void TimeSeriesReader::readFluid(int k0, int k1, std::uint8_t* out) {
    checkSliceRange(k0, k1);
    const std::size_t nodes = std::size_t(frameLattice_.dims[0]) * std::size_t(frameLattice_.dims[1]);
    if (k0 == fluidK0_ && k1 == fluidK1_) {
        std::copy(fluid_.begin(), fluid_.end(), out);
        return;
    }
    for (int k = k0; k < k1; ++k) openFrame(std::size_t(k))->readFluid(0, 1, out + std::size_t(k - k0) * nodes);
}

}  // namespace

std::unique_ptr<VolumeReader> openTimeSeries(const std::vector<std::string>& framePaths, const ReaderOptions& opts) {
    return openFrameStack(framePaths, [framePaths, opts](std::size_t k) {
        return openAnyVolume(framePaths[k], opts, Shape::Frame);
    }, opts);
}

std::unique_ptr<VolumeReader> openFrameStack(const std::vector<std::string>& names, FrameOpener open,
                                             const ReaderOptions& opts) {
    return std::make_unique<TimeSeriesReader>(names, std::move(open), opts);
}

}  // namespace pv
