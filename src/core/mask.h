// The PV mask: Bernstein face culling, one test per face, and the per-cell flag dilated by the tube radius.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "core/cell_bits.h"
#include "core/fields.h"
#include "core/kernel.h"

namespace pv {

// Corner values of the face with normal `axis` at node (i,j,k), in the kernel's face order: corner a + 2b sits
// at face coordinates (a, b), where u runs along the first other axis and v along the second.
void faceCorners(const FieldSet& fs, int axis, int i, int j, int k, pvk::vec3 v[4], pvk::vec3 w[4]);

// World position of face coordinates (u, v) on that face.
Vec3d facePoint(const Lattice& L, int axis, int i, int j, int k, double u, double v);

// One flag per face: 1 when the face's Bernstein patch may vanish. Face (axis, i, j, k) is stored at
// faceIndex(axis, i, j, k); the faces of axis a exist for node index [0, dims[a]) along a and cell index along the others.
struct FaceFlags {
    Dims dims;
    std::vector<std::uint8_t> flags[3];
    std::size_t faceIndex(int axis, int i, int j, int k) const;
    bool mayVanish(int axis, int i, int j, int k) const { return flags[axis][faceIndex(axis, i, j, k)] != 0; }
};

FaceFlags computeFaceFlags(const FieldSet& fs);

// Per-node sign codes of f = v x w (pvk::pv_sign_code), one byte per node, laid out like a FieldBox.
struct CodeBox {
    const std::uint8_t* data = nullptr;
    Dims lo{0, 0, 0}, size{0, 0, 0};
    const std::uint8_t* at(int i, int j, int k) const {
        return data + (std::size_t(k - lo[2]) * std::size_t(size[1]) + std::size_t(j - lo[1])) * std::size_t(size[0]) +
               std::size_t(i - lo[0]);
    }
};

// The sign codes of `count` consecutive nodes, from their v and w (3 floats each); kNoFluidCode for a node whose v
// or w is not finite (a solid or blanked node, README "Solids"): a face touching one is culled.
constexpr std::uint8_t kNoFluidCode = 0x40;
void signCodeRow(const float* v, const float* w, int count, std::uint8_t* out);

// The flags of `count` faces with normal `axis` along x from node (i0, j, k): out[q] for the face at (i0 + q, j, k).
// v, w and their codes may be boxes of the lattice (the streaming converter's windows) holding every corner.
void faceRow(const FieldBox& v, const FieldBox& w, const CodeBox& codes, int axis, int i0, int j, int k, int count,
             std::uint8_t* out);

struct PvMask {
    Dims cells{0, 0, 0};                // dims - 1
    std::vector<std::uint8_t> active;   // per cell, x fastest: 1 = may hold (or lie within a radius of) a PV line
    Dims dilation{0, 0, 0};             // cells added in each axis
    double rawFraction = 0;             // active cells before dilation
    double activeFraction = 0;          // after dilation
    std::uint64_t solidCells = 0;       // cells with a corner that is no fluid: never active
    std::uint64_t droppedCells = 0;     // candidates of weak lines the strength hysteresis dropped: never active
    std::size_t cellIndex(int i, int j, int k) const { return (std::size_t(k) * cells[1] + j) * cells[0] + i; }
    bool at(int i, int j, int k) const { return active[cellIndex(i, j, k)] != 0; }
};

// The strength criterion per cell (pvk::pv_cell_strong on the cell's 8 corners of v): the kernel's verdict, bit
// for bit. minRate is strengthRate(...); 0 admits every cell.
bool cellStrong(const FieldBox& v, int i, int j, int k, const pvk::vec3& invSpacing, float minRate);

// Clears the bits of cell plane k whose cells fail the strength criterion; v must hold node planes k and k + 1.
void clearWeakCells(BitPlane& cells, const FieldBox& v, int k, const Lattice& L, float minRate);

// Keeps only the faces next to a cell lines are drawn in (a candidate of a kept group, see computeMask): the
// explicit extraction then finds the lines the renderer draws. With `active` (a container's mask, whose groups the
// converter resolved over the whole field), the candidates that the mask holds instead.
void keepStrongFaces(FaceFlags& faces, const FieldSet& fs, float minRate,
                     const std::function<bool(int, int, int)>& active = {});

// Dilates a dense per-cell flag array (x fastest, dims c) by d[a] cells along each axis.
void dilateBox(std::vector<std::uint8_t>& cells, const Dims& c, const Dims& d);

// The cells the mask is dilated by along each axis for tubes of `radius` (world units): ceil(radius / spacing), at
// most the cell count, since a dilation past the grid changes nothing (and would cost time for nothing). Throws
// pv::Error for a radius that is not positive and finite or that exceeds the domain's diagonal: no tube of that
// size can be meant.
Dims maskDilation(double radius, const Lattice& L);

// Whether all 8 corners of cell (i, j, k) hold flow (finite v and w).
bool cellFluid(const FieldBox& v, const FieldBox& w, int i, int j, int k);

// A cell is a candidate when any of its six faces may vanish, its corners are fluid and it passes the strength
// criterion at minRate (0: every cell passes); with minRate > 0 only the candidates of groups that reach
// kStrongFactor * minRate stay (CellComponents). These are dilated by `radius` (world units), and then the cells
// that are no fluid and the dropped candidates are cleared again: the kernel accepts a root only in a candidate cell
// that is active, so a dropped line is never drawn, whatever the skip mode (shaders/pv_raycast.h, pv_try_seed).
PvMask computeMask(const FieldSet& fs, double radius, float minRate = 0);
PvMask computeMask(const FieldSet& fs, const FaceFlags& faces, double radius, float minRate = 0);

}  // namespace pv
