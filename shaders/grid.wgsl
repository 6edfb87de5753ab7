// Cell grid shared by binning and neighbour search. Positions outside the grid clamp to its
// border cells, which keeps every pair within reach in adjacent cells.

// The grid cell a particle is binned in: the cell of its position voxel (an arithmetic shift
// floors negative indices too), clamped to the grid.
fn cell_coords(voxel: vec3<i32>) -> vec3<i32> {
    let hi = vec3<i32>(params.grid_dims) - vec3<i32>(1);
    return clamp(voxel >> vec3<u32>(POSITION_SUBCELL_BITS), vec3<i32>(0), hi);
}

fn cell_index(c: vec3<i32>) -> u32 {
    let d = params.grid_dims;
    return (u32(c.z) * d.y + u32(c.y)) * d.x + u32(c.x);
}
