// Slab input: planes the window lacks come from a read-ahead buffer filled while the previous slab was processed.
#include "converter/slab_reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/cancel.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/fields.h"

namespace pv {


SlabReader::SlabReader(const ReaderFactory& openV, const ConvertOptions& o, ConvertStats& st, int capacity)
    : vr_(openV()), stats_(st),
      nan_(o.nanAsSolid ? NanPolicy::Solid : o.nanToZero ? NanPolicy::Zero : NanPolicy::Refuse) {
    if (vr_->components() != 3)
        throw Error("the input holds " + std::to_string(vr_->components()) + " components per node; a velocity field needs 3");
    if (o.w.readsSecond()) {
        if (!o.openW) throw Error(o.w.kind == WChoice::Material ? "w = Da needs a time series (--series): dv/dt comes from "
                                                                  "the neighbouring steps"
                                                                : "w file '" + o.w.path + "' has no reader");
        wr_ = o.openW();
        const std::string what = o.w.kind == WChoice::File ? "w file '" + o.w.path + "'" : std::string("dv/dt for w = Da");
        if (wr_->components() != 3) throw Error(what + " must hold a 3-component field");
        if (!wr_->lattice().sameAs(vr_->lattice())) throw Error(what + " is not on the lattice of v");
    }
    v_.emplace(lattice().dims, capacity);
    if (wr_) w_.emplace(lattice().dims, capacity);
}

SlabReader::~SlabReader() {
    if (pending_.valid()) pending_.wait();
}

SlabReader::Staged SlabReader::readInto(int from, int to, float* v, float* w) {
    Staged s{from, to, 0, 0};
    const std::size_t floats = std::size_t(to - from) * v_->planeFloats();
    const MarkCounts mv = readMarked(*vr_, from, to, v, nan_);
    s.nonFinite += mv.nonFinite;
    s.solidNodes += mv.solidNodes;
    divideByUnit(v, floats, vUnit_);
    if (wr_) {
        s.nonFinite += readMarked(*wr_, from, to, w, nan_).nonFinite;
        divideByUnit(w, floats, wUnit_);
    }
    return s;
}

void SlabReader::prefetch(int z0, int z1) {
    if (pending_.valid()) return;
    const int from = std::max(z0, v_->z1());
    if (from >= z1) return;
    const std::size_t floats = std::size_t(z1 - from) * v_->planeFloats();
    stageV_.resize(floats);
    if (wr_) stageW_.resize(floats);
    pending_ = std::async(std::launch::async, [this, from, z1] { return readInto(from, z1, stageV_.data(), stageW_.data()); });
}

void SlabReader::slide(int z0, int z1) {
    checkCancelled();  // every pass of the converter moves slab by slab through here
    auto t = Clock::now();
    const int from = v_->slide(z0, z1);
    if (w_) w_->slide(z0, z1);
    int done = from;  // planes [from, done) are in place
    if (pending_.valid()) {
        Staged s = pending_.get();
        // The staged planes are used where they are the ones this range starts with; otherwise read again.
        if (s.from == from && s.to <= z1) {
            const std::size_t floats = std::size_t(s.to - s.from) * v_->planeFloats();
            std::memcpy(v_->plane(from), stageV_.data(), floats * sizeof(float));
            if (w_) std::memcpy(w_->plane(from), stageW_.data(), floats * sizeof(float));
            stats_.nonFinite += s.nonFinite;
            stats_.solidNodes += s.solidNodes;
            stats_.inputBytes += floats * sizeof(float) * (wr_ ? 2 : 1);
            done = s.to;
        }
    }
    if (done < z1) {
        Staged s = readInto(done, z1, v_->plane(done), w_ ? w_->plane(done) : nullptr);
        stats_.nonFinite += s.nonFinite;
        stats_.solidNodes += s.solidNodes;
        stats_.inputBytes += std::size_t(z1 - done) * v_->planeFloats() * sizeof(float) * (wr_ ? 2 : 1);
    }
    // What the pipeline waited for: the read ahead's remainder, the copy and any direct read.
    stats_.readSeconds += since(t);
}

}  // namespace pv
