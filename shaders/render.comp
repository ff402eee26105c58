// The Vulkan PV ray caster: the shared kernel and ray loop over PNanoVDB topology and a pool of bricks, in-core
// (every brick resident) or out-of-core (in passes that page bricks in on request).
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require

#include "shared/bindings.h"
layout(local_size_x = PV_WORKGROUP_X, local_size_y = PV_WORKGROUP_Y) in;

#define PNANOVDB_GLSL
layout(std430, binding = PV_BINDING_MASK) readonly buffer MaskGrid { uint pnanovdb_buf_data[]; };
#include "nanovdb/PNanoVDB.h"

#include "pv_dialect.h"
#define pv_field_t uint
#include "pv_kernel.h"
#include "pv_raycast.h"
#include "pv_topology.h"
#include "pv_frame.h"

layout(buffer_reference, scalar) readonly buffer Pool { float f[]; };
layout(std430, binding = PV_BINDING_PAGES) readonly buffer Pages { int page_slot[]; };
layout(scalar, binding = PV_BINDING_FRAME) readonly buffer Frame { pv_frame frame; };
layout(scalar, binding = PV_BINDING_PIXELS) writeonly buffer Pixels { pv_out_pixel pixels[]; };
layout(std430, binding = PV_BINDING_STATS) buffer Stats { uint stat[PV_STAT_COUNT]; };
layout(scalar, binding = PV_BINDING_STATE) buffer States { pv_ray_state ray_state[]; };
layout(std430, binding = PV_BINDING_REQUESTS) buffer Requests { uint request_key[]; };
layout(std430, binding = PV_BINDING_USAGE) buffer Usage { uint slot_usage[]; };

// Specialised per pipeline (render/vk_pipeline.cpp): the in-core pipeline compiles every paging path away, so
// out-of-core support costs in-core frames nothing.
layout(constant_id = 0) const int PV_PAGED = 0;

// Out-of-core: set when a cell load found its brick paged out (pv_take_miss reads and clears it).
int pv_missed = 0;
// Lazy residency (see PV_EAGER_LEAVES): the sample's key and the leaves its descent has read so far.
int pv_lazy = 0;
float pv_key = 0.0f;
int pv_touched[PV_TOUCH_MAX];
int pv_ntouched = 0;

// The leaf holding the cell (-1 when the container has none) and, through `slot`, its pool slot: -1 while
// an out-of-core frame has the brick paged out.
int pv_leaf_of(ivec3 c, out int is_on, out int slot) {
    int leaf;
    pv_topo_lookup(pnanovdb_buf_t(0u), c, leaf, is_on);
    slot = leaf < 0 ? -1 : page_slot[leaf];
    return leaf;
}

// A request for the leaf's brick: the host serves the smallest keys (nearest samples) first.
void pv_request(int leaf, float key) { atomicMin(request_key[leaf], floatBitsToUint(max(key, 0.0f))); }

// A resident leaf a lazily tracked descent read: marked used, and remembered for pinning on a miss.
void pv_touch(int leaf, int slot) {
    atomicMax(slot_usage[slot], uint(frame.pass));
    for (int i = 0; i < pv_ntouched; ++i)
        if (pv_touched[i] == leaf) return;
    if (pv_ntouched < PV_TOUCH_MAX) pv_touched[pv_ntouched++] = leaf;
}

// The pool slot of the cell's brick, or -1 (no leaf there, or paged out: then the brick is requested).
int pv_slot(ivec3 c, out int is_on) {
    int slot;
    int leaf = pv_leaf_of(c, is_on, slot);
    if (PV_PAGED != 0 && leaf >= 0) {
        if (slot < 0) {
            pv_request(leaf, pv_lazy != 0 ? pv_key : 0.0f);
            pv_missed = 1;
        } else if (pv_lazy != 0) {
            pv_touch(leaf, slot);
        }
    }
    return slot;
}

int pv_node(ivec3 c, int n) {
    ivec3 q = (c & ivec3(7)) + ivec3(n & 1, (n >> 1) & 1, (n >> 2) & 1);
    return (q.z * PV_BRICK_DIM + q.y) * PV_BRICK_DIM + q.x;
}

pv_cell pv_load_cell(uint f, ivec3 c) {
    pv_cell r;
    int is_on;
    int slot = pv_slot(c, is_on);
    r.ok = slot < 0 ? 0 : 1;
    if (slot < 0) return r;
    Pool pool = Pool(uvec2(frame.pool_lo, frame.pool_hi));
    uint base = uint(slot) * uint(PV_BRICK_FLOATS);
    for (int n = 0; n < 8; ++n) {
        uint q = base + uint(pv_node(c, n));
        r.v[n] = vec3(pool.f[q], pool.f[q + PV_BRICK_NODES], pool.f[q + 2 * PV_BRICK_NODES]);
        r.w[n] = vec3(pool.f[q + 3 * PV_BRICK_NODES], pool.f[q + 4 * PV_BRICK_NODES], pool.f[q + 5 * PV_BRICK_NODES]);
    }
    return r;
}

int pv_mask_at(uint f, ivec3 c) {
    int leaf;
    int is_on;
    pv_topo_lookup(pnanovdb_buf_t(0u), c, leaf, is_on);
    return is_on;
}

pv_scalar_cell pv_load_scalar_cell(uint f, ivec3 c) {
    pv_scalar_cell r;
    int is_on;
    int slot = pv_slot(c, is_on);
    Pool pool = Pool(uvec2(frame.pool_lo, frame.pool_hi));
    uint base = uint(slot) * uint(PV_BRICK_FLOATS) + uint(6 * PV_BRICK_NODES);
    for (int n = 0; n < 8; ++n) r.s[n] = slot < 0 ? 0.0f : pool.f[base + uint(pv_node(c, n))];
    return r;
}

int pv_probe(uint f, ivec3 c, out int on) {
    int leaf;
    return pv_topo_lookup(pnanovdb_buf_t(0u), c, leaf, on);
}

int pv_require(uint f, ivec3 lo, ivec3 hi, float key) {
    if (PV_PAGED == 0) return 1;
    ivec3 a = lo >> 3, b = hi >> 3;
    ivec3 n = b - a + ivec3(1);
    pv_lazy = n.x * n.y * n.z > PV_EAGER_LEAVES ? 1 : 0;
    if (pv_lazy != 0) {
        pv_key = key;
        pv_ntouched = 0;
        return 1;
    }
    int ready = 1;
    for (int z = a.z; z <= b.z; ++z)
        for (int y = a.y; y <= b.y; ++y)
            for (int x = a.x; x <= b.x; ++x) {
                int is_on, slot;
                int leaf = pv_leaf_of(ivec3(x, y, z) * 8, is_on, slot);
                if (leaf < 0) continue;
                if (slot < 0) ready = 0;
                else atomicMax(slot_usage[slot], uint(frame.pass));
            }
    if (ready != 0) return 1;
    // Request the whole neighbourhood, resident leaves too: the host pins those, so that once the missing
    // ones arrive the sample finds all of its bricks together (core/brick_pager.h).
    for (int z = a.z; z <= b.z; ++z)
        for (int y = a.y; y <= b.y; ++y)
            for (int x = a.x; x <= b.x; ++x) {
                int is_on, slot;
                int leaf = pv_leaf_of(ivec3(x, y, z) * 8, is_on, slot);
                if (leaf >= 0) pv_request(leaf, key);
            }
    return 0;
}

int pv_take_miss(uint f) {
    if (PV_PAGED == 0) return 0;
    int m = pv_missed;
    pv_missed = 0;
    // Pin what the descent read before the miss, so the redo finds those leaves and the missing one together.
    if (m != 0 && pv_lazy != 0)
        for (int i = 0; i < pv_ntouched; ++i) pv_request(pv_touched[i], pv_key);
    return m;
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    pv_render_params p = frame.params;
    if (px.x >= p.width || px.y >= p.height) return;
    uint si = uint(px.y - frame.band_y0) * uint(p.width) + uint(px.x);
    pv_ray_state s;
    if (PV_PAGED != 0 && frame.resume != 0) {
        s = ray_state[si];
        if (s.phase == PV_RAY_DONE) return;
    } else {
        s = pv_ray_begin();
    }
    pv_ray_stats stats;
    stats.samples = 0;
    stats.seeds = 0;
    stats.hits = 0;
    vec3 d = pv_camera_ray(p, px.x, px.y);
    int done = pv_trace_run(0u, frame.grid, p, p.cam_pos, d, s, stats);
    if (PV_PAGED != 0) ray_state[si] = s;
    if (done != 0) {
        pv_pixel r = pv_ray_pixel(p, s, d);
        pv_out_pixel o;
        o.rgba = r.rgba;
        o.cls = r.cls;
        o.depth = r.depth;
        pixels[si] = o;
    } else {
        atomicAdd(stat[PV_STAT_WAITING], 1u);
    }
    atomicAdd(stat[PV_STAT_SAMPLES], uint(stats.samples));
    atomicAdd(stat[PV_STAT_SEEDS], uint(stats.seeds));
    atomicAdd(stat[PV_STAT_HITS], uint(stats.hits));
}
