// Where the w = b lines' error comes from: explicit lines for b derived several ways, against the exact lines.
//
// Each variant hands pvcast a b field as a user's w (what `pvcast extract --w FILE` does), except the first, which is
// pvcast's own derivation: the exact b of the closed-form v, and b derived in double precision from the float32 or
// from double samples, with classic difference stencils of order 2, 4 or 6 and with wider stencils that trade
// truncation for less rounding noise. Which variant reaches p95 <= 0.01 voxel tells whether the error is the
// stencil, the arithmetic or the samples' precision (issue 22 item 6; bench/results/2026-12-18-bline).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "container/extract_lines.h"
#include "core/fields.h"
#include "core/generators.h"
#include "line_accuracy.h"

namespace {

using pv::Vec3d;

// Weights of the first derivative at offset 0 from the nodes at `offsets`, exact for polynomials of degree
// `degree`: the least-squares (smallest sum of squared weights, so least rounding noise) solution of the moment
// conditions, solved in long double. With degree = offsets.size() - 1 it is the one interpolating stencil.
std::vector<double> firstDerivativeWeights(const std::vector<int>& offsets, int degree) {
    const int m = int(offsets.size()), r = degree + 1;
    auto V = [&](int q, int c) { return std::pow((long double)offsets[std::size_t(c)], q); };
    // (V V^T) y = e_1, w = V^T y.
    std::vector<long double> A(std::size_t(r * (r + 1)));
    for (int i = 0; i < r; ++i) {
        for (int j = 0; j < r; ++j) {
            long double sum = 0;
            for (int c = 0; c < m; ++c) sum += V(i, c) * V(j, c);
            A[std::size_t(i * (r + 1) + j)] = sum;
        }
        A[std::size_t(i * (r + 1) + r)] = i == 1 ? 1 : 0;
    }
    for (int c = 0; c < r; ++c) {
        int p = c;
        for (int i = c + 1; i < r; ++i)
            if (std::fabs(A[std::size_t(i * (r + 1) + c)]) > std::fabs(A[std::size_t(p * (r + 1) + c)])) p = i;
        for (int k = 0; k <= r; ++k) std::swap(A[std::size_t(c * (r + 1) + k)], A[std::size_t(p * (r + 1) + k)]);
        for (int i = 0; i < r; ++i) {
            if (i == c) continue;
            const long double f = A[std::size_t(i * (r + 1) + c)] / A[std::size_t(c * (r + 1) + c)];
            for (int k = c; k <= r; ++k) A[std::size_t(i * (r + 1) + k)] -= f * A[std::size_t(c * (r + 1) + k)];
        }
    }
    std::vector<double> w(static_cast<std::size_t>(m));
    for (int c = 0; c < m; ++c) {
        long double sum = 0;
        for (int i = 0; i < r; ++i) sum += V(i, c) * A[std::size_t(i * (r + 1) + r)] / A[std::size_t(i * (r + 1) + i)];
        w[std::size_t(c)] = double(sum);
    }
    return w;
}

// A difference stencil: `width` nodes (centred inside, the window shifted inward at the borders, as pvcast's own
// fourth-order forms), exact to `degree`. width = degree + 1 is the classic form of that order.
struct StencilSpec {
    int width, degree;
};

// x rounded to float32, through a volatile float: built with GCC 12 at -O2, the plain double(float(x)) round trip
// in `sampled` did not round (at -O0 it did), which had made the "float32 samples" variants silently double ones.
double toFloat(double x) {
    volatile float r = float(x);
    return double(r);
}

// A 3-component field in double on the lattice.
struct Field {
    pv::Lattice L;
    std::vector<double> d;  // 3 per node
    double* at(int i, int j, int k) { return d.data() + 3 * L.index(i, j, k); }
    const double* at(int i, int j, int k) const { return d.data() + 3 * L.index(i, j, k); }
};

// (grad u) x per node, the derivatives by the stencil `st`, in double.
Field gradientTimes(const Field& u, const Field& x, StencilSpec st) {
    Field r{u.L, std::vector<double>(u.d.size(), 0.0)};
    const pv::Dims n = u.L.dims;
    for (int axis = 0; axis < 3; ++axis) {
        const int m = st.width;
        std::vector<std::vector<double>> weights(std::size_t(n[axis]));
        std::vector<int> start(std::size_t(n[axis]));
        for (int i = 0; i < n[axis]; ++i) {
            int s = std::clamp(i - m / 2, 0, n[axis] - m);
            std::vector<int> off;
            for (int q = 0; q < m; ++q) off.push_back(s + q - i);
            weights[std::size_t(i)] = firstDerivativeWeights(off, st.degree);
            start[std::size_t(i)] = s;
        }
        for (int k = 0; k < n[2]; ++k)
            for (int j = 0; j < n[1]; ++j)
                for (int i = 0; i < n[0]; ++i) {
                    const int idx[3] = {i, j, k};
                    const int c = idx[axis];
                    double du[3] = {0, 0, 0};
                    for (int q = 0; q < m; ++q) {
                        int p[3] = {i, j, k};
                        p[axis] = start[std::size_t(c)] + q;
                        const double* up = u.at(p[0], p[1], p[2]);
                        for (int comp = 0; comp < 3; ++comp) du[comp] += weights[std::size_t(c)][std::size_t(q)] * up[comp];
                    }
                    const double xa = x.at(i, j, k)[axis];
                    for (int comp = 0; comp < 3; ++comp) r.at(i, j, k)[comp] += du[comp] / u.L.spacing[axis] * xa;
                }
    }
    return r;
}

pv::Grid toGrid(const Field& f) {
    pv::Grid g(f.L, 3);
    for (std::size_t q = 0; q < f.d.size(); ++q) g.data[q] = float(f.d[q]);
    return g;
}

Field sampled(const std::string& name, const pv::Lattice& L, bool roundToFloat) {
    Field f{L, std::vector<double>(3 * L.nodeCount())};
    for (int k = 0; k < L.dims[2]; ++k)
        for (int j = 0; j < L.dims[1]; ++j)
            for (int i = 0; i < L.dims[0]; ++i) {
                const Vec3d v = pv::evaluate(name, L.world(i, j, k));
                for (int c = 0; c < 3; ++c) f.at(i, j, k)[c] = roundToFloat ? toFloat(v[c]) : v[c];
            }
    return f;
}

struct Variant {
    std::string label;
    enum { Shipped, Exact, Derived } how;
    bool floatSamples;
    StencilSpec J, A;  // the stencils for J (a = J v) and for grad a
    bool floatA;         // a rounded to float32 before its gradient, as a stored field
};

Field roundedToFloat(Field f) {
    for (double& x : f.d) x = toFloat(x);
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3 || std::string(argv[1]) == "--help") {
        std::printf("usage: pvcast-bline-diagnosis DATA_SET N [N ...]\n"
                    "  the w = b explicit lines of DATA_SET (stuart, moving-center, burgers) at N^3, b derived several\n"
                    "  ways, against the exact lines: p50 / p95 / max in voxels, cubic and trilinear\n");
        return argc < 3 ? 1 : 0;
    }
    try {
        const std::string name = argv[1];
        const std::vector<pvbench::ExactLine> exact = pvbench::exactLinesOf(name);
        const std::vector<Variant> variants = {
            {"pvcast (its own derivation)", Variant::Shipped, true, {5, 4}, {5, 4}, true},
            {"exact b (closed form)", Variant::Exact, true, {0, 0}, {0, 0}, false},
            {"double, f32 samples, order 2", Variant::Derived, true, {3, 2}, {3, 2}, false},
            {"double, f32 samples, order 4", Variant::Derived, true, {5, 4}, {5, 4}, false},
            {"double, f32 samples, order 6", Variant::Derived, true, {7, 6}, {7, 6}, false},
            {"double, f32 samples and a, order 4", Variant::Derived, true, {5, 4}, {5, 4}, true},
            {"double, f32 s. and a, J 6, grad a 4", Variant::Derived, true, {7, 6}, {5, 4}, true},
            {"double, f32 s. and a, J 4, grad a 6", Variant::Derived, true, {5, 4}, {7, 6}, true},
            {"double, f32, 9 points exact to 6", Variant::Derived, true, {9, 6}, {9, 6}, false},
            {"double, f32, 11 points exact to 6", Variant::Derived, true, {11, 6}, {11, 6}, false},
            {"double, f32, 13 points exact to 6", Variant::Derived, true, {13, 6}, {13, 6}, false},
            {"double, f32, 11 points exact to 8", Variant::Derived, true, {11, 8}, {11, 8}, false},
            {"double, f64 samples, order 4", Variant::Derived, false, {5, 4}, {5, 4}, false},
            {"double, f64 samples, order 6", Variant::Derived, false, {7, 6}, {7, 6}, false},
        };
        std::printf("%s: the w = b lines' distance to the exact lines, voxels (points within 0.5 voxel; others apart)\n",
                    name.c_str());
        std::printf("%-5s %-36s %28s %28s %9s\n", "N", "b", "cubic p50 / p95 / max", "linear p50 / p95 / max", "elsewhere");
        for (int q = 2; q < argc; ++q) {
            const int n = std::stoi(argv[q]);
            const pv::Grid v = pv::generate(name, {n, n, n});
            const pv::Lattice& L = v.lattice;
            for (const Variant& var : variants) {
                pv::FieldSet fs;
                if (var.how == Variant::Shipped) {
                    fs = pv::deriveFields(v, pv::WChoice::parse("b"));
                } else {
                    pv::Grid bg;
                    if (var.how == Variant::Exact) {
                        bg = pvbench::exactJerk(name, L);
                    } else {
                        const Field vs = sampled(name, L, var.floatSamples);
                        Field a = gradientTimes(vs, vs, var.J);
                        if (var.floatA) a = roundedToFloat(std::move(a));
                        bg = toGrid(gradientTimes(a, vs, var.A));
                    }
                    fs = pv::deriveFields(v, pv::WChoice::parse("diagnosis-b"), &bg);
                }
                const pvbench::LineAccuracy c = pvbench::lineAccuracy(fs, exact, true);
                const pvbench::LineAccuracy l = pvbench::lineAccuracy(fs, exact, false);
                std::printf("%-5d %-36s %8.5f / %7.5f / %7.5f %8.5f / %7.5f / %7.5f %9zu\n", n, var.label.c_str(),
                            c.p50, c.p95, c.max, l.p50, l.p95, l.max, c.elsewhere);
                std::fflush(stdout);
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bline-diagnosis: %s\n", e.what());
        return 1;
    }
    return 0;
}
