// Topology queries over the container's NanoVDB Mask grid, through PNanoVDB, shared by the shader and the CPU.
//
// Include PNanoVDB.h first (PNANOVDB_GLSL in the shader, PNANOVDB_C in C++); the grid sits at byte 0 of buf.
#ifndef PV_TOPOLOGY_H
#define PV_TOPOLOGY_H

// Looks up `cell` and returns the edge length in cells of the node the lookup ended in: 1 inside an allocated
// leaf (then leaf is its index in NanoVDB leaf order and is_on its mask bit), 8, 128 or 4096 for empty tiles.
PV_INLINE int pv_topo_lookup(pnanovdb_buf_t buf, ivec3 cell, PV_OUT(int) leaf, PV_OUT(int) is_on) {
    pnanovdb_grid_handle_t grid;
    grid.address = pnanovdb_address_null();
    pnanovdb_tree_handle_t tree = pnanovdb_grid_get_tree(buf, grid);
    pnanovdb_root_handle_t root = pnanovdb_tree_get_root(buf, tree);
    pnanovdb_readaccessor_t acc;
    pnanovdb_readaccessor_init(PNANOVDB_REF(acc), root);
    pnanovdb_coord_t ijk;
    ijk.x = cell.x;
    ijk.y = cell.y;
    ijk.z = cell.z;
    int dim = int(pnanovdb_readaccessor_get_dim(PNANOVDB_GRID_TYPE_MASK, buf, PNANOVDB_REF(acc), PNANOVDB_REF(ijk)));
    leaf = -1;
    is_on = 0;
    if (dim == 1) {
        // The lookup cached the leaf in the accessor; leaves are stored back to back after node_offset_leaf.
        pnanovdb_uint32_t first = tree.address.byte_offset + pnanovdb_uint64_low(pnanovdb_tree_get_node_offset_leaf(buf, tree));
        pnanovdb_uint32_t size = PNANOVDB_GRID_TYPE_GET(PNANOVDB_GRID_TYPE_MASK, leaf_size);
        leaf = int((acc.leaf.address.byte_offset - first) / size);
        is_on = pnanovdb_readaccessor_is_active(PNANOVDB_GRID_TYPE_MASK, buf, PNANOVDB_REF(acc), PNANOVDB_REF(ijk)) ? 1 : 0;
    }
    return dim;
}

#endif  // PV_TOPOLOGY_H
