// Passes "bin_count", "bin_scan", "bin_scatter": counting sort of all particles into grid
// cells (integer atomics only). The order inside a cell is not deterministic, and need not be:
// neighbour lists are sorted by particle id afterwards.

@compute @workgroup_size(WORKGROUP_SIZE)
fn bin_count(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_total) {
        return;
    }
    // The position from the mirrors (src/gpu/mirrors.rs): gathers, not loops over the lanes.
    let here = mirror_texel(i);
    let voxel = textureLoad(pos_cell_mirror, here, 0).xyz;
    let cell = cell_index(cell_coords(voxel));
    // Where the lists are built from, for the skin check (reduce.wgsl).
    pos_build[i] = vec4<f32>(relative_position(voxel, textureLoad(pos_mirror, here, 0).xyz), 0.0);
    cell_of[i] = cell;
    cell_rank[i] = atomicAdd(&cell_count[cell], 1u);
}

// One workgroup: each thread sums a contiguous chunk of cells, the chunk sums are scanned in
// shared memory (grid.wgsl), then each thread writes its chunk's exclusive prefix.
@compute @workgroup_size(SCAN_THREADS)
fn bin_scan(@builtin(local_invocation_id) lid: vec3<u32>) {
    let t = lid.x;
    let n = params.n_cells;
    let chunk = (n + SCAN_THREADS - 1u) / SCAN_THREADS;
    let start = min(t * chunk, n);
    let end = min(start + chunk, n);
    var sum = 0u;
    for (var c = start; c < end; c = c + 1u) {
        sum = sum + atomicLoad(&cell_count[c]);
    }
    let inclusive = scan_chunk_sums(t, vec2<u32>(sum, 0u)).x;
    var running = inclusive - sum;
    for (var c = start; c < end; c = c + 1u) {
        cell_start[c] = running;
        running = running + atomicLoad(&cell_count[c]);
    }
    if (t == SCAN_THREADS - 1u) {
        cell_start[n] = inclusive;
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn bin_scatter(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_total) {
        return;
    }
    cell_sorted[cell_start[cell_of[i]] + cell_rank[i]] = i;
}
