// Gerris OutputLocation input: one step is a 2D frame (u, v); a file of several steps is their space-time stack.
#include <memory>

#include "converter/gerris_location.h"
#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "core/error.h"

namespace pv {

namespace {

using text::numberText;

// One step of a parsed file, served from memory as a 2D frame of 2 components.
class GerrisFrameReader : public VolumeReader {
public:
    GerrisFrameReader(const std::string& path, std::shared_ptr<const GerrisLocation> data, std::size_t step)
        : data_(std::move(data)), step_(step) {
        path_ = path;
        lattice_ = data_->lattice;
        components_ = 2;
        time_ = data_->times[step];
        description_ = "Gerris OutputLocation (" + data_->header + "), " + std::to_string(data_->times.size()) +
                       (data_->times.size() == 1 ? " step" : " steps") + ", " + std::to_string(data_->filled) +
                       " points inside the solid filled with zero velocity";
    }
    void readSlices(int k0, int k1, float* out) override {
        checkSliceRange(k0, k1);
        if (k0 == k1) return;
        const std::size_t n = lattice_.nodeCount() * 2;
        std::copy_n(data_->uv.begin() + std::ptrdiff_t(step_ * n), n, out);
    }

private:
    std::shared_ptr<const GerrisLocation> data_;
    std::size_t step_;
};

}  // namespace

std::unique_ptr<VolumeReader> openGerrisVolume(const std::string& path, const ReaderOptions& opts, Shape shape) {
    auto data = std::make_shared<const GerrisLocation>(readGerrisLocation(path, opts));
    checkLattice(path, data->lattice, 2, Shape::Frame);
    const std::size_t steps = data->times.size();
    if (shape == Shape::Frame) {
        if (steps != 1)
            throw Error("'" + path + "' holds " + std::to_string(steps) + " time steps; a frame of a --time-series "
                        "must hold one (or convert the file alone: its steps become the time axis)");
        return std::make_unique<GerrisFrameReader>(path, data, 0);
    }
    if (steps < 2)
        throw Error("'" + path + "' holds a single time step (t = " + numberText(data->times[0]) +
                    "); a space-time field needs several: sample more steps or stack files with --time-series");
    // The time axis is the file's own: its mean step, which the stacking checks every step against.
    ReaderOptions o = opts;
    o.dt = (data->times.back() - data->times.front()) / double(steps - 1);
    std::vector<std::string> names;
    for (double t : data->times) names.push_back(path + " at t = " + numberText(t));
    return openFrameStack(names, [path, data](std::size_t k) { return std::make_unique<GerrisFrameReader>(path, data, k); }, o);
}

}  // namespace pv
