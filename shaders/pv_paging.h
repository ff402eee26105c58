// Out-of-core residency, shared by the shader (render.comp) and the CPU pager (render/paged_cpu_renderer.cpp):
// which bricks a sample requests, which it pins, and when it must stop. Both backends run this one source, so
// they make the same requests and the pager (render/brick_pager.h) sees the same protocol from either.
//
// Needs pv_topology.h's PNanoVDB and, from the includer:
//   PV_LAZY_REACH                                              0 when no sample's reach can exceed PV_EAGER_LEAVES
//                                                              leaves (the lazy tracking then compiles away)
//   int pv_page_leaf(pv_field_t f, ivec3 cell, out int slot)   leaf holding the cell (-1: none) and its pool
//                                                              slot (-1: not resident)
//   void pv_page_request(pv_field_t f, int leaf, float key)   ask for the leaf's brick; smaller keys first
//   void pv_page_mark(pv_field_t f, int slot)                  usage mark of this pass, for LRU eviction
#ifndef PV_PAGING_H
#define PV_PAGING_H

PV_INLINE int pv_page_leaf(pv_field_t f, ivec3 c, PV_OUT(int) slot);
PV_INLINE void pv_page_request(pv_field_t f, int leaf, float key);
PV_INLINE void pv_page_mark(pv_field_t f, int slot);

// One ray's residency bookkeeping while it runs (a shader global, a member of the CPU worker's view).
struct pv_page_track {
    int missed;    // a cell load found its brick paged out since the last pv_track_take_miss
    int lazy;      // this sample's reach is tracked lazily (wider than PV_EAGER_LEAVES)
    float key;     // the sample's priority key, for lazy requests and pins
    int ntouched;  // resident leaves the lazily tracked descent has read
    int touched[PV_TOUCH_MAX];
    // The last eager reach (in leaves) found wholly resident this pass: residency changes only between passes,
    // and its leaves are already marked, so the next sample with the same reach needs no lookups.
    int ready;
    ivec3 ready_lo;
    ivec3 ready_hi;
};

// Whether this sample's reach is tracked lazily. PV_LAZY_REACH first: where it is 0 the compiler drops every
// lazy branch (lavapipe would otherwise run them under a mask at every cell load).
PV_INLINE bool pv_track_is_lazy(PV_INOUT(pv_page_track) t) { return PV_LAZY_REACH != 0 && t.lazy != 0; }

PV_INLINE pv_page_track pv_track_begin() {
    pv_page_track t;
    t.missed = 0;
    t.lazy = 0;
    t.key = 0.0f;
    t.ntouched = 0;
    for (int i = 0; i < PV_TOUCH_MAX; ++i) t.touched[i] = -1;
    t.ready = 0;
    t.ready_lo = ivec3(0, 0, 0);
    t.ready_hi = ivec3(0, 0, 0);
    return t;
}

// pv_require's answer for the leaves holding cells [lo, hi]. A reach of at most PV_EAGER_LEAVES leaves is
// requested whole when any brick is missing, resident leaves too: the host pins those, so once the missing ones
// arrive the sample finds all of its bricks together. A wider reach (anisotropic grids) is tracked lazily: the
// descent records what it reads and pv_track_take_miss pins that on a miss.
PV_INLINE int pv_track_require(pv_field_t f, PV_INOUT(pv_page_track) t, ivec3 lo, ivec3 hi, float key) {
    ivec3 a = ivec3(lo.x >> 3, lo.y >> 3, lo.z >> 3), b = ivec3(hi.x >> 3, hi.y >> 3, hi.z >> 3);
    t.lazy = PV_LAZY_REACH != 0 && (b.x - a.x + 1) * (b.y - a.y + 1) * (b.z - a.z + 1) > PV_EAGER_LEAVES ? 1 : 0;
    t.key = key;
    t.ntouched = 0;
    if (pv_track_is_lazy(t)) return 1;
    if (t.ready != 0 && a == t.ready_lo && b == t.ready_hi) return 1;
    int ready = 1;
    for (int z = a.z; z <= b.z; ++z)
        for (int y = a.y; y <= b.y; ++y)
            for (int x = a.x; x <= b.x; ++x) {
                int slot;
                int leaf = pv_page_leaf(f, ivec3(x * 8, y * 8, z * 8), slot);
                if (leaf < 0) continue;
                if (slot < 0) ready = 0;
                else pv_page_mark(f, slot);
            }
    if (ready != 0) {
        t.ready = 1;
        t.ready_lo = a;
        t.ready_hi = b;
        return 1;
    }
    for (int z = a.z; z <= b.z; ++z)
        for (int y = a.y; y <= b.y; ++y)
            for (int x = a.x; x <= b.x; ++x) {
                int slot;
                int leaf = pv_page_leaf(f, ivec3(x * 8, y * 8, z * 8), slot);
                if (leaf >= 0) pv_page_request(f, leaf, key);
            }
    return 0;
}

// The pool slot of the cell's brick for a load, or -1: no leaf there, or paged out (then it is requested and
// the miss flagged). Resident leaves of a lazily tracked descent are marked used and remembered for pinning.
PV_INLINE int pv_track_slot(pv_field_t f, PV_INOUT(pv_page_track) t, ivec3 c) {
    int slot;
    int leaf = pv_page_leaf(f, c, slot);
    if (leaf < 0) return -1;
    if (slot < 0) {
        // Outside any requested reach (which the wander bound rules out) the key 0 still gets it served.
        pv_page_request(f, leaf, pv_track_is_lazy(t) ? t.key : 0.0f);
        t.missed = 1;
        return -1;
    }
    if (pv_track_is_lazy(t)) {
        pv_page_mark(f, slot);
        bool seen = false;
        for (int i = 0; i < t.ntouched; ++i) seen = seen || t.touched[i] == leaf;
        if (!seen && t.ntouched < PV_TOUCH_MAX) {
            t.touched[t.ntouched] = leaf;
            t.ntouched += 1;
        }
    }
    return slot;
}

// pv_take_miss: whether a load missed since the last call. A lazily tracked descent pins what it read before
// the miss, so its redo finds those leaves and the missing one together.
PV_INLINE int pv_track_take_miss(pv_field_t f, PV_INOUT(pv_page_track) t) {
    int m = t.missed;
    t.missed = 0;
    if (m != 0 && pv_track_is_lazy(t))
        for (int i = 0; i < t.ntouched; ++i) pv_page_request(f, t.touched[i], t.key);
    return m;
}

#endif  // PV_PAGING_H
