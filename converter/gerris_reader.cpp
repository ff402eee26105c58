// Gerris OutputLocation input: a 2D step is a frame (u, v), a 2D file of several steps their space-time stack, and
// a 3D step (gerris3D) a volume (u, v, w).
#include <memory>

#include "converter/gerris_location.h"
#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "core/error.h"

namespace pv {

namespace {

using text::numberText;

// One step of a parsed file, served from memory: a 2D frame of 2 components or a 3D volume of 3.
class GerrisStepReader : public VolumeReader {
public:
    GerrisStepReader(const std::string& path, std::shared_ptr<const GerrisLocation> data, std::size_t step)
        : data_(std::move(data)), step_(step) {
        path_ = path;
        lattice_ = data_->lattice;
        components_ = data_->components;
        time_ = data_->times[step];
        description_ = "Gerris OutputLocation (" + data_->header + "), " + std::to_string(data_->times.size()) +
                       (data_->times.size() == 1 ? " step" : " steps") + ", " + std::to_string(data_->filled) +
                       " points inside the solid, left out as no fluid";
    }
    void readSlices(int k0, int k1, float* out) override {
        checkSliceRange(k0, k1);
        const std::size_t plane = std::size_t(lattice_.dims[0]) * std::size_t(lattice_.dims[1]) * std::size_t(components_);
        const std::size_t first = step_ * lattice_.nodeCount() * std::size_t(components_) + std::size_t(k0) * plane;
        std::copy_n(data_->values.begin() + std::ptrdiff_t(first), std::size_t(k1 - k0) * plane, out);
    }
    bool hasSolids() const override { return data_->filled > 0; }
    void readFluid(int k0, int k1, std::uint8_t* out) override {
        checkSliceRange(k0, k1);
        const std::size_t plane = std::size_t(lattice_.dims[0]) * std::size_t(lattice_.dims[1]);
        std::copy_n(data_->fluid.begin() + std::ptrdiff_t(std::size_t(k0) * plane), std::size_t(k1 - k0) * plane, out);
    }

private:
    std::shared_ptr<const GerrisLocation> data_;
    std::size_t step_;
};

}  // namespace

std::unique_ptr<VolumeReader> openGerrisVolume(const std::string& path, const ReaderOptions& opts, Shape shape) {
    auto data = std::make_shared<const GerrisLocation>(readGerrisLocation(path, opts));
    const std::size_t steps = data->times.size();
    if (data->components == 3) {
        // 3D points: a volume in space, one step of it; time cannot be stacked onto a fourth axis.
        if (shape == Shape::Frame)
            throw Error("'" + path + "' holds 3D points (gerris3D); a frame of a --time-series must hold 2D points");
        if (steps != 1)
            throw Error("'" + path + "' holds " + std::to_string(steps) + " time steps of 3D points; a volume is one "
                        "step: write one OutputLocation file per step (a %g in its name) and convert the step you want");
        checkLattice(path, data->lattice, 3, Shape::Volume);
        return std::make_unique<GerrisStepReader>(path, data, 0);
    }
    checkLattice(path, data->lattice, 2, Shape::Frame);
    if (shape == Shape::Frame) {
        if (steps != 1)
            throw Error("'" + path + "' holds " + std::to_string(steps) + " time steps; a frame of a --time-series "
                        "must hold one (or convert the file alone: its steps become the time axis)");
        return std::make_unique<GerrisStepReader>(path, data, 0);
    }
    if (steps < 2)
        throw Error("'" + path + "' holds a single time step (t = " + numberText(data->times[0]) +
                    "); a space-time field needs several: sample more steps or stack files with --time-series");
    // The time axis is the file's own: its mean step, which the stacking checks every step against.
    ReaderOptions o = opts;
    o.dt = (data->times.back() - data->times.front()) / double(steps - 1);
    std::vector<std::string> names;
    for (double t : data->times) names.push_back(path + " at t = " + numberText(t));
    return openFrameStack(names, [path, data](std::size_t k) { return std::make_unique<GerrisStepReader>(path, data, k); }, o);
}

}  // namespace pv
