// The per-ray loop of the implicit PV ray caster, shared by the GLSL shader and the C++ CPU backend.
//
// Needs pv_kernel.h and, from the includer:
//   pv_scalar_cell pv_load_scalar_cell(pv_field_t f, ivec3 cell)   the context scalar at the cell's corners
//   int pv_probe(pv_field_t f, ivec3 cell, out int on, out int node)   1 inside an allocated leaf of 8^3 cells
//                                               (on = the (dilated) PV mask bit, node = a handle on the leaf),
//                                               else the edge in cells of the empty tile or node holding the cell
//   int pv_node_bit(pv_field_t f, int node, ivec3 cell)   the mask bit of a cell in the leaf `node`
//   int pv_require(pv_field_t f, ivec3 lo, ivec3 hi, float key)   1 when the bricks of every leaf holding a cell
//                                               of [lo, hi] are resident; else requests the missing ones with
//                                               priority key (smaller first) and returns 0. In-core: always 1.
//   int pv_take_miss(pv_field_t f)             1 when a cell load since the last call found its brick paged
//                                               out (and requested it); clears the flag. In-core: always 0.
#ifndef PV_RAYCAST_H
#define PV_RAYCAST_H

#include "pv_colormap.h"

PV_INLINE pv_scalar_cell pv_load_scalar_cell(pv_field_t f, ivec3 c);
PV_INLINE int pv_probe(pv_field_t f, ivec3 c, PV_OUT(int) on, PV_OUT(int) node);
PV_INLINE int pv_node_bit(pv_field_t f, int node, ivec3 c);
PV_INLINE int pv_require(pv_field_t f, ivec3 lo, ivec3 hi, float key);
PV_INLINE int pv_take_miss(pv_field_t f);

// How the march skips empty space (the --skip option).
const int PV_SKIP_NONE = 0;  // Newton at every sample: the paper's "w/o filter"
const int PV_SKIP_MASK = 1;  // every sample, Newton only where the per-cell mask is set: the paper's "w/ filter"
const int PV_SKIP_HDDA = 2;  // as MASK, but whole empty tiles and nodes of the topology are jumped over

const int PV_TUBE_CYLINDER = 0;
const int PV_TUBE_SPHERE = 1;

// What colours a tube (--color-by): its line class, or its swirling strength through a colormap.
const int PV_COLOR_CLASS = 0;
const int PV_COLOR_SWIRL = 1;

// Which line classes are drawn (--show): bit (cls - 1) of pv_render_params.show for class cls.
const int PV_SHOW_CORES = 1;
const int PV_SHOW_BIFURCATIONS = 2;

// Everything a frame needs; the Vulkan backend passes the same struct as its uniform block.
struct pv_render_params {
    vec3 cam_pos;
    vec3 cam_right;     // unit, image +x
    vec3 cam_up;        // unit, image +y
    vec3 cam_forward;   // unit, into the image
    float tan_half_fov;
    int width;
    int height;
    vec3 background;
    vec3 box_lo;
    vec3 box_hi;
    float step;         // world units between samples
    float voxel;        // the largest spacing: the unit of "a voxel" in distances
    float radius;       // tube radius, world units
    float min_swirl;    // tubes with smaller swirling strength are skipped (0 keeps all)
    int skip;           // PV_SKIP_*
    int tubes;          // PV_TUBE_CYLINDER or PV_TUBE_SPHERE
    int dvr;            // 1: composite a context volume of the scalar field in front of the tubes
    float context_max;  // the scalar value mapped to the top of the transfer function
    float dvr_opacity;  // extinction per voxel at the top of the transfer function
    int color_by;       // PV_COLOR_*
    int colormap;       // PV_CMAP_* of the tubes when color_by is PV_COLOR_SWIRL
    float color_lo;     // the swirling strengths at the colormap's ends
    float color_hi;
    float cmap_lo;      // the part of the colormap they map to: the colours that stand out from the background
    float cmap_hi;
    int show;           // PV_SHOW_* bits: the line classes drawn
    int dvr_colormap;   // PV_CMAP_* of the context volume (PV_CMAP_RAMP: blue to red)
    pv_newton_params newton;
};

struct pv_ray_stats {
    int samples;  // sample positions visited inside the grid
    int seeds;    // Newton descents started
    int hits;     // descents that ended in a tube hit
};

// Where a ray stands: everything pv_trace_run needs to resume it exactly where it stopped (out-of-core
// rendering suspends a ray that needs a brick the pool lacks, and resumes it once the brick is loaded).
const int PV_RAY_MARCH = 0;  // looking for the nearest tube; i is the next sample
const int PV_RAY_DVR = 1;    // compositing the context volume in front of it; i is the next DVR sample
const int PV_RAY_DONE = 2;

struct pv_ray_state {
    int phase;     // PV_RAY_*
    int i;
    float best;    // ray parameter of the nearest tube hit so far (1e30: none)
    int best_cls;
    float best_swirl;  // swirling strength of the nearest hit's root
    vec3 best_n;
    vec3 col;      // context colour composited so far (premultiplied)
    float alpha;
};

struct pv_pixel {
    vec4 rgba;
    int cls;      // PV_CLASS_* of the visible tube, PV_CLASS_NONE where no tube is seen
    float depth;  // ray parameter of the visible tube hit, or -1
};

// The primary ray through the centre of pixel (px, py); row 0 is the top of the image.
PV_INLINE vec3 pv_camera_ray(pv_render_params p, int px, int py) {
    float aspect = float(p.width) / float(p.height);
    float sx = (2.0f * (float(px) + 0.5f) / float(p.width) - 1.0f) * aspect * p.tan_half_fov;
    float sy = (1.0f - 2.0f * (float(py) + 0.5f) / float(p.height)) * p.tan_half_fov;
    return normalize(p.cam_forward + p.cam_right * sx + p.cam_up * sy);
}

// Slab test: the ray's parameter interval inside the box, clipped to t >= 0.
PV_INLINE bool pv_ray_box(vec3 o, vec3 d, vec3 lo, vec3 hi, PV_OUT(float) t0, PV_OUT(float) t1) {
    t0 = 0.0f;
    t1 = 1e30f;
    for (int a = 0; a < 3; ++a) {
        if (abs(d[a]) < 1e-12f) {
            if (o[a] < lo[a] || o[a] > hi[a]) return false;
            continue;
        }
        float inv = 1.0f / d[a];
        float ta = (lo[a] - o[a]) * inv, tb = (hi[a] - o[a]) * inv;
        t0 = max(t0, min(ta, tb));
        t1 = min(t1, max(ta, tb));
    }
    return t0 <= t1;
}

PV_INLINE vec3 pv_class_color(int cls) {
    return cls == PV_CLASS_CORE ? vec3(0.15f, 0.75f, 0.2f) : vec3(0.95f, 0.8f, 0.1f);
}

// A tube's unshaded colour: by class, or its root's swirling strength through the colormap.
PV_INLINE vec3 pv_tube_color(pv_render_params p, int cls, float swirl) {
    if (p.color_by == PV_COLOR_SWIRL) {
        float u = clamp((swirl - p.color_lo) / (p.color_hi - p.color_lo), 0.0f, 1.0f);
        return pv_colormap(p.colormap, mix(p.cmap_lo, p.cmap_hi, u));
    }
    return pv_class_color(cls);
}

PV_INLINE bool pv_class_shown(pv_render_params p, int cls) { return (p.show & (1 << (cls - 1))) != 0; }

// Headlight shading: the light sits at the eye, so the lit side is always the visible one.
PV_INLINE vec3 pv_shade(vec3 base, vec3 n, vec3 d) {
    float c = abs(dot(n, d));
    return base * (0.25f + 0.75f * c) + vec3(0.3f * pow(c, 40.0f));
}

// The context transfer function: a blue-to-red ramp whose opacity grows with the square of the scalar.
PV_INLINE vec4 pv_context_tf(pv_render_params p, float value, float step_vox) {
    float s = clamp(value / p.context_max, 0.0f, 1.0f);
    vec3 c = p.dvr_colormap == PV_CMAP_RAMP ? pv_ramp(s) : pv_colormap(p.dvr_colormap, s);
    float a = 1.0f - exp(-p.dvr_opacity * s * s * step_vox);
    return vec4(c, a);
}

PV_INLINE float pv_scalar_trilinear(pv_scalar_cell c, vec3 t) {
    float r = 0.0f;
    for (int n = 0; n < 8; ++n) {
        float wx = (n & 1) != 0 ? t.x : 1.0f - t.x;
        float wy = (n & 2) != 0 ? t.y : 1.0f - t.y;
        float wz = (n & 4) != 0 ? t.z : 1.0f - t.z;
        r += c.s[n] * wx * wy * wz;
    }
    return r;
}

// The first sample index past the empty node of edge `dim` cells that holds `cell`; samples stay on the
// lattice t0 + (i + 1/2) step, so skipping changes no sample that could seed and HDDA equals MASK exactly.
PV_INLINE int pv_skip_node(pv_grid g, vec3 o, vec3 d, float t0, float step, int i, ivec3 cell, int dim) {
    ivec3 lo = ivec3(floor(vec3(cell) / float(dim))) * dim;
    vec3 blo = g.origin + vec3(lo) * g.spacing;
    vec3 bhi = blo + vec3(float(dim)) * g.spacing;
    float texit = 1e30f;
    for (int a = 0; a < 3; ++a) {
        if (abs(d[a]) < 1e-12f) continue;
        texit = min(texit, ((d[a] > 0.0f ? bhi[a] : blo[a]) - o[a]) / d[a]);
    }
    int next = int(ceil((texit - t0) / step - 0.5f));
    return max(next, i + 1);
}

// Whether cells a and b (non-negative) lie in the same aligned block of edge ext, a power of two.
PV_INLINE bool pv_same_block(ivec3 a, ivec3 b, int ext) {
    return (a.x ^ b.x) < ext && (a.y ^ b.y) < ext && (a.z ^ b.z) < ext;
}

// Whether the mask holds the cell at world point x.
PV_INLINE bool pv_active_at(pv_field_t field, pv_grid g, vec3 x) {
    ivec3 cell;
    vec3 t;
    pv_locate(g, x, cell, t);
    int on, node;
    pv_probe(field, cell, on, node);
    return on != 0;
}

// The tube about a PV line is the set of points at distance radius from it. A root and its tangent give only a
// local cylinder, which sticks out of that set where the line bends or kinks at a cell face (the shards of a tube
// made of per-root cylinders). So a hit on the local cylinder is projected back onto the line (a Newton descent
// from the hit's foot on the local axis, whose minimum-norm steps then run perpendicular to the line; where the foot
// lands beside the hit's own, it slides along the line and projects again) and the ray is intersected again with
// the cylinder about that foot point, until the hit lies at the radius from its own foot: within
// PV_TUBE_SETTLE * radius across the line and PV_TUBE_SLIDE * radius along it. A hit that does not settle in
// PV_TUBE_PROJECTIONS projections falls back to the sphere of the radius about the last foot point: every point of it
// lies within the radius of the line, so the fallback can leave a dent where a line kinks but never a shard.
const int PV_TUBE_PROJECTIONS = 4;
const float PV_TUBE_SETTLE = 0.02f;
const float PV_TUBE_SLIDE = 0.25f;
// Where the line stops being drawn (the swirl filter, a hidden class, the strength criterion, the data's end) the
// tube gets a round cap: the visible end is bracketed between the last foot point drawn and the first one not drawn
// and bisected on the line PV_CAP_STEPS times, and the ray is intersected with the sphere of the radius about it.
const int PV_CAP_STEPS = 4;
// Near a zero of both v and w (a critical point of v, where w = a or b vanishes too) grad f vanishes, Newton from
// the side converges onto the point instead of the line, and the tangent there says nothing: a tuft of shards. A
// root closer than PV_CRITICAL_REACH * radius to such a point draws the sphere of the radius about the point itself,
// which lies inside the tube of every line through it, so the line through a critical point stays one tube.
const float PV_CRITICAL_REACH = 0.1f;
// A hit lies at most this many radii from a foot point within the wander bound of its seed (early termination).
const float PV_TUBE_REACH = 1.1f;

// Whether a root is drawn: a line point in an active cell, strong and of a class shown. The active cells are the
// dilated cells of kept lines less the cells of the weak lines the strength hysteresis dropped (core/mask.h):
// pv_newton's local tests cannot tell a dropped cell from a kept one, the mask can. The cell is the trilinear root's,
// the one the mask was built from.
PV_INLINE bool pv_root_shown(pv_field_t field, pv_grid g, pv_render_params p, pv_root r) {
    return r.ok != 0 && pv_active_at(field, g, r.x_lin) && r.swirl >= p.min_swirl && pv_class_shown(p, r.cls);
}

// Whether the root sits near a point where both v and w vanish, the critical point being r.x + r.to_critical.
PV_INLINE bool pv_root_critical(pv_render_params p, pv_root r) {
    return length(r.to_critical) < PV_CRITICAL_REACH * p.radius && r.w_to_zero < PV_CRITICAL_REACH * p.radius;
}

// Tries one seed: Newton onto the line, filters, and intersects the tube (see PV_TUBE_PROJECTIONS). Returns the
// hit's t or -1, and through n, cls and swirl the hit's normal, line class and swirling strength: the class and swirl
// of the hit's own foot point, so that every pixel of a tube takes its class from the same place on the line and a
// class change along a line is a clean band, whichever seeds found the pixels. `best` is the nearest hit the ray has
// so far, a point settled on a tube: a seed whose first, local hit lies behind it is not refined, since on the same
// tube it would settle on that very point, and most seeds of a ray find the same tube. The march's sequence of hits
// is the same in every skip mode and every paging pass, so the images stay identical.
// Hits are clipped to the ray's span [t0, t1] inside the grid: the lines exist only where the data does.
//
// Every descent (the seed's, each projection, each bisection step) is the one pv_newton_from call of a single loop:
// lavapipe pays for each call site on every pass. All of them keep within the wander bound of the seed x, so a paged
// frame reads only the bricks the seed requested and early termination stays exact. The seed's own descent is
// trilinear only: most seeds find no line near the ray, and the cubic polish is kept for the hits.
PV_INLINE float pv_try_seed(pv_field_t field, pv_grid g, pv_render_params p, vec3 o, vec3 d, vec3 x, float t0,
                            float t1, float best, PV_OUT(vec3) n, PV_OUT(int) cls, PV_OUT(float) swirl) {
    cls = PV_CLASS_NONE;
    swirl = 0.0f;
    n = vec3(0.0f);
    float r = p.radius;
    float result = -1.0f;
    // 0: the seed's own descent; 1: projecting a hit onto the line; 2: bisecting for the line's visible end;
    // 3: polishing a sphere's centre
    int mode = 0;
    int k = 0;           // projections made
    vec3 start = x;
    vec3 h = x;          // the hit being projected
    float th = -1.0f;    // its ray parameter (hn: the cylinder normal there)
    vec3 hn = vec3(0.0f);
    vec3 good = x;       // the last foot point drawn, its tangent, class and swirl; mode 2: a point past the end
    vec3 good_t = vec3(0.0f);
    int good_cls = PV_CLASS_NONE;
    float good_swirl = 0.0f;
    vec3 bad = x;
    int b = 0;
    pv_newton_params np = p.newton;
    for (int iter = 0; iter < 1 + PV_TUBE_PROJECTIONS + PV_CAP_STEPS; ++iter) {
        np.cubic = mode == 0 ? 0 : p.newton.cubic;
        pv_root rt = pv_newton_from(field, g, np, start, x);
        bool shown = pv_root_shown(field, g, p, rt);
        // A descent that did not converge says nothing about the line (a poor start where the line kinks): no cap,
        // no hit from this seed.
        bool lost = rt.unreached != 0 || rt.converged == 0;
        if (mode == 2) {
            if (shown) { good = rt.x; good_cls = rt.cls; good_swirl = rt.swirl; }
            else if (!lost) bad = rt.x;
            if (++b < PV_CAP_STEPS && !lost) {
                start = 0.5f * (good + bad);
                continue;
            }
            result = pv_ray_sphere(o, d, good, r, t0, n);
            cls = good_cls;
            swirl = good_swirl;
            break;
        }
        if (mode == 0) {
            swirl = rt.swirl;
            // Only roots the mask would also have seeded for: a seed further from its root than the mask's dilation
            // sees lines `mask` and `hdda` never try from there, which made `none` differ at tube edges.
            if (rt.ok == 0 || !pv_seed_captures(g, x, rt.x_lin, r)) return -1.0f;
            // Under `none` only from an active seed: a seed that captures a kept root lies in the mask's dilation,
            // so this fails only for a seed in a dropped cell, which `mask` and `hdda` never try.
            if (p.skip == PV_SKIP_NONE && !pv_active_at(field, g, x)) return -1.0f;
            if (pv_dist_to_ray(rt.x, o, d) > r + p.voxel) return -1.0f;
            // A weak tube or a hidden class is skipped: the march goes on to whatever lies behind it.
            if (!shown) return -1.0f;
        } else if (!shown) {
            if (mode == 3) break;
            // The foot point lies beyond the data: the line leaves the domain, whose faces cut the tube (hits are
            // clipped to [t0, t1]). Within a radius of the last foot point inside, the tube is the cylinder about it
            // once that foot is a projected one (a seed's own trilinear tangent can be off near the border, which
            // made shards there); else the sphere about it fills the tube up to the face.
            vec3 lt;
            ivec3 lc;
            if (!pv_locate(g, start, lc, lt) || !pv_locate(g, rt.x, lc, lt)) {
                if (k > 0 && abs(dot(h - good, good_t)) <= r) {
                    result = th;
                    n = hn;
                } else {
                    result = pv_ray_sphere(o, d, good, r, t0, n);
                }
                cls = good_cls;
                swirl = good_swirl;
                break;
            }
            // Too far from the seed to say: another seed nearer the hit answers for it. Lost where the line bends
            // too sharply for the projection: the sphere about the last foot point, which lies inside the tube.
            if (rt.unreached != 0) break;
            if (lost) {
                result = pv_ray_sphere(o, d, good, r, t0, n);
                cls = good_cls;
                swirl = good_swirl;
                break;
            }
            // The hit's foot point is on the line but not drawn: the ray passes the line's visible end. Bisect for it.
            bad = rt.x;
            mode = 2;
            b = 0;
            start = 0.5f * (good + bad);
            continue;
        }
        if (pv_root_critical(p, rt)) {
            vec3 c = rt.x + rt.to_critical;
            if (length(c - x) <= p.newton.max_wander) {
                result = pv_ray_sphere(o, d, c, r, t0, n);
                cls = rt.cls;
                swirl = rt.swirl;
            }
            break;
        }
        if (p.tubes == PV_TUBE_SPHERE || mode == 3 || rt.rank < PV_TANGENT_RANK) {
            if (mode == 0 && p.newton.cubic != 0 && rt.rank >= PV_TANGENT_RANK) {
                start = rt.x;
                mode = 3;
                continue;
            }
            result = pv_ray_sphere(o, d, rt.x, r, t0, n);
            cls = rt.cls;
            swirl = rt.swirl;
            break;
        }
        if (mode == 1) {
            ++k;
            vec3 e = h - rt.x;
            float along = dot(e, rt.tangent);
            vec3 perp = e - rt.tangent * along;
            float dist = length(perp);
            if (abs(dist - r) <= PV_TUBE_SETTLE * r && abs(along) <= PV_TUBE_SLIDE * r) {
                result = th;
                n = perp / dist;
                cls = rt.cls;
                swirl = rt.swirl;
                break;
            }
            if (k >= PV_TUBE_PROJECTIONS) {
                // Not settled: where a line kinks no foot point may lie square to the hit, and the nearest line
                // point is the kink itself, about which the tube is a sphere.
                result = pv_ray_sphere(o, d, rt.x, r, t0, n);
                cls = rt.cls;
                swirl = rt.swirl;
                break;
            }
            if (abs(along) > PV_TUBE_SLIDE * r) {
                // Landed beside the hit's foot (where the line bends, the start was off the line): slide along the
                // line to it and project the same hit again.
                start = rt.x + rt.tangent * along;
                continue;
            }
        }
        good = rt.x;
        good_t = rt.tangent;
        good_cls = rt.cls;
        good_swirl = rt.swirl;
        th = pv_ray_cylinder(o, d, rt.x, rt.tangent, r, 1e30f, t0, hn);
        if (th < 0.0f || (mode == 0 && th > best)) break;
        h = o + d * th;
        // Newton's minimum-norm steps are perpendicular to the line only once they are near it; from the hit itself
        // the foot lands up to a third of a radius along the line. Starting from the hit's foot on the current axis,
        // which is that close to the line, lands on the hit's own foot point.
        start = rt.x + rt.tangent * dot(h - rt.x, rt.tangent);
        mode = 1;
    }
    if (result > t1) result = -1.0f;
    if (result < 0.0f) cls = PV_CLASS_NONE;
    return result;
}

PV_INLINE pv_ray_state pv_ray_begin() {
    pv_ray_state s;
    s.phase = PV_RAY_MARCH;
    s.i = 0;
    s.best = 1e30f;
    s.best_cls = PV_CLASS_NONE;
    s.best_swirl = 0.0f;
    s.best_n = vec3(0.0f);
    s.col = vec3(0.0f);
    s.alpha = 0.0f;
    return s;
}

// Asks for the bricks a Newton descent seeded at x can read: the cells within its reach of the seed. Asking
// for all of them at once lets one pass load a sample's whole neighbourhood, so every suspended sample can
// complete once its requests are served, however small the pool.
PV_INLINE int pv_require_reach(pv_field_t field, pv_grid g, pv_render_params p, vec3 x, float key) {
    // The cubic stencil reads a node beyond each point it evaluates (descentReach, container/halo.h).
    vec3 w = vec3(p.newton.max_wander + (p.newton.cubic != 0 ? p.voxel : 0.0f));
    ivec3 top = g.dims - ivec3(2);
    ivec3 lo = clamp(ivec3(floor((x - w - g.origin) * g.inv_spacing)), ivec3(0), top);
    ivec3 hi = clamp(ivec3(floor((x + w - g.origin) * g.inv_spacing)), ivec3(0), top);
    return pv_require(field, lo, hi, key);
}

// Marches one ray front to back: finds the nearest tube hit, then composites the context volume up to it.
// Returns 1 once the ray is done, or 0 when it needs bricks that are not resident: then s holds where to
// resume, and the sample it stopped at is redone from scratch, so a resumed ray computes exactly what an
// uninterrupted one does. Work counters count completed samples only, so they too match the in-core frame.
PV_INLINE int pv_trace_run(pv_field_t field, pv_grid g, pv_render_params p, vec3 o, vec3 d,
                           PV_INOUT(pv_ray_state) s, PV_INOUT(pv_ray_stats) stats) {
    float t0, t1;
    if (s.phase == PV_RAY_DONE) return 1;
    if (!pv_ray_box(o, d, p.box_lo, p.box_hi, t0, t1)) {
        s.phase = PV_RAY_DONE;
        return 1;
    }
    int nsteps = int((t1 - t0) / p.step) + 1;

    if (s.phase == PV_RAY_MARCH) {
        // A hit found from a seed at t lies no nearer than t - reach_back, so once the march passes
        // best + reach_back no later seed can win: that is this loop's early termination.
        float reach_back = p.newton.max_wander + PV_TUBE_REACH * p.radius;
        // Three nested loops ("while-while", Aila & Laine 2009). The innermost walks the samples inside one
        // topology node with a single mask read each; the middle one looks the next node up (and jumps over it
        // when it is empty and skip is hdda); the outer one runs the descent at a sample that seeds. SIMD lanes
        // that leave a loop wait at its exit for the rest, so a topology descent costs one pass per node and a
        // Newton descent one per round of seeds, not one per sample. That matters most on lavapipe, which runs
        // both sides of every branch under an execution mask and skips only loops that no lane continues.
        while (s.i < nsteps) {
            vec3 x = vec3(0.0f);
            float t = 0.0f;
            int seed = 0;
            while (s.i < nsteps) {
                t = t0 + (float(s.i) + 0.5f) * p.step;
                if (t > t1 || t > s.best + reach_back) { s.i = nsteps; break; }
                x = o + d * t;
                ivec3 cell;
                vec3 lt;
                if (!pv_locate(g, x, cell, lt)) { ++s.i; continue; }
                if (p.skip == PV_SKIP_NONE) { seed = 1; break; }
                int on, node;
                int dim = pv_probe(field, cell, on, node);
                if (p.skip == PV_SKIP_HDDA && dim > 1) { s.i = pv_skip_node(g, o, d, t0, p.step, s.i, cell, dim); continue; }
                // The samples in this node: a leaf's mask bits are one read each, an empty node has none set.
                ivec3 home = cell;
                int ext = dim == 1 ? 8 : dim;
                while (true) {
                    if (on != 0) { seed = 1; break; }
                    stats.samples += 1;
                    ++s.i;
                    if (s.i >= nsteps) break;
                    t = t0 + (float(s.i) + 0.5f) * p.step;
                    if (t > t1 || t > s.best + reach_back) { s.i = nsteps; break; }
                    x = o + d * t;
                    if (!pv_locate(g, x, cell, lt) || !pv_same_block(cell, home, ext)) break;
                    on = dim == 1 ? pv_node_bit(field, node, cell) : 0;
                }
                if (seed != 0) break;
            }
            if (seed == 0) break;
            if (pv_require_reach(field, g, p, x, t) == 0) return 0;
            vec3 n;
            int cls;
            float swirl;
            float th = pv_try_seed(field, g, p, o, d, x, t0, t1, s.best, n, cls, swirl);
            // A load outside the requested reach (which the wander bound rules out) still stays exact.
            if (pv_take_miss(field) != 0) return 0;
            stats.seeds += 1;
            if (th >= 0.0f) {
                stats.hits += 1;
                if (th < s.best) { s.best = th; s.best_n = n; s.best_cls = cls; s.best_swirl = swirl; }
            }
            stats.samples += 1;
            ++s.i;
        }
        s.phase = PV_RAY_DVR;
        s.i = 0;
    }

    if (p.dvr != 0) {
        float tend = min(s.best, t1);
        float step_vox = p.step / p.voxel;
        while (s.i < nsteps && s.alpha < 0.99f) {
            float t = t0 + (float(s.i) + 0.5f) * p.step;
            if (t > tend) break;
            ivec3 cell;
            vec3 lt;
            if (pv_locate(g, o + d * t, cell, lt)) {
                if (pv_require(field, cell, cell, t) == 0) return 0;
                vec4 c = pv_context_tf(p, pv_scalar_trilinear(pv_load_scalar_cell(field, cell), lt), step_vox);
                s.col += vec3(c.x, c.y, c.z) * ((1.0f - s.alpha) * c.w);
                s.alpha += (1.0f - s.alpha) * c.w;
            }
            ++s.i;
        }
    }
    s.phase = PV_RAY_DONE;
    return 1;
}

// The pixel of a finished ray: the visible tube shaded over the composited context and the background.
PV_INLINE pv_pixel pv_ray_pixel(pv_render_params p, pv_ray_state s, vec3 d) {
    pv_pixel px;
    vec3 col = s.col;
    float alpha = s.alpha;
    px.cls = PV_CLASS_NONE;
    px.depth = -1.0f;
    if (s.best_cls != PV_CLASS_NONE) {
        col += pv_shade(pv_tube_color(p, s.best_cls, s.best_swirl), s.best_n, d) * (1.0f - alpha);
        alpha = 1.0f;
        px.cls = s.best_cls;
        px.depth = s.best;
    }
    col += p.background * (1.0f - alpha);
    px.rgba = vec4(col, 1.0f);
    return px;
}

// One ray start to finish over data that is all resident.
PV_INLINE pv_pixel pv_trace(pv_field_t field, pv_grid g, pv_render_params p, vec3 o, vec3 d,
                            PV_INOUT(pv_ray_stats) stats) {
    pv_ray_state s = pv_ray_begin();
    pv_trace_run(field, g, p, o, d, s, stats);
    return pv_ray_pixel(p, s, d);
}

#endif  // PV_RAYCAST_H
