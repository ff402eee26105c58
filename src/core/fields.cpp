// Finite-difference derivation of J, a, b, vorticity and swirling strength, in parallel over z-slabs.
#include "core/fields.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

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
    std::size_t n = g.lattice.nodeCount();
    double sum = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, n), 0.0,
        [&](const tbb::blocked_range<std::size_t>& r, double acc) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                const float* p = g.data.data() + i * 3;
                acc += double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2];
            }
            return acc;
        },
        [](double a, double b) { return a + b; });
    return std::sqrt(sum / double(n));
}

}  // namespace

Grid jacobian(const Grid& v) {
    if (v.components != 3) throw Error("the Jacobian needs a 3-component field");
    const Lattice& L = v.lattice;
    Grid J(L, 9);
    const Dims& n = L.dims;
    forEachSlab(n[2], [&](int k) {
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                int ijk[3] = {i, j, k};
                float* out = J.at(i, j, k);
                for (int a = 0; a < 3; ++a) {
                    // Central where both neighbours exist, one-sided at the borders.
                    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
                    if (ijk[a] > 0) lo[a] -= 1;
                    if (ijk[a] < n[a] - 1) hi[a] += 1;
                    double h = (hi[a] - lo[a]) * L.spacing[a];
                    const float* pl = v.at(lo[0], lo[1], lo[2]);
                    const float* ph = v.at(hi[0], hi[1], hi[2]);
                    for (int c = 0; c < 3; ++c) out[c * 3 + a] = float((double(ph[c]) - pl[c]) / h);
                }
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

FieldSet deriveFields(Grid v, const WChoice& w, const Grid* userW) {
    FieldSet fs;
    Grid J = jacobian(v);
    fs.context = vorticityMagnitude(J);
    if (w.kind == WChoice::File) {
        if (!userW) throw Error("w file '" + w.path + "' was not loaded");
        if (userW->components != 3) throw Error("w file '" + w.path + "' must hold a 3-component field");
        if (!userW->lattice.sameAs(v.lattice)) throw Error("w file '" + w.path + "' is not on the lattice of v");
        fs.w = *userW;
    } else {
        Grid a = multiply(J, v);
        fs.w = (w.kind == WChoice::Acceleration) ? std::move(a) : multiply(jacobian(a), v);
    }
    fs.v = std::move(v);
    double sv = rmsNorm(fs.v), sw = rmsNorm(fs.w);
    fs.fScale = (sv > 0 && sw > 0) ? sv * sw : 1.0;
    float cmax = 0;
    for (float x : fs.context.data) cmax = std::max(cmax, x);
    fs.contextMax = cmax > 0 ? cmax : 1.0;
    return fs;
}

}  // namespace pv
