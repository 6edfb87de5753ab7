// Passes "build_neighbors" and "carry_history": Verlet lists with a skin, sorted by particle
// id, and the per-contact history carried from the old lists to the new ones by pair.

@compute @workgroup_size(WORKGROUP_SIZE)
fn build_neighbors(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    let pi = pos[i];
    let ci = pos_cell[i].xyz;
    let home = cell_coords(ci);
    let dims = vec3<i32>(params.grid_dims);
    var list: array<u32, MAX_NEIGHBORS>;
    var count = 0u;
    var found = 0u;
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
            cz = (cz + dims.z) % dims.z;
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
                    let pj = pos[j];
                    let d = separation(ci, pi.xyz, pos_cell[j].xyz, pj.xyz);
                    let reach = pi.w + pj.w + params.skin;
                    if (dot(d, d) >= reach * reach) {
                        continue;
                    }
                    found = found + 1u;
                    if (count == MAX_NEIGHBORS) {
                        continue;
                    }
                    // Insertion keeps the list sorted by id.
                    var at = count;
                    while (at > 0u && list[at - 1u] > j) {
                        list[at] = list[at - 1u];
                        at = at - 1u;
                    }
                    list[at] = j;
                    count = count + 1u;
                }
            }
        }
    }
    if (found > MAX_NEIGHBORS) {
        atomicMax(&flags[0], found);
    }
    var first_owned = count;
    for (var s = 0u; s < count; s = s + 1u) {
        nbr_new[slot_index(i, s)] = list[s];
        if (list[s] > i && first_owned == count) {
            first_owned = s;
        }
    }
    nbr_count_new[i] = count;
    nbr_first_owned[i] = first_owned;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn carry_history(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_free) {
        return;
    }
    let old_count = nbr_count[i];
    var old_s = 0u;
    for (var s = 0u; s < nbr_count_new[i]; s = s + 1u) {
        let j = nbr_new[slot_index(i, s)];
        let slot = slot_index(i, s);
        if (j < i) {
            continue; // the owner j carries the history and knows this slot
        }
        // Both lists are sorted: a merge walk finds the pair's old slot.
        while (old_s < old_count && nbr[slot_index(i, old_s)] < j) {
            old_s = old_s + 1u;
        }
        if (old_s < old_count && nbr[slot_index(i, old_s)] == j) {
            hist_a_new[slot] = hist_a[slot_index(i, old_s)];
            hist_b_new[slot] = hist_b[slot_index(i, old_s)];
            if (MODEL_ADHESION) {
                hist_c_new[slot] = hist_c[slot_index(i, old_s)];
            }
        } else {
            hist_a_new[slot] = vec4<f32>(0.0);
            hist_b_new[slot] = vec4<f32>(0.0);
            if (MODEL_ADHESION) {
                hist_c_new[slot] = vec4<f32>(0.0);
            }
        }
        // The partner's slot that lists i (the cut-off is symmetric); walls have no lists and
        // get the sink slot, which nothing reads.
        var other = spare_slot();
        if (j < params.n_free) {
            for (var p = 0u; p < nbr_count_new[j]; p = p + 1u) {
                if (nbr_new[slot_index(j, p)] == i) {
                    other = slot_index(j, p);
                    break;
                }
            }
        }
        partner[slot] = other;
    }
}
