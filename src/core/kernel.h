// The C++ view of the shared PV kernel: the shader headers compiled inside namespace pvk over a FieldSource.
#pragma once
// PNanoVDB in its C flavour, 32-bit addressing as in the shader: the topology queries run the same code.
#define PNANOVDB_C
#define PNANOVDB_ADDRESS_32
#include <nanovdb/PNanoVDB.h>

#include "shaders/pv_dialect.h"
#include "shaders/shared/bindings.h"

namespace pvk {

struct pv_cell;
struct pv_scalar_cell;

// Where the kernel reads its data: dense grids (core/dense_source.h), a container's bricks held in memory
// (container/sparse_source.h) and bricks paged in on demand (render/paged_cpu_renderer.cpp), all with the same kernel.
class FieldSource {
public:
    virtual ~FieldSource() = default;
    virtual pv_cell cell(const ivec3& c) const = 0;
    virtual int mask(const ivec3& c) const = 0;
    virtual pv_scalar_cell scalars(const ivec3& c) const = 0;
    // 1 where the cell's leaf (an aligned block of 8^3 cells) is allocated, then `on` is its mask bit and
    // `node` a handle for nodeBit; else the edge in cells of the empty node holding it (and `on` is 0): one
    // topology descent answers both questions.
    virtual int probe(const ivec3& c, int& on, int& node) const = 0;
    // The mask bit of cell c in the leaf `node` that probe returned: the ray march's cheap per-sample test.
    virtual int nodeBit(int /*node*/, const ivec3& c) const { return mask(c); }
    // Out-of-core sources page bricks in on demand (the paged CPU renderer's view); in-core ones hold them all.
    // require: 1 when every leaf brick holding a cell of [lo, hi] is resident, else 0 after requesting the
    // missing ones with priority `key`. takeMiss: whether a cell load hit a paged-out brick since the last call.
    virtual int require(ivec3 /*lo*/, ivec3 /*hi*/, float /*key*/) const { return 1; }
    virtual int takeMiss() const { return 0; }
    // The primitives shaders/pv_paging.h runs on, for paged sources (which implement require and takeMiss with
    // it): the leaf holding a cell and its pool slot, a brick request, a usage mark. Never called in-core.
    virtual int pageLeaf(const ivec3& /*c*/, int& slot) const {
        slot = -1;
        return -1;
    }
    virtual void pageRequest(int /*leaf*/, float /*key*/) const {}
    virtual void pageMark(int /*slot*/) const {}
};

typedef const FieldSource* pv_field_t;

// The data access the kernel headers expect from their includer (the shader defines these over its buffers).
inline pv_cell pv_load_cell(pv_field_t f, ivec3 c);
inline pv_scalar_cell pv_load_scalar_cell(pv_field_t f, ivec3 c);
inline int pv_probe(pv_field_t f, ivec3 c, int& on, int& node);
inline int pv_node_bit(pv_field_t f, int node, ivec3 c);
inline int pv_require(pv_field_t f, ivec3 lo, ivec3 hi, float key);
inline int pv_take_miss(pv_field_t f);
inline int pv_page_leaf(pv_field_t f, ivec3 c, int& slot) { return f->pageLeaf(c, slot); }
inline void pv_page_request(pv_field_t f, int leaf, float key) { f->pageRequest(leaf, key); }
inline void pv_page_mark(pv_field_t f, int slot) { f->pageMark(slot); }

#include "shaders/pv_kernel.h"
#include "shaders/pv_raycast.h"
#include "shaders/pv_topology.h"
// The CPU pays nothing for the lazy branch it does not take (no masked execution), so it always keeps it.
constexpr int PV_LAZY_REACH = 1;
#include "shaders/pv_paging.h"
#include "shaders/pv_frame.h"

inline pv_cell pv_load_cell(pv_field_t f, ivec3 c) { return f->cell(c); }
inline pv_scalar_cell pv_load_scalar_cell(pv_field_t f, ivec3 c) { return f->scalars(c); }
inline int pv_probe(pv_field_t f, ivec3 c, int& on, int& node) { return f->probe(c, on, node); }
inline int pv_node_bit(pv_field_t f, int node, ivec3 c) { return f->nodeBit(node, c); }
inline int pv_require(pv_field_t f, ivec3 lo, ivec3 hi, float key) { return f->require(lo, hi, key); }
inline int pv_take_miss(pv_field_t f) { return f->takeMiss(); }

}  // namespace pvk

#include <cmath>

#include "core/grid.h"

namespace pv {

// Fills the Newton parameters' residual scale for a data set whose rms|v| rms|w| is fScale: w_unit, the power of
// two that brings fScale into [0.5, 1), and f_scale = fScale * w_unit (see pv_newton_params).
inline void setResidualScale(pvk::pv_newton_params& np, double fScale) {
    if (!(fScale > 0 && std::isfinite(fScale))) fScale = 1;  // a field that is zero everywhere
    int e = 0;
    const double mantissa = std::frexp(fScale, &e);
    np.w_unit = float(std::ldexp(1.0, -e));
    np.f_scale = float(mantissa);
}

// The kernel's view of a lattice.
inline pvk::pv_grid toKernelGrid(const Lattice& L) {
    pvk::pv_grid g;
    g.origin = pvk::vec3(float(L.origin[0]), float(L.origin[1]), float(L.origin[2]));
    g.spacing = pvk::vec3(float(L.spacing[0]), float(L.spacing[1]), float(L.spacing[2]));
    g.inv_spacing = pvk::vec3(float(1 / L.spacing[0]), float(1 / L.spacing[1]), float(1 / L.spacing[2]));
    g.dims = pvk::ivec3(L.dims[0], L.dims[1], L.dims[2]);
    return g;
}

}  // namespace pv

namespace pvk {
// The host/shader contract of the frame block (scalar layout): every member is 4-byte aligned, so the C++
// structs must be packed exactly as GLSL lays them out.
static_assert(sizeof(vec3) == 12 && sizeof(ivec3) == 12 && sizeof(vec4) == 16, "dialect vectors are tightly packed");
static_assert(sizeof(pv_grid) == 48, "pv_grid layout changed");
static_assert(sizeof(pv_newton_params) == 32, "pv_newton_params layout changed");
static_assert(sizeof(pv_render_params) == 196, "pv_render_params layout changed");
static_assert(sizeof(pv_frame) == 284, "pv_frame layout changed");
static_assert(sizeof(pv_ray_state) == 48, "pv_ray_state layout changed");
static_assert(sizeof(pv_out_pixel) == 24, "pv_out_pixel layout changed");
static_assert(PV_BRICK_FLOATS == PV_BRICK_CHANNELS * PV_BRICK_NODES && PV_BRICK_NODES == PV_BRICK_DIM * PV_BRICK_DIM * PV_BRICK_DIM,
              "brick constants disagree");
}  // namespace pvk
