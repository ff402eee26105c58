// Descriptor bindings, workgroup size and the frame block shared by the Vulkan host (C++) and render.comp.
#ifndef PV_BINDINGS_H
#define PV_BINDINGS_H

#define PV_BINDING_MASK 0       // the NanoVDB Mask grid, read through PNanoVDB (a uniform texel buffer of R32_UINT)
#define PV_BINDING_PAGES 1      // int per leaf: the pool slot holding its brick, -1 when absent
#define PV_BINDING_FRAME 2      // pv_frame: grid, render parameters and the pool's device address
#define PV_BINDING_PIXELS 3     // pv_out_pixel per pixel of the band (rows from pv_frame.band_y0)
#define PV_BINDING_STATS 4      // uint counters: samples, seeds, hits, rays suspended (PV_STAT_*)
#define PV_BINDING_STATE 5      // pv_ray_state per pixel of the band (out-of-core passes)
#define PV_BINDING_REQUESTS 6   // uint per leaf: smallest priority key of a request this pass, ~0u for none
#define PV_BINDING_USAGE 7      // uint per pool slot: the last pass that read it (LRU eviction)
#define PV_BINDING_POOL 8       // the brick pool as R32_SFLOAT texels, when it fits one texel buffer (else a stub)
#define PV_BINDING_WAITING 9    // uint band indices of the rays still waiting, two lists (out-of-core passes)
#define PV_BINDING_COLORMAP 10  // vec4 per colormap knot: pv_colormap.h's table, written once per renderer

// Out-of-core residency (render.comp and render/paged_cpu_renderer.cpp): a sample whose Newton reach spans at most
// this many leaves requests them all up front; a wider reach (anisotropic grids) is tracked lazily instead: the
// descent records the leaves it reads, and a miss requests the missing brick with those leaves pinned.
#define PV_EAGER_LEAVES 8
#define PV_TOUCH_MAX 32

#define PV_STAT_SAMPLES 0
#define PV_STAT_SEEDS 1
#define PV_STAT_HITS 2
#define PV_STAT_WAITING 3
#define PV_STAT_COUNT 4

#define PV_WORKGROUP_X 8
#define PV_WORKGROUP_Y 8

// Bricks in the pool are laid out as on the host (container/brick_codec.h): channels of 9^3 floats, one after the
// other: v (3 channels), w (3), the context scalar (vorticity magnitude), swirling strength. The converter writes
// them in this order, the container, the CPU backend and render.comp read them by these names.
#define PV_BRICK_DIM 9
#define PV_BRICK_NODES 729
#define PV_CHANNEL_V 0
#define PV_CHANNEL_W 3
#define PV_CHANNEL_CONTEXT 6
#define PV_CHANNEL_SWIRL 7
#define PV_BRICK_CHANNELS 8
#define PV_BRICK_FLOATS 5832
// Where channel c of a brick starts among its PV_BRICK_FLOATS floats.
#define PV_BRICK_CHANNEL(c) ((c) * PV_BRICK_NODES)

#endif  // PV_BINDINGS_H
