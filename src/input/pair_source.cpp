// The transformed pairs: the whole field read once, the observer's or Liutex's fields computed on the first read,
// and two readers over them that the derivation, the converter and the scenes take as v and a w file.
#include "input/pair_source.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "core/error.h"
#include "core/generators.h"
#include "core/liutex.h"
#include "core/observer.h"

namespace pv {

namespace {

// Two fields made together on first use, by whichever reader reads first.
struct LazyPair {
    std::function<ObservedFlow()> make;
    std::once_flag once;
    ObservedFlow fields{Grid(), Grid()};
    const Grid& get(int which) {
        std::call_once(once, [&] {
            fields = make();
            make = nullptr;  // what it captured (readers' factories) is no longer needed
        });
        return which == 0 ? fields.v : fields.w;
    }
};

class PairReader : public VolumeReader {
public:
    PairReader(std::shared_ptr<LazyPair> pair, int which, const Lattice& L, std::string description, bool marks)
        : pair_(std::move(pair)), which_(which), marks_(marks) {
        lattice_ = L;
        components_ = 3;
        description_ = std::move(description);
    }
    // Nodes the pair marks NaN (Liutex where R = 0) are handed on as nodes that are no fluid, with 0 for their
    // values, so readMarked marks them as a solid's and NaN refuses nothing.
    void readSlices(int k0, int k1, float* out) override {
        checkSliceRange(k0, k1);
        const Grid& g = pair_->get(which_);
        const std::size_t plane = std::size_t(lattice_.dims[0]) * std::size_t(lattice_.dims[1]) * 3;
        const float* from = g.data.data() + plane * std::size_t(k0);
        for (std::size_t q = 0; q < plane * std::size_t(k1 - k0); ++q) out[q] = std::isfinite(from[q]) ? from[q] : 0.f;
    }
    bool hasSolids() const override { return marks_; }
    void readFluid(int k0, int k1, std::uint8_t* out) override {
        checkSliceRange(k0, k1);
        const Grid& g = pair_->get(which_);
        const std::size_t nodes = std::size_t(lattice_.dims[0]) * std::size_t(lattice_.dims[1]) * std::size_t(k1 - k0);
        const float* from = g.data.data() + 3 * std::size_t(lattice_.dims[0]) * std::size_t(lattice_.dims[1]) * std::size_t(k0);
        for (std::size_t q = 0; q < nodes; ++q) out[q] = std::isfinite(from[3 * q]) ? 1 : 0;
    }

private:
    std::shared_ptr<LazyPair> pair_;
    int which_;
    bool marks_;  // the pair marks nodes that are no fluid (Liutex)
};

// The whole of a reader's 3-component field; refuses what the transforms cannot take (NaN, nodes that are no fluid).
Grid readWhole(VolumeReader& r, const std::string& what, const std::string& transform) {
    if (r.components() != 3)
        throw Error(what + " holds " + std::to_string(r.components()) + " components per node; a velocity field needs 3");
    checkDims(r.lattice().dims, 3);
    if (r.hasSolids()) throw Error(transform + " needs the flow at every node; " + what + " has nodes that are no fluid");
    Grid g(r.lattice(), 3);
    if (readMarked(r, 0, r.lattice().dims[2], g.data.data(), NanPolicy::Refuse).nonFinite)
        throw Error(what + " contains NaN/Inf values; " + transform + " needs the flow at every node");
    return g;
}

PairSource lazySource(std::function<ObservedFlow()> make, const Lattice& L, const std::string& name,
                      const std::string& wName, bool marks) {
    auto pair = std::make_shared<LazyPair>();
    pair->make = std::move(make);
    PairSource p;
    p.name = name;
    p.w.kind = WChoice::File;
    p.w.path = wName;
    p.openV = [pair, L, wName, marks] { return std::make_unique<PairReader>(pair, 0, L, "v of " + wName, marks); };
    p.openW = [pair, L, wName, marks] { return std::make_unique<PairReader>(pair, 1, L, wName, marks); };
    return p;
}

bool wantsObserver(const InputOptions& in) { return in.observer == "optimal"; }

}  // namespace

bool transformsPair(const InputOptions& in) {
    return wantsObserver(in) || WChoice::parse(in.w).kind == WChoice::Liutex;
}

std::string transformName(const InputOptions& in) {
    if (wantsObserver(in)) return "observed Da (--observer optimal, radius " + std::to_string(in.observerRadius) + ")";
    return "liutex";
}

void checkObserver(const InputOptions& in) {
    if (in.observer != "none" && in.observer != "optimal")
        throw Error("--observer must be none or optimal, got '" + in.observer + "'");
    if (!wantsObserver(in)) return;
    const WChoice w = WChoice::parse(in.w);
    if (w.kind != WChoice::Acceleration && w.kind != WChoice::Material)
        throw Error("--observer optimal takes w = a or Da (the observed material acceleration is w there); got --w " +
                    in.w);
    if (in.nanAsSolid || !in.maskArray.empty())
        throw Error("--observer optimal needs the flow at every node; --nan-as-solid and --mask-array leave nodes out");
    if (in.series) return;
    const bool named = !in.input.empty() && !findGenerator(in.input);
    if (named && (isPvbSeries(in.input) || isPvbFile(in.input)))
        throw Error("--observer optimal needs v at every node, and a container keeps it only near the plain cores: "
                    "give the series' snapshots (--series)");
    throw Error("--observer optimal needs a time series of 3D snapshots (--series): the observer is found from dv/dt, "
                "which '" + in.input + "' alone does not have");
}

PairSource observedPair(ReaderFactory openV, ReaderFactory openVt, const std::string& name, int radius) {
    if (!openVt) throw Error("--observer optimal needs dv/dt of '" + name + "'");
    const Lattice L = openV()->lattice();
    const std::string wName = "observed Da (--observer optimal, radius " + std::to_string(radius) + ")";
    return lazySource(
        [openV, openVt, name, radius] {
            auto v = openV();
            auto vt = openVt();
            const Grid gv = readWhole(*v, "'" + name + "'", "--observer optimal");
            const Grid gt = readWhole(*vt, "dv/dt of '" + name + "'", "--observer optimal");
            if (!gt.lattice.sameAs(gv.lattice)) throw Error("dv/dt of '" + name + "' is not on the lattice of v");
            return observeOptimal(gv, gt, radius);
        },
        L, name, wName, false);
}

PairSource liutexSource(ReaderFactory openV, const std::string& name) {
    const Lattice L = openV()->lattice();
    return lazySource(
        [openV, name] {
            auto v = openV();
            LiutexPair p = liutexPair(readWhole(*v, "'" + name + "'", "--w liutex"));
            return ObservedFlow{std::move(p.R), std::move(p.gradMagnitude)};
        },
        L, name, "liutex", true);
}

PairSource stepPair(const InputOptions& in, const SeriesFrames& f, std::size_t k) {
    const ReaderOptions ro = readerOptions(in);
    const WChoice w = WChoice::parse(in.w);
    if (wantsObserver(in)) return observedPair(stepReader(f, ro, k), stepTimeDerivative(f, ro, k), f.paths[k], in.observerRadius);
    if (w.kind == WChoice::Liutex) return liutexSource(stepReader(f, ro, k), f.paths[k]);
    PairSource p;
    p.openV = stepReader(f, ro, k);
    p.name = f.paths[k];
    p.w = w;
    if (w.kind == WChoice::Material) p.openW = stepTimeDerivative(f, ro, k);
    return p;
}

PairSource inputPair(const InputOptions& in, bool timeSeries) {
    checkObserver(in);
    if (in.series) {
        if (timeSeries) throw Error("--series (3D snapshots) and --time-series (2D frames stacked in space-time) exclude each other");
        const SeriesFrames f = inputFrames(in);
        return stepPair(in, f, selectedStep(in, f.axis));
    }
    if (WChoice::parse(in.w).kind != WChoice::Liutex) throw Error("internal: inputPair of an input that transforms nothing");
    return liutexSource(inputFactory(in, timeSeries), in.input);
}

}  // namespace pv
