//! Heating of a tumbler bed (chapter 6): the log heating curve
//! ln((T_W − T_0)/(T_W − ⟨T⟩)) against time, and the apparent heat transfer coefficient h_T of
//! eq. 6.3 from its slope: ρ c V_B d⟨T⟩/dt = h_T A_T (T_W − ⟨T⟩), so the curve's slope is
//! h_T A_T / (ρ c V_B), with ρ c V_B the bed's heat capacity Σ ρ_i c_i V_i and A_T the wall
//! area wetted by the bed.

use crate::scene::{Container, Shape};

/// Below this coefficient of determination a fitted rate (h_T, k_mix) is reported as not
/// resolved: the line explains less than 80 % of the curve's variance.
pub const POOR_FIT_R_SQUARED: f64 = 0.8;

/// A least-squares line y = slope t + intercept with its coefficient of determination.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFit {
    pub slope: f64,
    pub intercept: f64,
    pub r_squared: f64,
    pub points: usize,
}

/// Ordinary least squares through `(t, y)` points (at least two distinct t).
pub fn fit_line(points: &[(f64, f64)]) -> Option<LineFit> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let (mt, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, y)| (a + t / n, b + y / n));
    let (mut stt, mut sty, mut syy) = (0.0, 0.0, 0.0);
    for &(t, y) in points {
        stt += (t - mt) * (t - mt);
        sty += (t - mt) * (y - my);
        syy += (y - my) * (y - my);
    }
    if stt <= 0.0 {
        return None;
    }
    let slope = sty / stt;
    let r_squared = if syy > 0.0 {
        sty * sty / (stt * syy)
    } else {
        1.0
    };
    Some(LineFit {
        slope,
        intercept: my - slope * mt,
        r_squared,
        points: points.len(),
    })
}

/// The log heating curve ln((T_W − T_0)/(T_W − ⟨T⟩)) at each (t, ⟨T⟩).
pub fn heating_curve(mean_temperature: &[(f64, f64)], t0: f64, tw: f64) -> Vec<(f64, f64)> {
    mean_temperature
        .iter()
        .filter(|&&(_, t)| (tw - t) * (tw - t0) > 0.0)
        .map(|&(time, t)| (time, ((tw - t0) / (tw - t)).ln()))
        .collect()
}

/// Wall area wetted by a bed filling `fill` of a tumbler's cross-section at rest [m²]: the
/// outline's length below the bed's flat surface, times the axial length.
pub fn wetted_wall_area(container: &Container, fill: f64) -> Option<f64> {
    let Container::Tumbler {
        shape,
        diameter,
        length,
        ..
    } = *container
    else {
        return None;
    };
    let a = diameter / 2.0;
    let b = match shape {
        Shape::Ellipse { aspect } => aspect * a,
        _ => a,
    };
    let width = |y: f64| -> f64 {
        match shape {
            Shape::Square => diameter,
            Shape::Circle | Shape::Ellipse { .. } => {
                2.0 * a * (1.0 - (y / b).powi(2)).max(0.0).sqrt()
            }
        }
    };
    // Height of the free surface: bisection on the area below it.
    const STEPS: usize = 2000;
    let area_below = |h: f64| -> f64 {
        let dy = (h + b) / STEPS as f64;
        (0..STEPS)
            .map(|k| width(-b + (k as f64 + 0.5) * dy) * dy)
            .sum()
    };
    let total = area_below(b);
    let (mut lo, mut hi) = (-b, b);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if area_below(mid) < fill * total {
            lo = mid
        } else {
            hi = mid
        }
    }
    let h = 0.5 * (lo + hi);
    // Outline length below h.
    let perimeter_below = match shape {
        Shape::Square => diameter + 2.0 * (h + a),
        _ => {
            let n = 8192;
            let point = |k: usize| {
                let phi = std::f64::consts::TAU * k as f64 / n as f64;
                (a * phi.cos(), b * phi.sin())
            };
            (0..n)
                .filter_map(|k| {
                    let (p, q) = (point(k), point(k + 1));
                    (0.5 * (p.1 + q.1) < h)
                        .then(|| ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt())
                })
                .sum()
        }
    };
    Some(perimeter_below * length)
}

/// Characteristic length λ of eq. 6.2 for a tumbler [m]: the radius of the circle of the same
/// cross-section, √(A/π). The reference calls λ the drum's equivalent diameter, but its
/// Table 10 Péclet numbers are those of this radius (with Table 11's k_mix and the quoted
/// diffusivities all 20 agree within 14 %; with the diameter they would be 4× larger).
pub fn characteristic_length(container: &Container) -> Option<f64> {
    let Container::Tumbler {
        shape, diameter, ..
    } = *container
    else {
        return None;
    };
    Some((shape.area(diameter) / std::f64::consts::PI).sqrt())
}

/// Péclet number of eq. 6.2, Pe = (1/t_mix) / (α_T/λ²), with 1/t_mix the mixing rate k_mix
/// of eq. 6.1 [1/s], α_T the bed's thermal diffusivity [m²/s] and λ from
/// `characteristic_length` [m]: the reading that reproduces the reference's Table 10.
pub fn peclet(k_mix: f64, diffusivity: f64, lambda: f64) -> f64 {
    k_mix * lambda * lambda / diffusivity
}

/// h_T [W/(m² K)] from the heating curve's slope [1/s], the bed's heat capacity [J/K] and the
/// wetted wall area [m²] (eq. 6.3).
pub fn apparent_heat_transfer_coefficient(
    slope: f64,
    bed_heat_capacity: f64,
    wall_area: f64,
) -> f64 {
    slope * bed_heat_capacity / wall_area
}
