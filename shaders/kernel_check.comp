// Compiles the shared PV kernel as GLSL over a dense grid, so every build proves the header is still shader code.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;

#include "pv_dialect.h"
#define pv_field_t uint
#include "pv_kernel.h"
#include "pv_raycast.h"

// Dense v and w (xyz interleaved), the context scalar and one mask word per cell, x fastest.
layout(std430, binding = 0) readonly buffer VBuf { float v_data[]; };
layout(std430, binding = 1) readonly buffer WBuf { float w_data[]; };
layout(std430, binding = 2) readonly buffer SBuf { float s_data[]; };
layout(std430, binding = 3) readonly buffer MBuf { uint mask_data[]; };
layout(std430, binding = 4) writeonly buffer Out { vec4 pixels[]; };
layout(std140, binding = 5) uniform Frame { pv_grid grid; pv_render_params params; };
layout(std430, binding = 6) readonly buffer Colormaps { vec4 cmap_knots[]; };

vec3 pv_cmap_knot(int i) { return cmap_knots[i].xyz; }

int pv_node(ivec3 n) { return (n.z * grid.dims.y + n.y) * grid.dims.x + n.x; }

pv_cell pv_load_cell(uint f, ivec3 c) {
    pv_cell r;
    for (int n = 0; n < 8; ++n) {
        int i = 3 * pv_node(c + ivec3(n & 1, (n >> 1) & 1, (n >> 2) & 1));
        r.v[n] = vec3(v_data[i], v_data[i + 1], v_data[i + 2]);
        r.w[n] = vec3(w_data[i], w_data[i + 1], w_data[i + 2]);
    }
    return r;
}

int pv_mask_at(uint f, ivec3 c) {
    ivec3 cd = grid.dims - ivec3(1);
    return int(mask_data[(c.z * cd.y + c.y) * cd.x + c.x]);
}

pv_scalar_cell pv_load_scalar_cell(uint f, ivec3 c) {
    pv_scalar_cell r;
    for (int n = 0; n < 8; ++n) r.s[n] = s_data[pv_node(c + ivec3(n & 1, (n >> 1) & 1, (n >> 2) & 1))];
    return r;
}

int pv_probe(uint f, ivec3 c, out int on, out int node) {
    on = pv_mask_at(f, c);
    node = 0;
    return 1;
}

int pv_node_bit(uint f, int node, ivec3 c) { return pv_mask_at(f, c); }

// Everything is resident here.
int pv_require(uint f, ivec3 lo, ivec3 hi, float key) { return 1; }
int pv_take_miss(uint f) { return 0; }

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= params.width || px.y >= params.height) return;
    pv_ray_stats stats;
    stats.samples = 0; stats.seeds = 0; stats.hits = 0;
    pv_pixel p = pv_trace(0u, grid, params, params.cam_pos, pv_camera_ray(params, px.x, px.y), stats);
    pixels[px.y * params.width + px.x] = p.rgba;
}
