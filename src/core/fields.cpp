// Finite-difference derivation of J, a, b, vorticity and swirling strength, in parallel over z-slabs.
#include "core/fields.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "core/error.h"
#include "core/kernel.h"

namespace pv {

namespace {

template <class F>
void forEachSlab(int nz, F&& f) {
    tbb::parallel_for(tbb::blocked_range<int>(0, nz), [&](const tbb::blocked_range<int>& r) {
        for (int k = r.begin(); k != r.end(); ++k) f(k);
    });
}

double rmsNorm(const Grid& g) {
    // Per-slice sums added in slice order: the same bits whether the grid is whole or streamed in slabs.
    std::vector<double> slices(std::size_t(g.dims()[2]));
    forEachSlab(g.dims()[2], [&](int k) { slices[std::size_t(k)] = sliceSumSquares(g, k); });
    double sum = 0;
    for (double x : slices) sum += x;
    return std::sqrt(sum / double(g.lattice.nodeCount()));
}

// d/dx_a of component c at node (i,j,k), fourth order everywhere: central inside, one-sided (biased) stencils
// on and next to the border. Second-order differences put the Stuart lines 0.04 voxel off (0.06 where a line
// leaves the domain); fourth order brings that under 0.01. Axes shorter than 5 nodes fall back to second order.
// p points at the value at the node, s is the stride in floats between neighbours along the axis,
// i the node's index along it and n the axis length.
inline float derivative(const float* p, std::ptrdiff_t s, int i, int n, double h) {
    auto f = [&](int off) { return double(p[off * s]); };
    double d;
    if (n < 5) {
        if (i >= 1 && i <= n - 2) d = (f(1) - f(-1)) / (2 * h);
        else if (n == 2) d = (i == 0 ? f(1) - f(0) : f(0) - f(-1)) / h;
        else if (i == 0) d = (-3 * f(0) + 4 * f(1) - f(2)) / (2 * h);
        else d = (3 * f(0) - 4 * f(-1) + f(-2)) / (2 * h);
    } else if (i >= 2 && i <= n - 3) {
        d = (f(-2) - 8 * f(-1) + 8 * f(1) - f(2)) / (12 * h);
    } else if (i == 0) {
        d = (-25 * f(0) + 48 * f(1) - 36 * f(2) + 16 * f(3) - 3 * f(4)) / (12 * h);
    } else if (i == 1) {
        d = (-3 * f(-1) - 10 * f(0) + 18 * f(1) - 6 * f(2) + f(3)) / (12 * h);
    } else if (i == n - 1) {
        d = (25 * f(0) - 48 * f(-1) + 36 * f(-2) - 16 * f(-3) + 3 * f(-4)) / (12 * h);
    } else {
        d = (3 * f(1) + 10 * f(0) - 18 * f(-1) + 6 * f(-2) - f(-3)) / (12 * h);
    }
    return float(d);
}

}  // namespace

double sliceSumSquares(const Grid& g, int k) {
    std::size_t plane = std::size_t(g.dims()[0]) * g.dims()[1];
    const float* p = g.data.data() + std::size_t(k) * plane * g.components;
    double acc = 0;
    for (std::size_t i = 0; i < plane * std::size_t(g.components); ++i) acc += double(p[i]) * p[i];
    return acc;
}

Grid jacobian(const Grid& v) {
    if (v.components != 3) throw Error("the Jacobian needs a 3-component field");
    Grid J(v.lattice, 9);
    const Dims& n = v.lattice.dims;
    const std::ptrdiff_t stride[3] = {3, std::ptrdiff_t(3) * n[0], std::ptrdiff_t(3) * n[0] * n[1]};
    forEachSlab(n[2], [&](int k) {
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                const int ijk[3] = {i, j, k};
                const float* p = v.at(i, j, k);
                float* out = J.at(i, j, k);
                for (int c = 0; c < 3; ++c)
                    for (int a = 0; a < 3; ++a)
                        out[c * 3 + a] = derivative(p + c, stride[a], ijk[a], n[a], v.lattice.spacing[a]);
            }
    });
    return J;
}

Grid multiply(const Grid& m, const Grid& v) {
    if (m.components != 9 || v.components != 3) throw Error("multiply needs a 9- and a 3-component field");
    Grid r(v.lattice, 3);
    std::size_t n = v.lattice.nodeCount();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& rg) {
        for (std::size_t i = rg.begin(); i != rg.end(); ++i) {
            const float* M = m.data.data() + i * 9;
            const float* x = v.data.data() + i * 3;
            float* o = r.data.data() + i * 3;
            for (int c = 0; c < 3; ++c) o[c] = M[c * 3] * x[0] + M[c * 3 + 1] * x[1] + M[c * 3 + 2] * x[2];
        }
    });
    return r;
}

Grid vorticityMagnitude(const Grid& J) {
    Grid r(J.lattice, 1);
    std::size_t n = J.lattice.nodeCount();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& rg) {
        for (std::size_t i = rg.begin(); i != rg.end(); ++i) {
            const float* M = J.data.data() + i * 9;
            float wx = M[7] - M[5], wy = M[2] - M[6], wz = M[3] - M[1];
            r.data[i] = std::sqrt(wx * wx + wy * wy + wz * wz);
        }
    });
    return r;
}

Grid swirlingStrength(const Grid& J) {
    Grid r(J.lattice, 1);
    std::size_t n = J.lattice.nodeCount();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& rg) {
        for (std::size_t i = rg.begin(); i != rg.end(); ++i) {
            const float* M = J.data.data() + i * 9;
            // The kernel takes J by columns dv/dx_j.
            pvk::vec3 c0(M[0], M[3], M[6]), c1(M[1], M[4], M[7]), c2(M[2], M[5], M[8]);
            float swirl = 0;
            pvk::pv_classify(c0, c1, c2, swirl);
            r.data[i] = swirl;
        }
    });
    return r;
}

WChoice WChoice::parse(const std::string& s) {
    WChoice w;
    if (s == "a") w.kind = Acceleration;
    else if (s == "b") w.kind = Jerk;
    else { w.kind = File; w.path = s; }
    return w;
}

std::string WChoice::name() const {
    switch (kind) {
        case Acceleration: return "a";
        case Jerk: return "b";
        default: return path;
    }
}

Derived deriveLocal(const Grid& v, const WChoice& w, const Grid* userW, bool withSwirl) {
    Derived d;
    Grid J = jacobian(v);
    d.context = vorticityMagnitude(J);
    if (withSwirl) d.swirl = swirlingStrength(J);
    if (w.kind == WChoice::File) {
        if (!userW) throw Error("w file '" + w.path + "' was not loaded");
        if (userW->components != 3) throw Error("w file '" + w.path + "' must hold a 3-component field");
        if (!userW->lattice.sameAs(v.lattice)) throw Error("w file '" + w.path + "' is not on the lattice of v");
        d.w = *userW;
    } else {
        Grid a = multiply(J, v);
        d.w = (w.kind == WChoice::Acceleration) ? std::move(a) : multiply(jacobian(a), v);
    }
    return d;
}

FieldSet deriveFields(Grid v, const WChoice& w, const Grid* userW) {
    FieldSet fs;
    Derived d = deriveLocal(v, w, userW, false);
    fs.w = std::move(d.w);
    fs.context = std::move(d.context);
    fs.v = std::move(v);
    double sv = rmsNorm(fs.v), sw = rmsNorm(fs.w);
    fs.fScale = (sv > 0 && sw > 0) ? sv * sw : 1.0;
    float cmax = 0;
    for (float x : fs.context.data) cmax = std::max(cmax, x);
    fs.contextMax = cmax > 0 ? cmax : 1.0;
    return fs;
}

}  // namespace pv
