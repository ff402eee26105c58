// The optimal local reference frame per node: box sums of per-node products (separable running sums, z plane by
// plane), the 12 × 12 normal equations assembled from them, solved with Jacobi scaling, and the observed flow.
#include "core/observer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/cancel.h"
#include "core/error.h"
#include "core/fields.h"

namespace pv {

namespace {

// 3 × 3 matrices, row-major, in double: the blocks of the normal equations.
struct M3 {
    double m[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    double& operator()(int r, int c) { return m[r * 3 + c]; }
    double operator()(int r, int c) const { return m[r * 3 + c]; }
};
M3 mul(const M3& a, const M3& b) {
    M3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
    return r;
}
M3 tr(const M3& a) {
    M3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) = a(j, i);
    return r;
}
M3 scaled(const M3& a, double s) {
    M3 r;
    for (int i = 0; i < 9; ++i) r.m[i] = a.m[i] * s;
    return r;
}
// [x]×, the matrix of y -> x × y.
M3 skew(double x0, double x1, double x2) {
    M3 r;
    r(0, 1) = -x2, r(0, 2) = x1, r(1, 0) = x2, r(1, 2) = -x0, r(2, 0) = -x1, r(2, 1) = x0;
    return r;
}
M3 axisSkew(int k) { return skew(k == 0, k == 1, k == 2); }
M3 sym(const double* s) {  // 00 01 02 11 12 22
    M3 r;
    r(0, 0) = s[0], r(0, 1) = r(1, 0) = s[1], r(0, 2) = r(2, 0) = s[2], r(1, 1) = s[3], r(1, 2) = r(2, 1) = s[4],
    r(2, 2) = s[5];
    return r;
}
M3 full(const double* s) {
    M3 r;
    for (int i = 0; i < 9; ++i) r.m[i] = s[i];
    return r;
}

// The per-node quantities whose box sums make the normal equations (their order is the channel layout):
// JᵀJ (6, symmetric), [v]×ᵀJ (9), J (9), [v]×ᵀ[v]× (6), v (3), 1, Jᵀv_t (3), [v]×ᵀv_t (3), v_t (3).
enum : int { kJtJ = 0, kVJ = 6, kJ = 15, kVV = 24, kV = 30, kOne = 33, kJtVt = 34, kVxVt = 37, kVt = 40, kBase = 43 };
// Those weighted by z_k (first moments) and by z_k z_l (second moments).
const int kFirst[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                      17, 18, 19, 20, 21, 22, 23, 30, 31, 32, 33, 34, 35, 36, 40, 41, 42};
const int kSecond[] = {0, 1, 2, 3, 4, 5, 15, 16, 17, 18, 19, 20, 21, 22, 23, 33};
constexpr int kNFirst = int(sizeof kFirst / sizeof kFirst[0]);    // 34
constexpr int kNSecond = int(sizeof kSecond / sizeof kSecond[0]);  // 16
constexpr int kPairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
constexpr int kChannels = kBase + 3 * kNFirst + 6 * kNSecond;  // 241
int pairIndex(int k, int l) {
    if (k > l) std::swap(k, l);
    return k == 0 ? l : k == 1 ? 2 + l : 5;
}
// Position of the first-moment block of quantity q (an index into kFirst's list) for axis k, and the like.
int firstChannel(int k, int f) { return kBase + k * kNFirst + f; }
int secondChannel(int pair, int f) { return kBase + 3 * kNFirst + pair * kNSecond + f; }

// The zeroth-moment quantities of one node.
void nodeQuantities(const float* v, const float* J, const float* vt, double q[kBase]) {
    const M3 j = [&] {
        M3 r;
        for (int i = 0; i < 9; ++i) r.m[i] = J[i];
        return r;
    }();
    const M3 vx = skew(v[0], v[1], v[2]);
    const M3 jtj = mul(tr(j), j), vj = mul(tr(vx), j), vv = mul(tr(vx), vx);
    const int s[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    for (int p = 0; p < 6; ++p) q[kJtJ + p] = jtj(s[p][0], s[p][1]), q[kVV + p] = vv(s[p][0], s[p][1]);
    for (int i = 0; i < 9; ++i) q[kVJ + i] = vj.m[i], q[kJ + i] = J[i];
    for (int c = 0; c < 3; ++c) {
        q[kV + c] = v[c];
        q[kVt + c] = vt[c];
        q[kJtVt + c] = double(J[c]) * vt[0] + double(J[3 + c]) * vt[1] + double(J[6 + c]) * vt[2];
        q[kVxVt + c] = vx(0, c) * vt[0] + vx(1, c) * vt[1] + vx(2, c) * vt[2];
    }
    q[kOne] = 1;
}

// Every channel of one node at world offset xi from the lattice's origin.
void nodeChannels(const float* v, const float* J, const float* vt, const double xi[3], double* ch) {
    nodeQuantities(v, J, vt, ch);
    for (int k = 0; k < 3; ++k)
        for (int f = 0; f < kNFirst; ++f) ch[firstChannel(k, f)] = xi[k] * ch[kFirst[f]];
    for (int p = 0; p < 6; ++p) {
        const double w = xi[kPairs[p][0]] * xi[kPairs[p][1]];
        for (int f = 0; f < kNSecond; ++f) ch[secondChannel(p, f)] = w * ch[kSecond[f]];
    }
}

// Sums about the node's own position x: Σ Q, Σ z_k Q and Σ z_k z_l Q with z = ξ − x, from the box sums of the
// channels (which use ξ, the offset from the origin).
struct CentredSums {
    double s0[kBase];
    double s1[3][kNFirst];
    double s2[6][kNSecond];
};
void centre(const double* box, const double x[3], CentredSums& c) {
    std::copy(box, box + kBase, c.s0);
    for (int k = 0; k < 3; ++k)
        for (int f = 0; f < kNFirst; ++f) c.s1[k][f] = box[firstChannel(k, f)] - x[k] * box[kFirst[f]];
    for (int p = 0; p < 6; ++p) {
        const int k = kPairs[p][0], l = kPairs[p][1];
        for (int f = 0; f < kNSecond; ++f) {
            // f indexes kSecond; the same quantity's first moments sit at its index in kFirst.
            const int q = kSecond[f];
            const int fi = int(std::find(kFirst, kFirst + kNFirst, q) - kFirst);
            c.s2[p][f] = box[secondChannel(p, f)] - x[k] * box[firstChannel(l, fi)] - x[l] * box[firstChannel(k, fi)] +
                         x[k] * x[l] * box[q];
        }
    }
}

// Block (X, Y) of A, X, Y in {C, W, CD, WD} = {c, w, ċ, ẇ}.
enum { C = 0, W = 1, CD = 2, WD = 3 };
struct Normal {
    double A[144] = {};
    double b[12] = {};
    void add(int X, int Y, const M3& m) {
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) A[(3 * X + r) * 12 + 3 * Y + c] += m(r, c);
    }
    // m to block (X, Y) and mᵀ to (Y, X): the two halves of a symmetric term.
    void addPair(int X, int Y, const M3& m) {
        add(X, Y, m);
        add(Y, X, tr(m));
    }
    void addB(int X, double x0, double x1, double x2) { b[3 * X] += x0, b[3 * X + 1] += x1, b[3 * X + 2] += x2; }
};

// The normal equations from centred sums (see the header: M(z) = M0 + Σ z_k M_k with M0 = [J, [v]×, −I, 0] and
// M_k = [0, −J E_k, 0, E_k], E_k = [e_k]×; A = Σ M(z)ᵀ M(z), b = −Σ M(z)ᵀ v_t).
void assemble(const CentredSums& s, Normal& n) {
    const double* s0 = s.s0;
    // Σ M0ᵀ M0
    n.add(C, C, sym(s0 + kJtJ));
    n.addPair(C, W, tr(full(s0 + kVJ)));
    n.addPair(C, CD, scaled(tr(full(s0 + kJ)), -1));
    n.add(W, W, sym(s0 + kVV));
    n.addPair(W, CD, skew(s0[kV], s0[kV + 1], s0[kV + 2]));
    M3 eye;
    eye(0, 0) = eye(1, 1) = eye(2, 2) = 1;
    n.add(CD, CD, scaled(eye, s0[kOne]));
    // Σ z_k (M0ᵀ M_k + M_kᵀ M0); the first-moment quantities in kFirst's order: JᵀJ 0-5, [v]×ᵀJ 6-14, J 15-23,
    // v 24-26, 1 27, Jᵀv_t 28-30, v_t 31-33.
    for (int k = 0; k < 3; ++k) {
        const double* f = s.s1[k];
        const M3 E = axisSkew(k), jtj = sym(f), vj = full(f + 6), j = full(f + 15);
        const M3 vx = skew(f[24], f[25], f[26]);
        n.addPair(C, W, scaled(mul(jtj, E), -1));
        n.addPair(C, WD, mul(tr(j), E));
        n.addPair(W, W, scaled(mul(vj, E), -1));
        n.addPair(W, WD, mul(tr(vx), E));
        n.addPair(CD, W, mul(j, E));
        n.addPair(CD, WD, scaled(E, -f[27]));
        // b: −Σ z_k M_kᵀ v_t, with M_kᵀ v_t = (−E_kᵀ Jᵀ v_t, E_kᵀ v_t) in the w and ẇ rows.
        const M3 Et = tr(E);
        const double jv[3] = {f[28], f[29], f[30]}, vt[3] = {f[31], f[32], f[33]};
        n.addB(W, Et(0, 0) * jv[0] + Et(0, 1) * jv[1] + Et(0, 2) * jv[2], Et(1, 0) * jv[0] + Et(1, 1) * jv[1] + Et(1, 2) * jv[2],
               Et(2, 0) * jv[0] + Et(2, 1) * jv[1] + Et(2, 2) * jv[2]);
        n.addB(WD, -(Et(0, 0) * vt[0] + Et(0, 1) * vt[1] + Et(0, 2) * vt[2]),
               -(Et(1, 0) * vt[0] + Et(1, 1) * vt[1] + Et(1, 2) * vt[2]),
               -(Et(2, 0) * vt[0] + Et(2, 1) * vt[1] + Et(2, 2) * vt[2]));
    }
    // Σ z_k z_l M_kᵀ M_l; second-moment quantities in kSecond's order: JᵀJ 0-5, J 6-14, 1 15.
    for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
            const double* f = s.s2[pairIndex(k, l)];
            const M3 Ek = tr(axisSkew(k)), El = axisSkew(l);
            const M3 jtj = sym(f), j = full(f + 6);
            n.add(W, W, mul(mul(Ek, jtj), El));
            n.add(W, WD, scaled(mul(mul(Ek, tr(j)), El), -1));
            n.add(WD, W, scaled(mul(mul(Ek, j), El), -1));
            n.add(WD, WD, scaled(mul(Ek, El), f[15]));
        }
    // −Σ M0ᵀ v_t = (−Jᵀv_t, −[v]×ᵀv_t, v_t, 0)
    n.addB(C, -s0[kJtVt], -s0[kJtVt + 1], -s0[kJtVt + 2]);
    n.addB(W, -s0[kVxVt], -s0[kVxVt + 1], -s0[kVxVt + 2]);
    n.addB(CD, s0[kVt], s0[kVt + 1], s0[kVt + 2]);
}

// Solves A p = b after Jacobi scaling (the unknowns have different units), with a relative ridge so that directions
// the neighbourhood cannot see (translation in uniform flow) stay 0 instead of blowing up.
void solve(const double A[144], const double b[12], double p[12]) {
    double d[12], L[144], y[12];
    for (int i = 0; i < 12; ++i) d[i] = A[i * 13] > 0 ? 1 / std::sqrt(A[i * 13]) : 0;
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j) L[i * 12 + j] = A[i * 12 + j] * d[i] * d[j] + (i == j ? 1e-10 : 0);
    // Cholesky, lower triangle in place.
    for (int j = 0; j < 12; ++j) {
        double s = L[j * 13];
        for (int k = 0; k < j; ++k) s -= L[j * 12 + k] * L[j * 12 + k];
        L[j * 13] = std::sqrt(std::max(s, 1e-300));
        for (int i = j + 1; i < 12; ++i) {
            double t = L[i * 12 + j];
            for (int k = 0; k < j; ++k) t -= L[i * 12 + k] * L[j * 12 + k];
            L[i * 12 + j] = t / L[j * 13];
        }
    }
    for (int i = 0; i < 12; ++i) {
        double t = b[i] * d[i];
        for (int k = 0; k < i; ++k) t -= L[i * 12 + k] * y[k];
        y[i] = t / L[i * 13];
    }
    for (int i = 11; i >= 0; --i) {
        double t = y[i];
        for (int k = i + 1; k < 12; ++k) t -= L[k * 12 + i] * p[k];
        p[i] = t / L[i * 13];
    }
    for (int i = 0; i < 12; ++i) p[i] *= d[i];
}

// ṽ and w̃ at one node from its optimal observer p = (c, w, ċ, ẇ).
void observed(const float* v, const float* J, const float* vt, const double p[12], float* ov, float* ow) {
    const double* c = p;
    const double* w = p + 3;
    const double* cd = p + 6;
    double tv[3], tvt[3], Jt[9];
    for (int a = 0; a < 3; ++a) tv[a] = v[a] - c[a];
    // J̃ = J − [w]×
    const M3 wx = skew(w[0], w[1], w[2]);
    for (int i = 0; i < 9; ++i) Jt[i] = J[i] - wx.m[i];
    // ṽ_t = v_t + J c − w × v − ċ
    const double wxv[3] = {w[1] * v[2] - w[2] * v[1], w[2] * v[0] - w[0] * v[2], w[0] * v[1] - w[1] * v[0]};
    for (int a = 0; a < 3; ++a)
        tvt[a] = vt[a] + J[3 * a] * c[0] + J[3 * a + 1] * c[1] + J[3 * a + 2] * c[2] - wxv[a] - cd[a];
    for (int a = 0; a < 3; ++a) {
        ov[a] = float(tv[a]);
        ow[a] = float(tvt[a] + Jt[3 * a] * tv[0] + Jt[3 * a + 1] * tv[1] + Jt[3 * a + 2] * tv[2]);
    }
}

// Box sums of every channel over [i−R, i+R] × [j−R, j+R] in plane k (clipped), per node of the plane.
void planeBoxSums(const Grid& v, const Grid& J, const Grid& vt, int k, int R, std::vector<double>& out) {
    const Dims& n = v.dims();
    const Vec3d& h = v.lattice.spacing;
    const std::size_t nx = std::size_t(n[0]), ny = std::size_t(n[1]);
    std::vector<double> rows(nx * ny * kChannels);
    out.assign(nx * ny * kChannels, 0.0);
    // Along x: the channels of each node, then a running window sum per row.
    tbb::parallel_for(tbb::blocked_range<int>(0, n[1]), [&](const tbb::blocked_range<int>& rg) {
        std::vector<double> ch(nx * kChannels);
        for (int j = rg.begin(); j != rg.end(); ++j) {
            for (int i = 0; i < n[0]; ++i) {
                const double xi[3] = {i * h[0], j * h[1], k * h[2]};
                nodeChannels(v.at(i, j, k), J.at(i, j, k), vt.at(i, j, k), xi, &ch[std::size_t(i) * kChannels]);
            }
            double* row = &rows[std::size_t(j) * nx * kChannels];
            for (int c = 0; c < kChannels; ++c) {
                double s = 0;
                for (int i = 0; i <= std::min(R, n[0] - 1); ++i) s += ch[std::size_t(i) * kChannels + c];
                for (int i = 0; i < n[0]; ++i) {
                    row[std::size_t(i) * kChannels + c] = s;
                    if (i + R + 1 < n[0]) s += ch[std::size_t(i + R + 1) * kChannels + c];
                    if (i - R >= 0) s -= ch[std::size_t(i - R) * kChannels + c];
                }
            }
        }
    });
    // Along y: a running window over the row sums.
    tbb::parallel_for(tbb::blocked_range<int>(0, n[0]), [&](const tbb::blocked_range<int>& rg) {
        for (int i = rg.begin(); i != rg.end(); ++i)
            for (int c = 0; c < kChannels; ++c) {
                auto at = [&](int j) { return rows[(std::size_t(j) * nx + std::size_t(i)) * kChannels + c]; };
                double s = 0;
                for (int j = 0; j <= std::min(R, n[1] - 1); ++j) s += at(j);
                for (int j = 0; j < n[1]; ++j) {
                    out[(std::size_t(j) * nx + std::size_t(i)) * kChannels + c] = s;
                    if (j + R + 1 < n[1]) s += at(j + R + 1);
                    if (j - R >= 0) s -= at(j - R);
                }
            }
    });
}

void checkInputs(const Grid& v, const Grid& vt, int radius) {
    if (v.components != 3 || vt.components != 3) throw Error("the optimal observer needs v and dv/dt with 3 components");
    if (!v.lattice.sameAs(vt.lattice)) throw Error("v and dv/dt must lie on one lattice");
    if (radius < 1 || radius > 64) throw Error("--observer-radius must be between 1 and 64 voxels");
}

}  // namespace

void observerNormalEquations(const Grid& v, const Grid& J, const Grid& vt, int radius, int i, int j, int k,
                             double A[144], double b[12]) {
    checkInputs(v, vt, radius);
    const Dims& n = v.dims();
    const Vec3d& h = v.lattice.spacing;
    std::fill(A, A + 144, 0.0);
    std::fill(b, b + 12, 0.0);
    for (int c = std::max(0, k - radius); c <= std::min(n[2] - 1, k + radius); ++c)
        for (int bb = std::max(0, j - radius); bb <= std::min(n[1] - 1, j + radius); ++bb)
            for (int a = std::max(0, i - radius); a <= std::min(n[0] - 1, i + radius); ++a) {
                const float* Jz = J.at(a, bb, c);
                const float* vz = v.at(a, bb, c);
                const float* tz = vt.at(a, bb, c);
                const double z[3] = {(a - i) * h[0], (bb - j) * h[1], (c - k) * h[2]};
                // M(z) = [J, −J[z]× + [v]×, −I, [z]×], 3 × 12
                double M[36] = {};
                const M3 Jm = [&] {
                    M3 r;
                    for (int q = 0; q < 9; ++q) r.m[q] = Jz[q];
                    return r;
                }();
                const M3 zx = skew(z[0], z[1], z[2]), vx = skew(vz[0], vz[1], vz[2]);
                const M3 Jzx = mul(Jm, zx);
                for (int r = 0; r < 3; ++r)
                    for (int q = 0; q < 3; ++q) {
                        M[r * 12 + q] = Jm(r, q);
                        M[r * 12 + 3 + q] = -Jzx(r, q) + vx(r, q);
                        M[r * 12 + 6 + q] = r == q ? -1 : 0;
                        M[r * 12 + 9 + q] = zx(r, q);
                    }
                for (int p = 0; p < 12; ++p) {
                    for (int q = 0; q < 12; ++q)
                        A[p * 12 + q] += M[p] * M[q] + M[12 + p] * M[12 + q] + M[24 + p] * M[24 + q];
                    b[p] -= M[p] * tz[0] + M[12 + p] * tz[1] + M[24 + p] * tz[2];
                }
            }
}

void observerNormalEquationsFromChannels(const Grid& v, const Grid& J, const Grid& vt, int radius, int i, int j, int k,
                                         double A[144], double b[12]) {
    const Dims& n = v.dims();
    const Vec3d& h = v.lattice.spacing;
    std::vector<double> box(kChannels, 0.0), ch(kChannels);
    for (int c = std::max(0, k - radius); c <= std::min(n[2] - 1, k + radius); ++c)
        for (int bb = std::max(0, j - radius); bb <= std::min(n[1] - 1, j + radius); ++bb)
            for (int a = std::max(0, i - radius); a <= std::min(n[0] - 1, i + radius); ++a) {
                const double xi[3] = {a * h[0], bb * h[1], c * h[2]};
                nodeChannels(v.at(a, bb, c), J.at(a, bb, c), vt.at(a, bb, c), xi, ch.data());
                for (int q = 0; q < kChannels; ++q) box[std::size_t(q)] += ch[std::size_t(q)];
            }
    const double x[3] = {i * h[0], j * h[1], k * h[2]};
    CentredSums s;
    centre(box.data(), x, s);
    Normal ne;
    assemble(s, ne);
    std::copy(ne.A, ne.A + 144, A);
    std::copy(ne.b, ne.b + 12, b);
}

void observeNodeDirect(const Grid& v, const Grid& J, const Grid& vt, int radius, int i, int j, int k, float ov[3],
                       float ow[3]) {
    double A[144], b[12], p[12];
    observerNormalEquations(v, J, vt, radius, i, j, k, A, b);
    solve(A, b, p);
    observed(v.at(i, j, k), J.at(i, j, k), vt.at(i, j, k), p, ov, ow);
}

void forEachObserverSystem(const Grid& v, const Grid& vt, int radius, const Grid& J, const ObserverSystemVisitor& visit) {
    checkInputs(v, vt, radius);
    const Dims& n = v.dims();
    const Vec3d& h = v.lattice.spacing;
    const std::size_t plane = std::size_t(n[0]) * std::size_t(n[1]) * kChannels;
    // The window over z: planes k−R .. k+R of the (x, y) box sums, kept as a running sum; a plane leaving the window
    // is computed again rather than kept, so memory holds three planes of sums whatever R is.
    std::vector<double> window(plane, 0.0), p;
    for (int k = 0; k <= std::min(radius, n[2] - 1); ++k) {
        planeBoxSums(v, J, vt, k, radius, p);
        for (std::size_t q = 0; q < plane; ++q) window[q] += p[q];
    }
    for (int k = 0; k < n[2]; ++k) {
        checkCancelled();  // a superseded recompute (the viewer's radius moved on) stops within a plane
        tbb::parallel_for(tbb::blocked_range<int>(0, n[1]), [&](const tbb::blocked_range<int>& rg) {
            CentredSums s;
            for (int j = rg.begin(); j != rg.end(); ++j)
                for (int i = 0; i < n[0]; ++i) {
                    const double x[3] = {i * h[0], j * h[1], k * h[2]};
                    centre(&window[(std::size_t(j) * std::size_t(n[0]) + std::size_t(i)) * kChannels], x, s);
                    Normal ne;
                    assemble(s, ne);
                    visit(i, j, k, ne.A, ne.b);
                }
        });
        if (k + 1 >= n[2]) break;
        if (k + 1 + radius < n[2]) {
            planeBoxSums(v, J, vt, k + 1 + radius, radius, p);
            for (std::size_t q = 0; q < plane; ++q) window[q] += p[q];
        }
        if (k - radius >= 0) {
            planeBoxSums(v, J, vt, k - radius, radius, p);
            for (std::size_t q = 0; q < plane; ++q) window[q] -= p[q];
        }
    }
}

ObservedFlow observeOptimal(const Grid& v, const Grid& vt, int radius) {
    checkInputs(v, vt, radius);
    const Grid J = jacobian(v);
    ObservedFlow out{Grid(v.lattice, 3), Grid(v.lattice, 3)};
    forEachObserverSystem(v, vt, radius, J, [&](int i, int j, int k, const double* A, const double* b) {
        double sol[12];
        solve(A, b, sol);
        observed(v.at(i, j, k), J.at(i, j, k), vt.at(i, j, k), sol, out.v.at(i, j, k), out.w.at(i, j, k));
    });
    return out;
}

}  // namespace pv
