// boxFields decodes the leaves over a box; restrictToActive looks the box's cells up in the container's mask.
#include "container/box_fields.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "container/sparse_source.h"
#include "core/error.h"

namespace pv {

FieldSet boxFields(const PvbFile& file, const NodeBox& box) {
    const PvbInfo& info = file.info();
    const Lattice& W = info.lattice;
    if (!NodeBox{{0, 0, 0}, W.dims}.contains(box) || box.nodeCount() == 0)
        throw Error("boxFields: the box does not lie in the container's lattice");
    Lattice L = W;
    L.dims = box.size;
    L.origin = W.world(box.lo[0], box.lo[1], box.lo[2]);
    FieldSet fs = containerFields(info, L);

    // The leaves whose 9^3 nodes meet the box, decoded in parallel, then copied in one thread: neighbouring bricks
    // share border nodes, and one writer keeps that free of races.
    const auto* leaves = file.mask().tree().getFirstLeaf();
    std::vector<std::size_t> hit;
    for (std::size_t n = 0; n < file.leafCount(); ++n) {
        nanovdb::Coord o = leaves[n].origin();
        bool meets = true;
        for (int a = 0; a < 3; ++a) meets = meets && o[a] <= box.lo[a] + box.size[a] - 1 && o[a] + kLeafDim >= box.lo[a];
        if (meets) hit.push_back(n);
    }
    std::vector<Brick> bricks(hit.size());
    tbb::parallel_for(std::size_t(0), hit.size(), [&](std::size_t q) { file.readBrick(hit[q], bricks[q]); });
    for (std::size_t q = 0; q < hit.size(); ++q) {
        nanovdb::Coord o = leaves[hit[q]].origin();
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::max(o[a], box.lo[a]);
            hi[a] = std::min(o[a] + kLeafDim, box.lo[a] + box.size[a] - 1);
        }
        const Brick& b = bricks[q];
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x) {
                    copyBrickNode(b, Brick::node(x - o[0], y - o[1], z - o[2]), fs, x - box.lo[0], y - box.lo[1],
                                  z - box.lo[2]);
                }
    }
    return fs;
}

std::function<bool(int, int, int)> maskActive(const PvbFile& file, const Dims& offset) {
    const Dims whole = file.info().lattice.dims;
    const pnanovdb_buf_t buf = maskBuffer(file);
    return [whole, buf, offset](int i, int j, int k) {
        i += offset[0], j += offset[1], k += offset[2];
        if (i < 0 || j < 0 || k < 0 || i >= whole[0] - 1 || j >= whole[1] - 1 || k >= whole[2] - 1) return false;
        int leaf = -1, on = 0;
        pvk::pv_topo_lookup(buf, pvk::ivec3(i, j, k), leaf, on);
        return on != 0;
    };
}

void restrictToActive(FaceFlags& faces, const PvbFile& file, const Dims& offset) {
    const auto active = maskActive(file, offset);
    const Dims& n = faces.dims;
    for (int a = 0; a < 3; ++a) {
        int hx = a == 0 ? n[0] : n[0] - 1, hy = a == 1 ? n[1] : n[1] - 1, hz = a == 2 ? n[2] : n[2] - 1;
        tbb::parallel_for(0, hz, [&](int k) {
            for (int j = 0; j < hy; ++j)
                for (int i = 0; i < hx; ++i) {
                    std::uint8_t& f = faces.flags[a][faces.faceIndex(a, i, j, k)];
                    if (!f) continue;
                    int c[3] = {i, j, k};
                    bool upper = active(c[0], c[1], c[2]);
                    c[a] -= 1;
                    if (!upper && !active(c[0], c[1], c[2])) f = 0;
                }
        });
    }
}

}  // namespace pv
