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

// The scans of a rebuild (bin_scan, scan_neighbors) run as one workgroup of SCAN_THREADS:
// each thread sums a contiguous chunk, and the chunk sums (two counts at once) are scanned
// here in shared memory. Returns the inclusive prefix of thread t's chunk sums.
var<workgroup> scan_partial: array<vec2<u32>, SCAN_THREADS>;

fn scan_chunk_sums(t: u32, sum: vec2<u32>) -> vec2<u32> {
    scan_partial[t] = sum;
    workgroupBarrier();
    for (var offset = 1u; offset < SCAN_THREADS; offset = offset * 2u) {
        var add = vec2<u32>(0u);
        if (t >= offset) {
            add = scan_partial[t - offset];
        }
        workgroupBarrier();
        scan_partial[t] = scan_partial[t] + add;
        workgroupBarrier();
    }
    return scan_partial[t];
}
