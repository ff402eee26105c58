// The converter's input: readers of v (and of the user's w) filling plane windows, with the next slab read ahead.
#pragma once
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "converter/convert.h"
#include "converter/plane_window.h"

namespace pv {

class SlabReader {
public:
    // Opens the input(s) and checks them; windows of `capacity` planes.
    SlabReader(const ReaderFactory& openV, const ConvertOptions& o, ConvertStats& st, int capacity);
    ~SlabReader();
    const Lattice& lattice() const { return vr_->lattice(); }
    const PlaneWindow& v() const { return *v_; }
    const PlaneWindow* w() const { return w_ ? &*w_ : nullptr; }

    // Holds node planes [z0, z1), reading only the planes the previous range did not hold (slabs overlap).
    // Nodes that are no fluid are marked (readMarked); non-finite values are counted into the stats; then v and w
    // are divided by their units.
    void slide(int z0, int z1);
    // The powers of two the planes read from now on are divided by (core/fields.h unitOf); 1 and 1 at first.
    void setUnits(double v, double w) { vUnit_ = v, wUnit_ = w; }
    // Starts reading, on another thread, the planes that slide(z0, z1) will need after the current one, so
    // the read overlaps the work on the current slab. The readers are used by that thread alone until then.
    void prefetch(int z0, int z1);

private:
    struct Staged {
        int from = 0, to = 0;
        std::uint64_t nonFinite = 0, solidNodes = 0;
    };
    Staged readInto(int from, int to, float* v, float* w);

    std::unique_ptr<VolumeReader> vr_, wr_;
    std::optional<PlaneWindow> v_, w_;
    ConvertStats& stats_;
    NanPolicy nan_;
    std::vector<float> stageV_, stageW_;
    std::future<Staged> pending_;
    double vUnit_ = 1, wUnit_ = 1;
};

}  // namespace pv
