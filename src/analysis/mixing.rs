//! Mixing measures (section 2.2.2): Intensity of Segregation (eq. 2.43), the Lacey (2.44) and
//! Poole (2.45) indices of one species of a pair over square sampling cells of the
//! cross-section, and the mixing rate k_mix from IS = C_0 exp(−2π k_mix t) (eq. 6.1).
//!
//! The concentration of a cell is the tracer's share of the pair's particle volume in it
//! (particles of other species — Janus particles, aids — are not counted), so that an
//! equal-volume mixture segregates towards IS = 0.5 whatever the size ratio, as the reference
//! says of eq. 2.43 (its free-flowing β = 0.5 mixtures reach IS = 0.38, above the 0.31 a number
//! concentration could reach at 8 small particles per large one). σ²_SEG = ⟨C⟩(1 − ⟨C⟩) is the
//! fully segregated variance at the bed's actual composition ⟨C⟩, and σ²_MIX = σ²_SEG / n̄ that
//! of a random mixture with the sampled cells' mean particle count n̄ (exact for equal
//! sizes; for unequal sizes an estimate).

use crate::state::Particles;

pub use crate::scene::output::{SampleScale, CELL_DIAMETERS, MIN_PER_CELL};

/// Mixing of one species of a pair at one instant.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mixing {
    /// Intensity of Segregation σ (eq. 2.43).
    pub intensity_of_segregation: f64,
    /// Lacey index (eq. 2.44): 0 segregated, 1 randomly mixed.
    pub lacey: f64,
    /// Poole index (eq. 2.45): 1 randomly mixed, larger when segregated.
    pub poole: f64,
    /// Sampled cells.
    pub cells: usize,
}

/// Mixing of `pair.0` (the tracer) with `pair.1` among the free particles, on `scale`.
pub fn mixing(p: &Particles, pair: (u32, u32), scale: &SampleScale) -> Option<Mixing> {
    use std::collections::BTreeMap;
    // Per cell: particles of the pair, the pair's volume, the tracer's volume (∝ r³).
    let mut bins: BTreeMap<(i64, i64), (usize, f64, f64)> = BTreeMap::new();
    let (mut pair_volume, mut tracer_volume) = (0.0, 0.0);
    for i in 0..p.n_free {
        let b = p.body[i];
        if b != pair.0 && b != pair.1 {
            continue;
        }
        let x = p.position[i];
        let v = p.radius[i].powi(3);
        let e = bins
            .entry((
                (x.x / scale.cell).floor() as i64,
                (x.y / scale.cell).floor() as i64,
            ))
            .or_default();
        e.0 += 1;
        e.1 += v;
        pair_volume += v;
        if b == pair.0 {
            e.2 += v;
            tracer_volume += v;
        }
    }
    let share = tracer_volume / pair_volume.max(f64::MIN_POSITIVE);
    let samples: Vec<(f64, usize)> = bins
        .values()
        .filter(|(n, _, _)| *n >= scale.min_particles)
        .map(|&(n, v, t)| (t / v, n))
        .collect();
    if samples.len() < 2 || share <= 0.0 || share >= 1.0 {
        return None;
    }
    let n = samples.len() as f64;
    let variance = samples
        .iter()
        .map(|(c, _)| (c - share).powi(2))
        .sum::<f64>()
        / (n - 1.0); // eq. 2.43
    let mean_count = samples.iter().map(|(_, k)| *k as f64).sum::<f64>() / n;
    let segregated = share * (1.0 - share);
    let random = segregated / mean_count;
    Some(Mixing {
        intensity_of_segregation: variance.sqrt(),
        lacey: (segregated - variance) / (segregated - random), // eq. 2.44
        poole: variance / random,                               // eq. 2.45
        cells: samples.len(),
    })
}

/// The species pairs whose mixing a scene follows: its two plain species (the binary system
/// of chapters 3–4; Janus species and a third species are the helpers), species 0 the tracer,
/// or `None` without two plain species.
pub fn binary_pair(janus: &[bool]) -> Option<(u32, u32)> {
    let plain: Vec<u32> = (0..janus.len() as u32)
        .filter(|&s| !janus[s as usize])
        .collect();
    (plain.len() >= 2).then(|| (plain[0], plain[1]))
}

/// k_mix [1/s] from the slope of ln IS against time (eq. 6.1), with the fit.
pub fn mixing_rate(series: &[(f64, f64)]) -> Option<(f64, super::heating::LineFit)> {
    let logs: Vec<(f64, f64)> = series
        .iter()
        .filter(|(_, is)| *is > 0.0)
        .map(|&(t, is)| (t, is.ln()))
        .collect();
    let fit = super::heating::fit_line(&logs)?;
    Some((-fit.slope / std::f64::consts::TAU, fit))
}
