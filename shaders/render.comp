// The Vulkan PV ray caster: the shared kernel and ray loop over PNanoVDB topology and a pool of bricks.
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
layout(std430, binding = PV_BINDING_STATS) buffer Stats { uint stat_samples; uint stat_seeds; uint stat_hits; };

// The pool slot of the cell's brick (-1 when the container holds no leaf there) and the cell's mask bit.
int pv_slot(ivec3 c, out int is_on) {
    int leaf;
    pv_topo_lookup(pnanovdb_buf_t(0u), c, leaf, is_on);
    return leaf < 0 ? -1 : page_slot[leaf];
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
    int is_on;
    pv_slot(c, is_on);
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

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    pv_render_params p = frame.params;
    if (px.x >= p.width || px.y >= p.height) return;
    pv_ray_stats stats;
    stats.samples = 0;
    stats.seeds = 0;
    stats.hits = 0;
    pv_pixel r = pv_trace(0u, frame.grid, p, p.cam_pos, pv_camera_ray(p, px.x, px.y), stats);
    pv_out_pixel o;
    o.rgba = r.rgba;
    o.cls = r.cls;
    o.depth = r.depth;
    pixels[px.y * p.width + px.x] = o;
    atomicAdd(stat_samples, uint(stats.samples));
    atomicAdd(stat_seeds, uint(stats.seeds));
    atomicAdd(stat_hits, uint(stats.hits));
}
