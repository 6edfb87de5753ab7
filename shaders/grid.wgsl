// Cell grid shared by binning and neighbour search. Positions outside the grid clamp to its
// border cells, which keeps every pair within reach in adjacent cells.

fn cell_coords(x: vec3<f32>) -> vec3<i32> {
    let c = vec3<i32>(floor((x - params.grid_origin) / params.cell_size));
    let hi = vec3<i32>(params.grid_dims) - vec3<i32>(1);
    return clamp(c, vec3<i32>(0), hi);
}

fn cell_index(c: vec3<i32>) -> u32 {
    let d = params.grid_dims;
    return (u32(c.z) * d.y + u32(c.y)) * d.x + u32(c.x);
}
