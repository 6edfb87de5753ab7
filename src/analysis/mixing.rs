//! Mixing measures (section 2.2.2): Intensity of Segregation (eq. 2.43), the Lacey (2.44) and
//! Poole (2.45) indices of a tracer species over square sampling cells of the cross-section,
//! and the mixing rate k_mix from IS = C_0 exp(−2π k_mix t) (eq. 6.1).

use crate::state::Particles;

/// Cells with fewer particles than this are not sampled (a concentration of 1 or 2 particles
/// is noise, not mixing).
pub const MIN_PER_CELL: usize = 5;

/// Mixing of one tracer species at one instant.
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

/// Mixing of `tracer` among the free particles, sampled in square cells of edge `cell` [m] over
/// the x–y cross-section (all depths together).
pub fn mixing(p: &Particles, tracer: u32, cell: f64) -> Option<Mixing> {
    use std::collections::BTreeMap;
    let mut bins: BTreeMap<(i64, i64), (usize, usize)> = BTreeMap::new();
    let (mut total, mut tracers) = (0usize, 0usize);
    for i in 0..p.n_free {
        let x = p.position[i];
        let e = bins
            .entry(((x.x / cell).floor() as i64, (x.y / cell).floor() as i64))
            .or_default();
        e.0 += 1;
        total += 1;
        if p.body[i] == tracer {
            e.1 += 1;
            tracers += 1;
        }
    }
    let share = tracers as f64 / total.max(1) as f64;
    let samples: Vec<(f64, usize)> = bins
        .values()
        .filter(|(n, _)| *n >= MIN_PER_CELL)
        .map(|&(n, t)| (t as f64 / n as f64, n))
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
