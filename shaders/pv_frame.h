// The per-frame block and per-pixel output record, laid out identically in C++ and GLSL (scalar layout).
#ifndef PV_FRAME_H
#define PV_FRAME_H

struct pv_frame {
    pv_grid grid;
    pv_render_params params;
    // Device address of the brick pool (float[]): buffer device address sidesteps the 128 MiB descriptor range.
    uint pool_lo;
    uint pool_hi;
};

struct pv_out_pixel {
    vec4 rgba;
    int cls;
    float depth;
};

#endif  // PV_FRAME_H
