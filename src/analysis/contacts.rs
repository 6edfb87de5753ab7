//! Wall–particle contact durations (the residence of particles on the heated wall, chapter 6),
//! from the GPU's histogram of ended contacts in power-of-two bins of steps.

/// Summary of a contact-duration histogram.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactTimes {
    /// Ended wall contacts.
    pub count: u64,
    /// Mean duration, each bin at its geometric centre [s].
    pub mean: f64,
    /// Median duration: the geometric centre of the bin holding the middle contact [s].
    pub median: f64,
    /// (lower edge [s], upper edge [s], count) per non-empty bin.
    pub bins: Vec<(f64, f64, u32)>,
}

/// Summarises `histogram[b]` = contacts lasting 2^b ..= 2^(b+1) − 1 steps of `dt`.
pub fn contact_times(histogram: &[u32], dt: f64) -> Option<ContactTimes> {
    let count: u64 = histogram.iter().map(|&c| c as u64).sum();
    if count == 0 {
        return None;
    }
    let edge = |b: usize| (1u64 << b) as f64 * dt;
    let centre = |b: usize| (edge(b) * (edge(b + 1) - dt)).sqrt().max(edge(b));
    let mean = histogram
        .iter()
        .enumerate()
        .map(|(b, &c)| c as f64 * centre(b))
        .sum::<f64>()
        / count as f64;
    let mut seen = 0u64;
    let mut median = 0.0;
    for (b, &c) in histogram.iter().enumerate() {
        seen += c as u64;
        if 2 * seen >= count {
            median = centre(b);
            break;
        }
    }
    let bins = histogram
        .iter()
        .enumerate()
        .filter(|(_, &c)| c > 0)
        .map(|(b, &c)| (edge(b), edge(b + 1) - dt, c))
        .collect();
    Some(ContactTimes {
        count,
        mean,
        median,
        bins,
    })
}
