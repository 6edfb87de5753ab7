// Passes of a list rebuild, after the binning: "count_neighbors", "scan_neighbors",
// "fill_neighbors", "link_partners" and "carry_history". Verlet pairs with a skin, stored once
// per pair (pair-major): free particle i owns its pairs with every higher id (walls included),
// sorted by partner, at pair_start[i] .. pair_start[i + 1]; and lists, at ref_start[i] ..
// ref_start[i + 1], the pairs whose partner it is, by owner id. Each contact's history is
// carried from the old pairs to the new ones by pair.

struct NeighborCounts {
    owned: u32,   // higher ids within reach: pairs i owns
    lower: u32,   // lower ids within reach (all free): pairs i gathers from
}

// Visits i's neighbours within reach (r_i + r_j + skin). With `fill`, writes the owned ones
// into pair_partner_new from pair_start_new[i] and the lower ones (their ids, for
// `link_partners` to replace by pair indices) into ref_pair from ref_start[i], each sorted by id
// by insertion. The same positions give the same counts in both passes, and the host has made
// room for them (`scan_neighbors` totals) before the filling pass runs.
fn visit_neighbors(i: u32, fill: bool) -> NeighborCounts {
    // Positions from the mirrors (src/gpu/mirrors.rs): a candidate costs a texel gather, not
    // a loop over the lanes per word.
    let here = mirror_texel(i);
    let pi = textureLoad(pos_mirror, here, 0);
    let ci = textureLoad(pos_cell_mirror, here, 0).xyz;
    let home = cell_coords(ci);
    let dims = vec3<i32>(params.grid_dims);
    var counts = NeighborCounts(0u, 0u);
    var owned_base = 0u;
    var lower_base = 0u;
    if (fill) {
        owned_base = pair_start_new[i];
        lower_base = ref_start[i];
    }
    // A periodic axis of fewer than 3 cells would visit a cell twice: scan its distinct cells.
    var dz_lo = -1;
    var dz_hi = 1;
    if (params.periodic_z == 1u && dims.z < 3) {
        dz_lo = 0;
        dz_hi = dims.z - 1;
    }
    for (var dz = dz_lo; dz <= dz_hi; dz = dz + 1) {
        var cz = home.z + dz;
        if (params.periodic_z == 1u) {
            cz = cz + select(0, dims.z, cz < 0) - select(0, dims.z, cz >= dims.z); // |dz| <= 1
        } else if (cz < 0 || cz >= dims.z) {
            continue;
        }
        for (var dy = -1; dy <= 1; dy = dy + 1) {
            let cy = home.y + dy;
            if (cy < 0 || cy >= dims.y) {
                continue;
            }
            for (var dx = -1; dx <= 1; dx = dx + 1) {
                let cx = home.x + dx;
                if (cx < 0 || cx >= dims.x) {
                    continue;
                }
                let cell = cell_index(vec3<i32>(cx, cy, cz));
                for (var k = cell_start[cell]; k < cell_start[cell + 1u]; k = k + 1u) {
                    let j = cell_sorted[k];
                    if (j == i) {
                        continue;
                    }
                    let texel = mirror_texel(j);
                    let pj = textureLoad(pos_mirror, texel, 0);
                    let cj = textureLoad(pos_cell_mirror, texel, 0).xyz;
                    let d = separation(ci, pi.xyz, cj, pj.xyz);
                    let reach = pi.w + pj.w + params.skin;
                    if (dot(d, d) >= reach * reach) {
                        continue;
                    }
                    if (j > i) {
                        if (fill) {
                            var at = counts.owned;
                            while (at > 0u && pair_partner_new[owned_base + at - 1u] > j) {
                                pair_partner_new[owned_base + at] = pair_partner_new[owned_base + at - 1u];
                                at = at - 1u;
                            }
                            pair_partner_new[owned_base + at] = j;
                        }
                        counts.owned = counts.owned + 1u;
                    } else {
                        if (fill) {
                            var at = counts.lower;
                            while (at > 0u && ref_pair[lower_base + at - 1u] > j) {
                                ref_pair[lower_base + at] = ref_pair[lower_base + at - 1u];
                                at = at - 1u;
                            }
                            ref_pair[lower_base + at] = j;
                        }
                        counts.lower = counts.lower + 1u;
                    }
                }
            }
        }
    }
    return counts;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn count_neighbors(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    let counts = visit_neighbors(i, false);
    pair_count[i] = counts.owned;
    ref_count[i] = counts.lower;
}

// One workgroup: exclusive prefix sums of the owned and the lower counts into pair_start_new
// and ref_start (each thread a contiguous chunk; chunk sums scanned in shared memory,
// grid.wgsl), and their totals into flags[2] and flags[3], which the host reads to make room.
@compute @workgroup_size(SCAN_THREADS)
fn scan_neighbors(@builtin(local_invocation_id) lid: vec3<u32>) {
    let t = lid.x;
    let n = params.n_free;
    let chunk = (n + SCAN_THREADS - 1u) / SCAN_THREADS;
    let start = min(t * chunk, n);
    let end = min(start + chunk, n);
    var sum = vec2<u32>(0u);
    for (var i = start; i < end; i = i + 1u) {
        sum = sum + vec2<u32>(pair_count[i], ref_count[i]);
    }
    let inclusive = scan_chunk_sums(t, sum);
    var running = inclusive - sum;
    for (var i = start; i < end; i = i + 1u) {
        pair_start_new[i] = running.x;
        ref_start[i] = running.y;
        running = running + vec2<u32>(pair_count[i], ref_count[i]);
    }
    if (t == SCAN_THREADS - 1u) {
        pair_start_new[n] = inclusive.x;
        ref_start[n] = inclusive.y;
        atomicStore(&flags[2], inclusive.x);
        atomicStore(&flags[3], inclusive.y);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn fill_neighbors(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    _ = visit_neighbors(i, true);
}

// Replaces each lower neighbour id in i's partner listings by the index of the pair (owner
// that id, partner i): a binary search of the owner's sorted partners (the cut-off is
// symmetric, so the owner lists i).
@compute @workgroup_size(WORKGROUP_SIZE)
fn link_partners(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    for (var r = ref_start[i]; r < ref_start[i + 1u]; r = r + 1u) {
        let owner = ref_pair[r];
        var lo = pair_start_new[owner];
        var hi = pair_start_new[owner + 1u];
        while (lo < hi) {
            let mid = (lo + hi) / 2u;
            if (pair_partner_new[mid] < i) {
                lo = mid + 1u;
            } else {
                hi = mid;
            }
        }
        ref_pair[r] = lo;
    }
}

// The old histories wait in the pairs' effect buffers (the host copies them there: those
// buffers are cleared after every rebuild anyway, so the carry needs no second set of history
// buffers): `a` in pair_force, `b`'s bits in pair_torque, `c` in pair_heat.
@compute @workgroup_size(WORKGROUP_SIZE)
fn carry_history(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    let old_end = pair_start[i + 1u];
    var old_p = pair_start[i];
    for (var p = pair_start_new[i]; p < pair_start_new[i + 1u]; p = p + 1u) {
        let j = pair_partner_new[p];
        // Both lists are sorted: a merge walk finds the pair's old index.
        while (old_p < old_end && partner_id(pair_partner[old_p]) < j) {
            old_p = old_p + 1u;
        }
        if (old_p < old_end && partner_id(pair_partner[old_p]) == j) {
            // The old word's PAIR_OPEN bit goes with the history it describes.
            pair_partner_new[p] = pair_partner[old_p];
            hist_a[p] = pair_force[old_p];
            hist_b[p] = bitcast<vec4<u32>>(pair_torque[old_p]);
            if (MODEL_ADHESION) {
                hist_c[p] = pair_heat[old_p];
            }
        } else {
            hist_a[p] = vec4<f32>(0.0);
            hist_b[p] = vec4<u32>(0u);
            if (MODEL_ADHESION) {
                hist_c[p] = vec2<f32>(0.0);
            }
        }
    }
}
