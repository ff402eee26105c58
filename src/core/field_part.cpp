// derivePart: deriveRow over a box, with the whole lattice's stencils, so pieces derive what the whole grid does.
#include "core/field_part.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/error.h"
#include "core/jacobian_rows.h"

namespace pv {

bool NodeBox::contains(const NodeBox& o) const {
    for (int a = 0; a < 3; ++a)
        if (o.lo[a] < lo[a] || o.lo[a] + o.size[a] > lo[a] + size[a]) return false;
    return true;
}

int derivativeReach(WChoice::Kind kind) { return kind == WChoice::Jerk ? 4 : kind == WChoice::File ? 0 : 2; }

NodeBox grow(const NodeBox& box, int n, const Dims& whole) {
    NodeBox g;
    for (int a = 0; a < 3; ++a) {
        g.lo[a] = std::max(0, box.lo[a] - n);
        g.size[a] = std::min(whole[a], box.lo[a] + box.size[a] + n) - g.lo[a];
    }
    return g;
}

namespace {

// The nodes the Jacobian stencils of `box` read (jacobian_rows.h's stencilReach per axis).
NodeBox stencilBox(const NodeBox& box, const Dims& whole) {
    NodeBox r;
    for (int a = 0; a < 3; ++a) {
        int lo, hi;
        stencilReach(box.lo[a], box.lo[a] + box.size[a], whole[a], lo, hi);
        r.lo[a] = lo;
        r.size[a] = hi - lo;
    }
    return r;
}

// deriveRow over every row of `out`, writing 3 floats per node into w (and one into context when given).
void deriveBox(const FieldBox& v, const FieldBox* second, WChoice::Kind kind, const Vec3d& spacing, const NodeBox& out,
               float* w, float* context) {
    const std::size_t row = std::size_t(out.size[0]);
    tbb::parallel_for(0, out.size[2], [&](int dk) {
        for (int dj = 0; dj < out.size[1]; ++dj) {
            std::size_t n = (std::size_t(dk) * std::size_t(out.size[1]) + std::size_t(dj)) * row;
            deriveRow(v, second, kind, spacing, out.lo[1] + dj, out.lo[2] + dk, out.lo[0], out.lo[0] + out.size[0],
                      w + 3 * n, context ? context + n : nullptr, nullptr);
        }
    });
}

}  // namespace

FieldSet derivePart(const Lattice& whole, const float* v, const NodeBox& in, const NodeBox& out, WChoice::Kind kind,
                    const float* userW, bool context, double vUnit, double wUnit) {
    const Dims& n = whole.dims;
    const NodeBox wholeBox{{0, 0, 0}, n};
    if (!wholeBox.contains(in) || !in.contains(out) || out.nodeCount() == 0)
        throw Error("derivePart: the boxes must nest: output in input in the lattice");
    if (kind == WChoice::Liutex) throw Error("w = liutex is derived from the whole field, not part by part");
    if ((kind == WChoice::File || kind == WChoice::Material) && !userW)
        throw Error(kind == WChoice::File ? "derivePart: w = file needs the second field" : "derivePart: w = Da needs dv/dt");
    // v itself is needed on `out`; J (for w = a and the vorticity) on out's stencils; w = b needs a on those, and v
    // on theirs.
    const NodeBox mid = stencilBox(out, n);
    const bool copyW = kind == WChoice::File && !context;  // w as is: no derivative at all
    const NodeBox need = kind == WChoice::Jerk ? stencilBox(mid, n) : copyW ? out : mid;
    if (!in.contains(need))
        throw Error("derivePart: the input box lacks the " + std::to_string(derivativeReach(kind)) +
                    " nodes of stencil reach the derivatives read");
    // Normalised copies of the input box (fields.h): the whole lattice's units, exact powers of two.
    std::vector<float> vn, wn;
    if (vUnit != 1) {
        vn.assign(v, v + 3 * in.nodeCount());
        divideByUnit(vn.data(), vn.size(), vUnit);
        v = vn.data();
    }
    if (userW && wUnit != 1) {
        wn.assign(userW, userW + 3 * in.nodeCount());
        divideByUnit(wn.data(), wn.size(), wUnit);
        userW = wn.data();
    }
    const FieldBox vb{v, in.lo, in.size, n};

    Lattice L = whole;
    L.dims = out.size;
    L.origin = whole.world(out.lo[0], out.lo[1], out.lo[2]);
    FieldSet fs;
    fs.vUnit = vUnit;
    fs.v = Grid(L, 3);
    fs.w = Grid(L, 3);
    if (context) fs.context = Grid(L, 1);
    auto copyBox = [&](const FieldBox& from, Grid& to) {
        for (int k = 0; k < out.size[2]; ++k)
            for (int j = 0; j < out.size[1]; ++j) {
                const float* src = from.at(out.lo[0], out.lo[1] + j, out.lo[2] + k);
                std::copy(src, src + 3 * std::size_t(out.size[0]), to.at(0, j, k));
            }
    };
    copyBox(vb, fs.v);
    if (copyW) {
        copyBox(FieldBox{userW, in.lo, in.size, n}, fs.w);
        return fs;
    }
    std::vector<float> a;
    FieldBox second;
    if (kind == WChoice::Jerk) {
        a.resize(3 * mid.nodeCount());
        deriveBox(vb, nullptr, WChoice::Acceleration, whole.spacing, mid, a.data(), nullptr);
        second = {a.data(), mid.lo, mid.size, n};
    } else if (kind == WChoice::File || kind == WChoice::Material) {
        second = {userW, in.lo, in.size, n};
    }
    deriveBox(vb, kind == WChoice::Acceleration ? nullptr : &second, kind, whole.spacing, out, fs.w.data.data(),
              context ? fs.context.data.data() : nullptr);
    return fs;
}

}  // namespace pv
