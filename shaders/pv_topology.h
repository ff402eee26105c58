// Topology queries over the container's NanoVDB Mask grid, through PNanoVDB, shared by the shader and the CPU.
//
// Include PNanoVDB.h first (PNANOVDB_GLSL in the shader, PNANOVDB_C in C++); the grid sits at byte 0 of buf.
#ifndef PV_TOPOLOGY_H
#define PV_TOPOLOGY_H

// Looks up `cell` and returns the edge length in cells of the node the lookup ended in: 1 inside an allocated
// leaf (then leaf is its index in NanoVDB leaf order, node its byte address and is_on its mask bit), 8, 128 or
// 4096 for empty tiles.
//
// One straight descent root -> upper -> lower -> leaf through PNanoVDB's node accessors, the answers of
// pnanovdb_readaccessor_get_dim and _is_active in one pass. The read accessor's cache does not pay here: every
// lookup starts afresh, and lavapipe, which runs both sides of each branch under an execution mask, would walk
// the cached and the uncached paths of both calls for every sample (3x this descent's reads).
PV_INLINE int pv_topo_find(pnanovdb_buf_t buf, ivec3 cell, PV_OUT(int) leaf, PV_OUT(int) node, PV_OUT(int) is_on) {
    leaf = -1;
    node = 0;
    is_on = 0;
    pnanovdb_grid_handle_t grid;
    grid.address = pnanovdb_address_null();
    pnanovdb_tree_handle_t tree = pnanovdb_grid_get_tree(buf, grid);
    pnanovdb_root_handle_t root = pnanovdb_tree_get_root(buf, tree);
    pnanovdb_coord_t ijk;
    ijk.x = cell.x;
    ijk.y = cell.y;
    ijk.z = cell.z;
    pnanovdb_root_tile_handle_t tile = pnanovdb_root_find_tile(PNANOVDB_GRID_TYPE_MASK, buf, root, PNANOVDB_REF(ijk));
    if (pnanovdb_address_is_null(tile.address) || pnanovdb_int64_is_zero(pnanovdb_root_tile_get_child(buf, tile)))
        return 4096;
    pnanovdb_upper_handle_t upper = pnanovdb_root_get_child(PNANOVDB_GRID_TYPE_MASK, buf, root, tile);
    pnanovdb_uint32_t n = pnanovdb_upper_coord_to_offset(PNANOVDB_REF(ijk));
    if (!pnanovdb_upper_get_child_mask(buf, upper, n)) return 128;
    pnanovdb_lower_handle_t lower = pnanovdb_upper_get_child(PNANOVDB_GRID_TYPE_MASK, buf, upper, n);
    n = pnanovdb_lower_coord_to_offset(PNANOVDB_REF(ijk));
    if (!pnanovdb_lower_get_child_mask(buf, lower, n)) return 8;
    pnanovdb_leaf_handle_t lh = pnanovdb_lower_get_child(PNANOVDB_GRID_TYPE_MASK, buf, lower, n);
    // Leaves are stored back to back after node_offset_leaf, so the address gives the leaf's index.
    pnanovdb_uint32_t first = tree.address.byte_offset + pnanovdb_uint64_low(pnanovdb_tree_get_node_offset_leaf(buf, tree));
    pnanovdb_uint32_t size = PNANOVDB_GRID_TYPE_GET(PNANOVDB_GRID_TYPE_MASK, leaf_size);
    node = int(lh.address.byte_offset);
    leaf = int((lh.address.byte_offset - first) / size);
    is_on = pnanovdb_leaf_get_value_mask(buf, lh, pnanovdb_leaf_coord_to_offset(PNANOVDB_REF(ijk))) ? 1 : 0;
    return 1;
}

PV_INLINE int pv_topo_lookup(pnanovdb_buf_t buf, ivec3 cell, PV_OUT(int) leaf, PV_OUT(int) is_on) {
    int node;
    return pv_topo_find(buf, cell, leaf, node, is_on);
}

// The mask bit of a cell in the leaf at byte address `node` (from pv_topo_find): one read, no descent.
PV_INLINE int pv_topo_leaf_bit(pnanovdb_buf_t buf, int node, ivec3 cell) {
    pnanovdb_leaf_handle_t lh;
    lh.address.byte_offset = pnanovdb_uint32_t(node);
    pnanovdb_coord_t ijk;
    ijk.x = cell.x;
    ijk.y = cell.y;
    ijk.z = cell.z;
    return pnanovdb_leaf_get_value_mask(buf, lh, pnanovdb_leaf_coord_to_offset(PNANOVDB_REF(ijk))) ? 1 : 0;
}

#endif  // PV_TOPOLOGY_H
