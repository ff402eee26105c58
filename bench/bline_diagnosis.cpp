// Where the w = b lines' error comes from: explicit lines for b derived several ways, against the exact lines.
//
// Each variant hands pvcast a b field as a user's w (what `pvcast extract --w FILE` does) except "pvcast", which is
// the shipped derivation: the exact b of the closed-form v, b derived in double precision from the float32 samples
// or from double samples, with difference stencils of order 2, 4 or 6. Which variant reaches p95 <= 0.01 voxel
// tells whether the error is the stencil, the arithmetic or the samples' precision (issue 22 item 6).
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

// Weights of the first derivative at offset 0 from the nodes at `offsets` (exact for polynomials of degree
// offsets.size() - 1): the Vandermonde system solved in long double.
std::vector<double> firstDerivativeWeights(const std::vector<int>& offsets) {
    const int m = int(offsets.size());
    std::vector<long double> A(std::size_t(m * (m + 1)));
    for (int r = 0; r < m; ++r) {
        for (int c = 0; c < m; ++c) A[std::size_t(r * (m + 1) + c)] = std::pow((long double)offsets[std::size_t(c)], r);
        A[std::size_t(r * (m + 1) + m)] = r == 1 ? 1 : 0;
    }
    for (int c = 0; c < m; ++c) {
        int p = c;
        for (int r = c + 1; r < m; ++r)
            if (std::fabs(A[std::size_t(r * (m + 1) + c)]) > std::fabs(A[std::size_t(p * (m + 1) + c)])) p = r;
        for (int k = 0; k <= m; ++k) std::swap(A[std::size_t(c * (m + 1) + k)], A[std::size_t(p * (m + 1) + k)]);
        for (int r = 0; r < m; ++r) {
            if (r == c) continue;
            const long double f = A[std::size_t(r * (m + 1) + c)] / A[std::size_t(c * (m + 1) + c)];
            for (int k = c; k <= m; ++k) A[std::size_t(r * (m + 1) + k)] -= f * A[std::size_t(c * (m + 1) + k)];
        }
    }
    std::vector<double> w(static_cast<std::size_t>(m));
    for (int c = 0; c < m; ++c) w[std::size_t(c)] = double(A[std::size_t(c * (m + 1) + m)] / A[std::size_t(c * (m + 1) + c)]);
    return w;
}

// x rounded to float32. Through a volatile float: GCC 12 at -O2 dropped the plain double(float(x)) round trip
// here (checked: -O0 rounded, -O2 did not), which made "float32 samples" silently double ones.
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

// (grad u) x per node, the derivatives by difference stencils of `order` nodes + 1 (centred inside, the window
// shifted inward at the borders, as pvcast's own fourth-order forms), in double.
Field gradientTimes(const Field& u, const Field& x, int order) {
    Field r{u.L, std::vector<double>(u.d.size(), 0.0)};
    const pv::Dims n = u.L.dims;
    for (int axis = 0; axis < 3; ++axis) {
        const int m = order + 1;
        std::vector<std::vector<double>> weights(std::size_t(n[axis]));
        std::vector<int> start(std::size_t(n[axis]));
        for (int i = 0; i < n[axis]; ++i) {
            int s = std::clamp(i - order / 2, 0, n[axis] - m);
            std::vector<int> off;
            for (int q = 0; q < m; ++q) off.push_back(s + q - i);
            weights[std::size_t(i)] = firstDerivativeWeights(off);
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
    int orderJ, orderA;  // the stencils' orders for J (a = J v) and for grad a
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
            {"pvcast (its own derivation)", Variant::Shipped, true, 4, 4, true},
            {"exact b (closed form)", Variant::Exact, true, 0, 0, false},
            {"double, f32 samples, order 2", Variant::Derived, true, 2, 2, false},
            {"double, f32 samples, order 4", Variant::Derived, true, 4, 4, false},
            {"double, f32 samples, order 6", Variant::Derived, true, 6, 6, false},
            {"double, f32 samples and a, order 4", Variant::Derived, true, 4, 4, true},
            {"double, f32 s. and a, J 6, grad a 4", Variant::Derived, true, 6, 4, true},
            {"double, f32 s. and a, J 4, grad a 6", Variant::Derived, true, 4, 6, true},
            {"double, f64 samples, order 4", Variant::Derived, false, 4, 4, false},
            {"double, f64 samples, order 6", Variant::Derived, false, 6, 6, false},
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
                        Field a = gradientTimes(vs, vs, var.orderJ);
                        if (var.floatA) a = roundedToFloat(std::move(a));
                        bg = toGrid(gradientTimes(a, vs, var.orderA));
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
