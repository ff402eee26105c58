// Finite-difference derivation of J, a, b, vorticity and swirling strength, in parallel over z-slabs.
#include "core/fields.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/cancel.h"
#include "core/jacobian_rows.h"
#include "core/liutex.h"
#include "core/value_histogram.h"

namespace pv {

namespace {

template <class F>
void forEachSlab(int nz, F&& f) {
    tbb::parallel_for(tbb::blocked_range<int>(0, nz), [&](const tbb::blocked_range<int>& r) {
        for (int k = r.begin(); k != r.end(); ++k) {
            checkCancelled();
            f(k);
        }
    });
}

double rmsNorm(const Grid& g) {
    // Per-slice sums added in slice order: the same bits whether the grid is whole or streamed in slabs.
    const int nz = g.dims()[2];
    std::vector<double> slices(std::size_t(nz), 0.0);
    std::vector<std::uint64_t> nodes(std::size_t(nz), 0);
    const std::size_t plane = std::size_t(g.dims()[0]) * g.dims()[1];
    forEachSlab(nz, [&](int k) {
        slices[std::size_t(k)] = sliceSumSquares(g, k);
        nodes[std::size_t(k)] = fluidNodes(g.data.data() + std::size_t(k) * plane * g.components, plane, g.components);
    });
    double sum = 0;
    std::uint64_t count = 0;
    for (int k = 0; k < nz; ++k) {
        sum += slices[std::size_t(k)];
        count += nodes[std::size_t(k)];
    }
    return count > 0 ? std::sqrt(sum / double(count)) : 0.0;
}

}  // namespace

double unitOf(double rms) {
    if (!(rms > 0) || !std::isfinite(rms)) return 1;
    int e = 0;
    std::frexp(rms, &e);
    return std::ldexp(1.0, e);
}

double wUnitOf(WChoice::Kind kind, double vUnit, double fileUnit) {
    if (kind == WChoice::Acceleration || kind == WChoice::Material) return vUnit * vUnit;
    return kind == WChoice::Jerk ? vUnit * vUnit * vUnit : fileUnit;
}

double secondUnitOf(WChoice::Kind kind, double vUnit, double fileUnit) {
    return kind == WChoice::Material ? vUnit * vUnit : fileUnit;
}

void divideByUnit(float* p, std::size_t n, double unit) {
    if (unit == 1) return;
    const float f = float(1 / unit);  // a power of two: 1 / unit is exact, and so is its float while in range
    for (std::size_t i = 0; i < n; ++i) {
        if ((i & 0xFFFFF) == 0) checkCancelled();  // a whole-grid pass: seconds at 1024^3
        p[i] = std::isnormal(f) ? p[i] * f : float(double(p[i]) / unit);  // the second: a unit beyond 2^+-126
    }
}

double sumSquares(const float* p, std::size_t n) {
    // Four running sums: one add chain was latency-bound (seconds at 1024^3). The order is fixed, so the dense
    // path and the converter, which share this function, still agree to the bit.
    // Nodes that are no fluid (NaN, README "Solids") add nothing; finite values add what they always did.
    auto sq = [](float x) { return std::isfinite(x) ? double(x) * x : 0.0; };
    double acc[4] = {0, 0, 0, 0};
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4)
        for (int q = 0; q < 4; ++q) acc[q] += sq(p[i + q]);
    for (; i < n; ++i) acc[0] += sq(p[i]);
    return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

std::uint64_t fluidNodes(const float* p, std::size_t nodes, int components) {
    std::uint64_t n = 0;
    for (std::size_t i = 0; i < nodes; ++i) n += std::isfinite(p[i * std::size_t(components)]);
    return n;
}

double sliceSumSquares(const Grid& g, int k) {
    std::size_t plane = std::size_t(g.dims()[0]) * g.dims()[1] * std::size_t(g.components);
    return sumSquares(g.data.data() + std::size_t(k) * plane, plane);
}

Grid jacobian(const Grid& v) {
    if (v.components != 3) throw Error("the Jacobian needs a 3-component field");
    Grid J(v.lattice, 9);
    const Dims& n = v.lattice.dims;
    const FieldBox box = FieldBox::of(v);
    forEachSlab(n[2], [&](int k) {
        for (int j = 0; j < n[1]; ++j) jacobianRow(box, v.lattice.spacing, j, k, 0, n[0], J.at(0, j, k));
    });
    return J;
}

Grid multiply(const Grid& m, const Grid& v) {
    if (m.components != 9 || v.components != 3) throw Error("multiply needs a 9- and a 3-component field");
    Grid r(v.lattice, 3);
    std::size_t n = v.lattice.nodeCount();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& rg) {
        for (std::size_t i = rg.begin(); i != rg.end(); ++i)
            jacobianTimes(m.data.data() + i * 9, v.data.data() + i * 3, r.data.data() + i * 3);
    });
    return r;
}

Grid vorticityMagnitude(const Grid& J) {
    Grid r(J.lattice, 1);
    std::size_t n = J.lattice.nodeCount();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& rg) {
        for (std::size_t i = rg.begin(); i != rg.end(); ++i) r.data[i] = vorticityOf(J.data.data() + i * 9);
    });
    return r;
}

Grid swirlingStrength(const Grid& J) {
    Grid r(J.lattice, 1);
    std::size_t n = J.lattice.nodeCount();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& rg) {
        for (std::size_t i = rg.begin(); i != rg.end(); ++i) r.data[i] = swirlOf(J.data.data() + i * 9);
    });
    return r;
}

float strengthRate(double minStrength, double vScale, const Lattice& L) {
    if (!(minStrength > 0) || !(vScale > 0)) return 0.f;
    double extent = 0;
    for (int a = 0; a < 3; ++a) extent = std::max(extent, L.spacing[a] * (L.dims[a] - 1));
    return extent > 0 ? float(minStrength * vScale / extent) : 0.f;
}

WChoice WChoice::parse(const std::string& s) {
    WChoice w;
    if (s == "a") w.kind = Acceleration;
    else if (s == "b") w.kind = Jerk;
    else if (s == "Da") w.kind = Material;
    else if (s == "liutex") w.kind = Liutex;
    else { w.kind = File; w.path = s; }
    return w;
}

std::string WChoice::name() const {
    switch (kind) {
        case Acceleration: return "a";
        case Jerk: return "b";
        case Material: return "Da";
        case Liutex: return "liutex";
        default: return path;
    }
}

void deriveRow(const FieldBox& v, const FieldBox* second, WChoice::Kind kind, const Vec3d& spacing, int j, int k,
               int i0, int i1, float* w, float* context, float* swirl) {
    const int count = i1 - i0;
    thread_local std::vector<float> Jv, Ja;
    Jv.resize(std::size_t(9) * count);
    jacobianRow(v, spacing, j, k, i0, i1, Jv.data());
    const float* p = v.at(i0, j, k);
    if (kind == WChoice::Jerk) {
        Ja.resize(std::size_t(9) * count);
        jacobianRow(*second, spacing, j, k, i0, i1, Ja.data());
        for (int q = 0; q < count; ++q) jacobianTimes(&Ja[std::size_t(9) * q], p + 3 * q, w + 3 * q);
    } else if (kind == WChoice::File) {
        const float* u = second->at(i0, j, k);
        std::copy(u, u + 3 * count, w);
    } else if (kind == WChoice::Material) {
        const float* dt = second->at(i0, j, k);
        for (int q = 0; q < count; ++q) {
            jacobianTimes(&Jv[std::size_t(9) * q], p + 3 * q, w + 3 * q);
            for (int c = 0; c < 3; ++c) w[3 * q + c] += dt[3 * q + c];
        }
    } else {
        for (int q = 0; q < count; ++q) jacobianTimes(&Jv[std::size_t(9) * q], p + 3 * q, w + 3 * q);
    }
    if (context)
        for (int q = 0; q < count; ++q) context[q] = vorticityOf(&Jv[std::size_t(9) * q]);
    if (swirl)
        for (int q = 0; q < count; ++q) swirl[q] = swirlOf(&Jv[std::size_t(9) * q]);
    // Nodes that are no fluid (NaN in v, README "Solids") keep NaN in w and no context: the volume is clear there.
    auto finite3 = [](const float* x) { return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]); };
    for (int q = 0; q < count; ++q) {
        if (finite3(p + 3 * q) && finite3(w + 3 * q)) {
            if (context && !std::isfinite(context[q])) context[q] = 0.f;  // a user's w beside a node without J
            if (swirl && !std::isfinite(swirl[q])) swirl[q] = 0.f;
            continue;
        }
        for (int c = 0; c < 3; ++c) w[3 * q + c] = std::numeric_limits<float>::quiet_NaN();
        if (context) context[q] = 0.f;
        if (swirl) swirl[q] = 0.f;
    }
}

Derived deriveLocal(const Grid& v, const WChoice& w, const Grid* userW, bool withSwirl) {
    const Lattice& L = v.lattice;
    const Dims& n = L.dims;
    if (v.components != 3) throw Error("the Jacobian needs a 3-component field");
    if (w.kind == WChoice::Liutex) throw Error("w = liutex is derived by deriveFields, from the whole field");
    Grid a;
    const FieldBox* second = nullptr;
    FieldBox secondBox;
    if (w.readsSecond()) {
        const std::string what = w.kind == WChoice::File ? "w file '" + w.path + "'" : std::string("dv/dt for w = Da");
        if (!userW) throw Error(what + " was not loaded");
        if (userW->components != 3) throw Error(what + " must hold a 3-component field");
        if (!userW->lattice.sameAs(L)) throw Error(what + " is not on the lattice of v");
        secondBox = FieldBox::of(*userW);
        second = &secondBox;
    } else if (w.kind == WChoice::Jerk) {
        a = Grid(L, 3);
        forEachSlab(n[2], [&](int k) {
            for (int j = 0; j < n[1]; ++j)
                deriveRow(FieldBox::of(v), nullptr, WChoice::Acceleration, L.spacing, j, k, 0, n[0], a.at(0, j, k),
                          nullptr, nullptr);
        });
        secondBox = FieldBox::of(a);
        second = &secondBox;
    }
    Derived d;
    d.w = Grid(L, 3);
    d.context = Grid(L, 1);
    if (withSwirl) d.swirl = Grid(L, 1);
    forEachSlab(n[2], [&](int k) {
        for (int j = 0; j < n[1]; ++j)
            deriveRow(FieldBox::of(v), second, w.kind, L.spacing, j, k, 0, n[0], d.w.at(0, j, k), d.context.at(0, j, k),
                      withSwirl ? d.swirl.at(0, j, k) : nullptr);
    });
    return d;
}

FieldSet deriveFields(Grid v, const WChoice& w, const Grid* userW) {
    if (w.kind == WChoice::Liutex) {
        LiutexPair p = liutexPair(v);
        WChoice gradient;
        gradient.kind = WChoice::File;
        gradient.path = "liutex";
        return deriveFields(std::move(p.R), gradient, &p.gradMagnitude);
    }
    FieldSet fs;
    fs.vUnit = unitOf(rmsNorm(v));
    divideByUnit(v.data.data(), v.data.size(), fs.vUnit);
    Grid userWn;
    double fileUnit = 1;
    if (userW && userW->components == 3) {
        userWn = *userW;
        fileUnit = secondUnitOf(w.kind, fs.vUnit, unitOf(rmsNorm(userWn)));
        divideByUnit(userWn.data.data(), userWn.data.size(), fileUnit);
        userW = &userWn;
    }
    fs.wUnit = wUnitOf(w.kind, fs.vUnit, fileUnit);
    Derived d = deriveLocal(v, w, userW, false);
    fs.w = std::move(d.w);
    fs.context = std::move(d.context);
    fs.v = std::move(v);
    double sv = rmsNorm(fs.v), sw = rmsNorm(fs.w);
    fs.fScale = (sv > 0 && sw > 0) ? sv * sw : 1.0;
    fs.vScale = sv;
    float cmax = 0;
    ValueHistogram h;
    for (std::size_t q = 0; q < fs.context.data.size(); ++q) {
        if ((q & 0xFFFFF) == 0) checkCancelled();
        const float x = fs.context.data[q];
        cmax = std::max(cmax, x);
        if (std::isfinite(fs.v.data[3 * q])) h.add(x);
    }
    fs.contextMax = cmax > 0 ? cmax : 1.0;
    const double high = h.quantile(kContextQuantile);
    fs.contextHigh = high > 0 ? std::min(high, fs.contextMax) : fs.contextMax;
    fs.contextFill = h.meanSquareFill(fs.contextHigh);
    return fs;
}

}  // namespace pv
