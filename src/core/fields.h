// Derived fields by finite differences: J, a = Jv, b = (grad a) v, vorticity and swirling strength.
#pragma once
#include <cstdint>
#include <string>

#include "core/grid.h"
#include "core/jacobian_rows.h"

namespace pv {

// J_ij = dv_i/dx_j per node, 9 components row-major: fourth-order central differences, one-sided at the borders.
Grid jacobian(const Grid& v);

// The matrix-vector product M v per node, for a 9-component M and a 3-component v.
Grid multiply(const Grid& m, const Grid& v);

// |curl v| from a Jacobian.
Grid vorticityMagnitude(const Grid& J);

// |Im lambda| of J's complex eigenvalue pair, 0 where all are real (the kernel's own classification).
Grid swirlingStrength(const Grid& J);

// Sum of squares of every component in z-slice k: the building block of the residual scale fScale.
double sliceSumSquares(const Grid& g, int k);
// The same sum over n floats, in order: what the converter adds up per streamed plane. Non-finite values (the
// marks of nodes that are no fluid) add nothing.
double sumSquares(const float* p, std::size_t n);
// The nodes of `nodes` (components floats each) that hold flow: those whose first value is finite. The rms norms
// divide by these, so a solid does not dilute them.
std::uint64_t fluidNodes(const float* p, std::size_t nodes, int components);

// Which second field w the PV problem v || w uses. Material is the material (total) derivative of v, the unsteady
// acceleration Da = dv/dt + Jv (Fuchs et al. 2008): its second field is dv/dt, which a time series supplies.
// Liutex is the Liutex core line (core/liutex.h): its pair is (R, grad |R|), so R takes v's place; it is derived from
// the whole field in memory (deriveFields), never streamed.
struct WChoice {
    enum Kind { Acceleration, Jerk, File, Material, Liutex } kind = Acceleration;
    std::string path;  // for File
    static WChoice parse(const std::string& s);  // "a", "b", "Da", "liutex" or a path
    std::string name() const;
    // Whether w is derived from a second field read beside v: the user's w, or dv/dt for Da.
    bool readsSecond() const { return kind == File || kind == Material; }
};

// Normalisation: before anything multiplies them, v (and a user's w) are divided by unitOf(their rms), a power of two
// near their own scale, so the stored fields have an rms in [0.5, 1) and v x w, a = Jv and b = (grad a) v stay
// within float32's range for every c v that float32 holds (at |v| ~ 1e15 v x a overflowed, at 1e-15 it vanished).
// Lines depend on the directions of v and w only, so they do not change; a power of two scales every float
// exactly, so v and 2^k v store the same bits. What has units of J (swirling strength, vorticity) is reported in the
// input's units by multiplying with the velocity unit (FieldSet::vUnit, the container's vUnit).
//
// 2^e for rms = m 2^e with m in [0.5, 1); 1 for 0, NaN or Inf (a zero field, or one the callers refuse anyway).
double unitOf(double rms);
// Divides n floats by `unit`, a power of two (exact, unless a value falls below float's normal range).
void divideByUnit(float* p, std::size_t n, double unit);

// Everything the kernel reads: v, w, the context scalar (vorticity magnitude) and the data's own scales, all of the
// normalised fields (see unitOf).
struct FieldSet {
    Grid v;
    Grid w;
    Grid context;
    double fScale = 1;  // rms|v| * rms|w|: the unit of the relative residuals
    double vScale = 1;  // rms|v|: with the domain's extent, the unit of the strength criterion
    double contextMax = 1;   // the context scalar's peak
    double contextHigh = 1;  // its kContextQuantile quantile over the fluid nodes: the transfer function's default top
    double contextFill = 0;  // the mean of min(context / contextHigh, 1)^2 over them: sets the default opacity
    double vUnit = 1;   // the input's v is the stored v times vUnit (a power of two): swirl and vorticity times vUnit
    double wUnit = 1;   // and its w the stored w times wUnit (vUnit^2 for a and Da, vUnit^3 for b, its own for a file)
};

// The unit of w for a normalised v of unit vUnit: a = Jv and Da = dv/dt + Jv scale as v^2, b = (grad a) v as v^3;
// a file's is its own.
double wUnitOf(WChoice::Kind kind, double vUnit, double fileUnit);
// What the second field read beside v is divided by: a user's w by its own unit (fileUnit, unitOf of its rms);
// dv/dt for w = Da by vUnit^2, because Jv of the normalised v is Jv / vUnit^2: the sum is then Da / vUnit^2, whose
// directions are Da's (dv/dt divided by vUnit alone would weigh the two terms differently and move the lines).
double secondUnitOf(WChoice::Kind kind, double vUnit, double fileUnit);

// The strength criterion (README, "Strength"): a line is kept where |J|_F >= minStrength * rms|v| / L, L the
// lattice's largest extent. The threshold is a rate that scales with v, so the criterion itself has no units:
// v and c v keep the same lines. minStrength 0 keeps every line. The default removes the lines of nearly uniform
// flow, where a = Jv almost vanishes and v || a holds by rounding.
constexpr double kDefaultMinStrength = 0.1;
float strengthRate(double minStrength, double vScale, const Lattice& L);
// The criterion's hysteresis (core/cell_components.h): a line's cells are kept down to the rate, but only when some
// of them reach kStrongFactor times it. A weak line, one that only hovers about the threshold, is dropped whole
// instead of breaking into the pieces where it passes.
constexpr float kStrongFactor = 2.0f;

// w, vorticity magnitude and (optionally) swirling strength of v, without the whole-grid statistics.
struct Derived {
    Grid w, context, swirl;
};
Derived deriveLocal(const Grid& v, const WChoice& w, const Grid* userW, bool withSwirl);

// The derived fields of nodes [i0, i1) of row (j, k), one row at a time: the one derivation code the dense path
// and the streaming converter share, so their values agree to the bit. `second` holds a = Jv for w = b, the
// user's w for w = file and dv/dt for w = Da (unused for w = a); it and v must hold every node the stencils read. Writes 3 floats per
// node to w; context and swirl (1 per node) may be null.
void deriveRow(const FieldBox& v, const FieldBox* second, WChoice::Kind kind, const Vec3d& spacing, int j, int k,
               int i0, int i1, float* w, float* context, float* swirl);

// Builds the field set for v with w = a, w = b or `userW` (which must sit on v's lattice), normalised (unitOf); for
// w = liutex that of the Liutex pair (R, grad |R|) of v.
FieldSet deriveFields(Grid v, const WChoice& w, const Grid* userW = nullptr);

}  // namespace pv
