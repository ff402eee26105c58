// The per-frame block and per-pixel output record, laid out identically in C++ and GLSL (scalar layout).
#ifndef PV_FRAME_H
#define PV_FRAME_H

// The pixels one dispatch renders, for progressive refinement: invocation (i, j) of the subset's grid renders image
// pixel (x + i * stride, y + j * stride), with the very ray the full frame casts there. Stride 1 (x = y = 0) is the
// whole image. Band rows, pixel records and waiting-ray indices all count in the subset's grid.
struct pv_pixel_subset {
    int stride;
    int x;
    int y;
};

// Pixels of the subset's grid along an image axis of n pixels, for a subset starting at `offset`.
PV_INLINE int pv_subset_extent(int n, int offset, int stride) { return n > offset ? (n - offset + stride - 1) / stride : 0; }

struct pv_frame {
    pv_grid grid;
    pv_render_params params;
    // Device address of the brick pool (float[]): buffer device address sidesteps the 128 MiB descriptor range.
    uint pool_lo;
    uint pool_hi;
    // Out-of-core frames (render/vk_paged.cpp, the PV_PAGED pipeline) run in passes: rays that need a brick
    // the pool lacks record a request, save their pv_ray_state and stop; the next pass resumes them.
    int pass;     // this pass's number: the usage mark written for every slot a ray reads
    int band_y0;  // the first image row of this dispatch: ray state is stored per band
    // The waiting-ray lists (PV_BINDING_WAITING): a resumed pass (wait_count > 0) runs the wait_count rays listed
    // by band index from entry wait_in, each from its saved state; a band's first pass (0) runs the whole band.
    // Every pass appends the rays it leaves waiting from entry wait_out.
    uint wait_count;
    uint wait_in;
    uint wait_out;
    pv_pixel_subset subset;
};

struct pv_out_pixel {
    vec4 rgba;
    int cls;
    float depth;
};

#endif  // PV_FRAME_H
