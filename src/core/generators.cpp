// The analytic fields of DESIGN.md section 3 (Stuart, moving center, Crawfis tornado, ABC, Borromean rings) and a
// Burgers vortex, whose coreline runs through a stagnation point.
#include "core/generators.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "core/error.h"

namespace pv {

namespace {

const double kPi = 3.14159265358979323846;

Vec3d stuart(const Vec3d& p) {
    double x = p[0], y = p[1], t = p[2];
    double D = 4 * std::cosh(y) - std::cos(x - t);
    return {(4 * std::sinh(y) + 4 * std::cosh(y) - std::cos(x - t)) / D, -std::sin(x - t) / D, 1.0};
}

Vec3d movingCenter(const Vec3d& p) {
    double x = p[0], y = p[1], t = p[2];
    return {-y + t / 2 - 1, x + t / 2 - 1, 1.0};
}

// After Crawfis' tornadoSrc.c.
Vec3d tornado(const Vec3d& p, double time) {
    double x = p[0], y = p[1], z = p[2];
    double xc = 0.5 + 0.1 * std::sin(0.04 * time + 10.0 * z);
    double yc = 0.5 + 0.1 * std::cos(0.03 * time + 3.0 * z);
    double r = 0.1 + 0.4 * z * z + 0.1 * z * std::sin(8.0 * z);
    double r2 = 0.2 + 0.1 * z;
    double d = std::hypot(x - xc, y - yc);
    double s = std::abs(r - d);
    s = (s > r2) ? 0.8 - s : 1.0;
    double z0 = std::max(0.0, 0.1 * (0.1 - d * z));
    double dp = std::sqrt(d * d + z0 * z0);
    s = (r + r2 - dp) * s / (dp + 1e-11) / (1.0 + z);
    return {s * (y - yc) + 0.1 * (x - xc), -s * (x - xc) + 0.1 * (y - yc), s * z0};
}

Vec3d abc(const Vec3d& p) {
    const double A = std::sqrt(3.0), B = std::sqrt(2.0), C = 1.0;
    return {A * std::sin(p[2]) + C * std::cos(p[1]), B * std::sin(p[0]) + A * std::cos(p[2]),
            C * std::sin(p[1]) + B * std::cos(p[0])};
}

// One elliptic flux tube's spine: position and derivative at parameter s.
struct Ring {
    int major, minor;  // axes carrying the 2.5 and the 1.0 semi-axis
    Vec3d at(double s) const {
        Vec3d r{0, 0, 0};
        r[major] = 2.5 * std::sin(s);
        r[minor] = std::cos(s);
        return r;
    }
    Vec3d tangent(double s) const {
        Vec3d r{0, 0, 0};
        r[major] = 2.5 * std::cos(s);
        r[minor] = -std::sin(s);
        return r;
    }
};

// Three mutually orthogonal elliptic tubes (after Candelaresi & Brandenburg): the field follows the nearest
// spine tangent with a tanh profile of width 0.6 and a small twist about the spine.
Vec3d borromean(const Vec3d& p) {
    static const Ring rings[3] = {{0, 1}, {2, 0}, {1, 2}};
    Vec3d out{0, 0, 0};
    for (const Ring& ring : rings) {
        // Nearest spine point: a coarse scan, then Newton on d/ds |p - R(s)|^2.
        double best = 1e300, s = 0;
        for (int n = 0; n < 48; ++n) {
            double sn = 2 * kPi * n / 48;
            Vec3d r = ring.at(sn);
            double d2 = 0;
            for (int a = 0; a < 3; ++a) d2 += (p[a] - r[a]) * (p[a] - r[a]);
            if (d2 < best) { best = d2; s = sn; }
        }
        for (int it = 0; it < 6; ++it) {
            Vec3d r = ring.at(s), t = ring.tangent(s);
            Vec3d tt{0, 0, 0};
            tt[ring.major] = -2.5 * std::sin(s);
            tt[ring.minor] = -std::cos(s);
            double g = 0, h = 0;
            for (int a = 0; a < 3; ++a) {
                g += (r[a] - p[a]) * t[a];
                h += t[a] * t[a] + (r[a] - p[a]) * tt[a];
            }
            if (h <= 0) break;
            s -= g / h;
        }
        Vec3d r = ring.at(s), t = ring.tangent(s);
        double d2 = 0, tn = 0;
        for (int a = 0; a < 3; ++a) { d2 += (p[a] - r[a]) * (p[a] - r[a]); tn += t[a] * t[a]; }
        double d = std::sqrt(d2);
        tn = std::sqrt(tn);
        double prof = 0.5 * (1.0 - std::tanh((d - 0.6) / 0.15));
        Vec3d off{p[0] - r[0], p[1] - r[1], p[2] - r[2]};
        Vec3d tw{t[1] * off[2] - t[2] * off[1], t[2] * off[0] - t[0] * off[2], t[0] * off[1] - t[1] * off[0]};
        for (int a = 0; a < 3; ++a) out[a] += prof * (t[a] / tn + 0.3 * tw[a] / tn);
    }
    return out;
}

// The Burgers vortex: axial strain alpha = 1 (inflow v_r = -r/2, outflow v_z = z) and swirl of circulation
// 2 pi * 0.18 in a Gaussian core of radius 0.3, so the solid-body rate on the axis is 0.18 / 0.3^2 = 2. Its axis
// x = y = 0 is a vortex coreline (v || a there), and v = 0 at the origin: a critical point on the line, where w = a
// and w = b vanish too.
Vec3d burgers(const Vec3d& p) {
    const double strain = 1.0, circ = 0.18, core = 0.3;
    double x = p[0], y = p[1], z = p[2];
    double u = (x * x + y * y) / (core * core);
    // (1 - exp(-u)) / u without cancellation near the axis.
    double g = circ / (core * core) * (u > 0 ? -std::expm1(-u) / u : 1.0);
    return {-0.5 * strain * x - g * y, -0.5 * strain * y + g * x, strain * z};
}

// A compact vortex in a uniform stream, with weak smooth modes beside it: the strength criterion's test (README,
// "Lines are features"). The vortex, v_theta = A r exp(-r^2 / rc^2) about the x axis, carries no circulation
// beyond its core, so it stays compact; its line runs along the axis with |J| ~ 2A. The modes are three plane
// waves (divergence-free, oblique wave vectors of length k, amplitudes 1% of the stream), so their PV lines are
// generic curves, none crossing another, with |J| ~ 0.01 k between 0 and sqrt 3 times that: on [-1, 1]^3 around
// the rate of --min-strength 0.1 (0.1 rms|v| / 2), above it along some stretches of a line and below it along
// others. Such lines are what a threshold must drop whole instead of cutting up.
Vec3d weakModes(const Vec3d& p) {
    const double A = 2.0, rc = 0.12, k = 5.0, eps = 0.01;
    // Unit wave directions n and amplitudes e perpendicular to them, with phases.
    static const double n[3][3] = {{0.48, 0.6, 0.64}, {0.6, -0.64, 0.48}, {-0.64, 0.48, 0.6}};
    static const double e[3][3] = {{-0.740, 0.669, -0.072}, {-0.669, -0.072, 0.740}, {0.654, 0.751, 0.097}};
    static const double phase[3] = {0.3, 1.7, 2.9};
    const double y = p[1], z = p[2];
    const double g = A * std::exp(-(y * y + z * z) / (rc * rc));
    Vec3d v{1.0, -g * z, g * y};
    for (int q = 0; q < 3; ++q) {
        const double s = std::sin(k * (n[q][0] * p[0] + n[q][1] * p[1] + n[q][2] * p[2]) + phase[q]);
        for (int a = 0; a < 3; ++a) v[a] += eps * e[q][a] * s;
    }
    return v;
}

}  // namespace

const std::vector<GeneratorInfo>& generators() {
    static const std::vector<GeneratorInfo> list = {
        {"stuart", "translating Stuart vortex in 2D space-time (x, y, t)", {128, 128, 128}, {-6, -2, 1}, {3, 2, 3}},
        {"moving-center", "moving center in 2D space-time: one straight PV line", {64, 64, 64}, {-2, -2, 0}, {2, 2, 4}},
        {"tornado", "Crawfis' tornado on the unit cube", {128, 128, 128}, {0, 0, 0}, {1, 1, 1}},
        {"abc", "ABC flow, A=sqrt3 B=sqrt2 C=1: dense PV lines", {128, 128, 128}, {0, 0, 0}, {2 * kPi, 2 * kPi, 2 * kPi}},
        {"borromean", "Borromean rings of three elliptic flux tubes", {128, 128, 128}, {-kPi, -kPi, -kPi}, {kPi, kPi, kPi}},
        {"burgers", "Burgers vortex: a coreline through a stagnation point", {64, 64, 64}, {-1, -1, -1}, {1, 1, 1}},
        {"weak-modes", "a compact vortex in a uniform stream beside weak (1%) smooth modes", {64, 64, 64}, {-1, -1, -1}, {1, 1, 1}},
    };
    return list;
}

const GeneratorInfo* findGenerator(const std::string& name) {
    for (const auto& g : generators())
        if (g.name == name) return &g;
    return nullptr;
}

Vec3d evaluate(const std::string& name, const Vec3d& x, double time) {
    if (name == "stuart") return stuart(x);
    if (name == "moving-center") return movingCenter(x);
    if (name == "tornado") return tornado(x, time);
    if (name == "abc") return abc(x);
    if (name == "borromean") return borromean(x);
    if (name == "burgers") return burgers(x);
    if (name == "weak-modes") return weakModes(x);
    throw Error("unknown data set '" + name + "'");
}

Lattice generatorLattice(const std::string& name, Dims dims) {
    const GeneratorInfo* info = findGenerator(name);
    if (!info) throw Error("unknown data set '" + name + "'");
    if (dims[0] == 0 && dims[1] == 0 && dims[2] == 0) dims = info->defaultDims;
    for (int a = 0; a < 3; ++a)
        if (dims[a] < 2) throw Error("dims must be at least 2 in every axis");
    Lattice L;
    L.dims = dims;
    L.origin = info->lo;
    for (int a = 0; a < 3; ++a) L.spacing[a] = (info->hi[a] - info->lo[a]) / (dims[a] - 1);
    return L;
}

Grid generate(const std::string& name, Dims dims, double time) {
    const Lattice L = generatorLattice(name, dims);
    dims = L.dims;
    checkDims(dims, 3);
    Grid g(L, 3);
    tbb::parallel_for(tbb::blocked_range<int>(0, dims[2]), [&](const tbb::blocked_range<int>& r) {
        for (int k = r.begin(); k != r.end(); ++k)
            for (int j = 0; j < dims[1]; ++j)
                for (int i = 0; i < dims[0]; ++i) {
                    Vec3d v = evaluate(name, L.world(i, j, k), time);
                    float* o = g.at(i, j, k);
                    for (int a = 0; a < 3; ++a) o[a] = float(v[a]);
                }
    });
    return g;
}

}  // namespace pv
