// The Vulkan PV ray caster: the shared kernel and ray loop over PNanoVDB topology and a pool of bricks, in-core
// (every brick resident) or out-of-core (in passes that page bricks in on request).
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require

#include "shared/bindings.h"
layout(local_size_x = PV_WORKGROUP_X, local_size_y = PV_WORKGROUP_Y) in;

// PNanoVDB reads the grid through our buffer access (its PNANOVDB_BUF_CUSTOM hook): texel fetches, which
// lavapipe gathers for all lanes at once, where storage-buffer words are loaded lane by lane.
#define PNANOVDB_GLSL
#define PNANOVDB_BUF_CUSTOM
layout(binding = PV_BINDING_MASK) uniform usamplerBuffer pv_mask_words;
#define pnanovdb_buf_t uint
uint pnanovdb_buf_read_uint32(pnanovdb_buf_t buf, uint byte_offset) { return texelFetch(pv_mask_words, int(byte_offset >> 2u)).x; }
uvec2 pnanovdb_buf_read_uint64(pnanovdb_buf_t buf, uint byte_offset) {
    return uvec2(pnanovdb_buf_read_uint32(buf, byte_offset), pnanovdb_buf_read_uint32(buf, byte_offset + 4u));
}
#define pnanovdb_grid_type_t uint
#define PNANOVDB_GRID_TYPE_GET(grid_typeIn, nameIn) pnanovdb_grid_type_constants[grid_typeIn].nameIn
#include "nanovdb/PNanoVDB.h"

#include "pv_dialect.h"
#define pv_field_t uint
#include "pv_kernel.h"
#include "pv_raycast.h"
#include "pv_topology.h"
#include "pv_frame.h"

layout(buffer_reference, scalar) readonly buffer Pool { float f[]; };
layout(binding = PV_BINDING_POOL) uniform samplerBuffer pool_texels;
layout(std430, binding = PV_BINDING_PAGES) readonly buffer Pages { int page_slot[]; };
layout(scalar, binding = PV_BINDING_FRAME) readonly buffer Frame { pv_frame frame; };
layout(scalar, binding = PV_BINDING_PIXELS) writeonly buffer Pixels { pv_out_pixel pixels[]; };
layout(std430, binding = PV_BINDING_STATS) buffer Stats { uint stat[PV_STAT_COUNT]; };
layout(scalar, binding = PV_BINDING_STATE) buffer States { pv_ray_state ray_state[]; };
layout(std430, binding = PV_BINDING_REQUESTS) buffer Requests { uint request_key[]; };
layout(std430, binding = PV_BINDING_USAGE) buffer Usage { uint slot_usage[]; };
layout(std430, binding = PV_BINDING_WAITING) buffer Waiting { uint waiting_ray[]; };
layout(std430, binding = PV_BINDING_COLORMAP) readonly buffer Colormaps { vec4 cmap_knots[]; };

// Specialised per pipeline (render/vk_pipeline.cpp): the in-core pipeline compiles every paging path away, so
// out-of-core support costs in-core frames nothing.
layout(constant_id = 0) const int PV_PAGED = 0;
// The frame's skip mode (PV_SKIP_*; it overrides params.skip): each mode's march carries no code of the others.
layout(constant_id = 1) const int PV_SKIP_MODE = PV_SKIP_HDDA;
// 1 when the pool fits one texel buffer: bricks are then fetched as texels (lavapipe gathers those for all lanes
// at once), else through the pool's device address.
layout(constant_id = 2) const int PV_POOL_TEXELS = 0;
// 0 when no sample's Newton reach can span more than PV_EAGER_LEAVES leaves (isotropic grids at the default
// radius): pv_paging.h's lazy tracking, which lavapipe would run masked at every cell load, is then compiled out.
layout(constant_id = 3) const int PV_LAZY_REACH = 1;

float pv_pool(uint q) {
    if (PV_POOL_TEXELS != 0) return texelFetch(pool_texels, int(q)).x;
    return Pool(uvec2(frame.pool_lo, frame.pool_hi)).f[q];
}

// The leaf holding the cell (-1 when the container has none) and, through `slot`, its pool slot: -1 while
// an out-of-core frame has the brick paged out.
int pv_page_leaf(uint f, ivec3 c, out int slot) {
    int leaf, is_on;
    pv_topo_lookup(pnanovdb_buf_t(0u), c, leaf, is_on);
    slot = leaf < 0 ? -1 : page_slot[leaf];
    return leaf;
}

// Non-negative floats order like their bit patterns: the host serves the smallest keys (nearest samples) first.
void pv_page_request(uint f, int leaf, float key) { atomicMin(request_key[leaf], floatBitsToUint(max(key, 0.0f))); }

void pv_page_mark(uint f, int slot) { atomicMax(slot_usage[slot], uint(frame.pass)); }

#include "pv_paging.h"

// This invocation's residency bookkeeping (out-of-core pipeline only).
pv_page_track pv_track = pv_track_begin();

// The pool slot of the cell's brick, or -1 (no leaf there, or paged out).
int pv_slot(ivec3 c) {
    if (PV_PAGED != 0) return pv_track_slot(0u, pv_track, c);
    int slot;
    pv_page_leaf(0u, c, slot);
    return slot;
}

int pv_node(ivec3 c, int n) {
    ivec3 q = (c & ivec3(7)) + ivec3(n & 1, (n >> 1) & 1, (n >> 2) & 1);
    return (q.z * PV_BRICK_DIM + q.y) * PV_BRICK_DIM + q.x;
}

pv_cell pv_load_cell(uint f, ivec3 c) {
    pv_cell r;
    int slot = pv_slot(c);
    r.ok = slot < 0 ? 0 : 1;
    if (slot < 0) return r;
    // max: lanes that lavapipe runs masked past the return above still fetch in bounds.
    uint base = uint(max(slot, 0)) * uint(PV_BRICK_FLOATS);
    for (int n = 0; n < 8; ++n) {
        uint q = base + uint(pv_node(c, n));
        r.v[n] = vec3(pv_pool(q + PV_BRICK_CHANNEL(PV_CHANNEL_V)), pv_pool(q + PV_BRICK_CHANNEL(PV_CHANNEL_V + 1)),
                      pv_pool(q + PV_BRICK_CHANNEL(PV_CHANNEL_V + 2)));
        r.w[n] = vec3(pv_pool(q + PV_BRICK_CHANNEL(PV_CHANNEL_W)), pv_pool(q + PV_BRICK_CHANNEL(PV_CHANNEL_W + 1)),
                      pv_pool(q + PV_BRICK_CHANNEL(PV_CHANNEL_W + 2)));
    }
    return r;
}

pv_scalar_cell pv_load_scalar_cell(uint f, ivec3 c) {
    pv_scalar_cell r;
    int slot = pv_slot(c);
    uint base = uint(max(slot, 0)) * uint(PV_BRICK_FLOATS) + uint(PV_BRICK_CHANNEL(PV_CHANNEL_CONTEXT));
    for (int n = 0; n < 8; ++n) r.s[n] = slot < 0 ? 0.0f : pv_pool(base + uint(pv_node(c, n)));
    return r;
}

int pv_probe(uint f, ivec3 c, out int on, out int node) {
    int leaf;
    return pv_topo_find(pnanovdb_buf_t(0u), c, leaf, node, on);
}

int pv_node_bit(uint f, int node, ivec3 c) { return pv_topo_leaf_bit(pnanovdb_buf_t(0u), node, c); }

int pv_require(uint f, ivec3 lo, ivec3 hi, float key) {
    return PV_PAGED == 0 ? 1 : pv_track_require(f, pv_track, lo, hi, key);
}

int pv_take_miss(uint f) { return PV_PAGED == 0 ? 0 : pv_track_take_miss(f, pv_track); }

vec3 pv_cmap_knot(int i) { return cmap_knots[i].xyz; }

void main() {
    pv_render_params p = frame.params;
    p.skip = PV_SKIP_MODE;
    pv_pixel_subset sub = frame.subset;
    int sw = pv_subset_extent(p.width, sub.x, sub.stride);
    int sh = pv_subset_extent(p.height, sub.y, sub.stride);
    ivec2 q;  // the ray's place in the subset's grid
    uint si;  // the ray's index in the band
    pv_ray_state s;
    if (PV_PAGED != 0 && frame.wait_count != 0) {
        // A resumed pass is a 1D dispatch over the rays the last one left waiting, not the whole band again: on
        // lavapipe a finished ray still costs a pass through every loop body, and most rays finish in pass one.
        uint k = gl_WorkGroupID.x * uint(PV_WORKGROUP_X * PV_WORKGROUP_Y) + gl_LocalInvocationIndex;
        if (k >= frame.wait_count) return;
        si = waiting_ray[frame.wait_in + k];
        q = ivec2(int(si % uint(sw)), frame.band_y0 + int(si / uint(sw)));
        s = ray_state[si];
    } else {
        q = ivec2(gl_GlobalInvocationID.xy);
        if (q.x >= sw || q.y >= sh) return;
        si = uint(q.y - frame.band_y0) * uint(sw) + uint(q.x);
        s = pv_ray_begin();
    }
    ivec2 px = ivec2(sub.x, sub.y) + q * sub.stride;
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
        uint k = atomicAdd(stat[PV_STAT_WAITING], 1u);
        if (PV_PAGED != 0) waiting_ray[frame.wait_out + k] = si;
    }
    atomicAdd(stat[PV_STAT_SAMPLES], uint(stats.samples));
    atomicAdd(stat[PV_STAT_SEEDS], uint(stats.seeds));
    atomicAdd(stat[PV_STAT_HITS], uint(stats.hits));
}
