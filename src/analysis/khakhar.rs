//! Khakhar's continuum model of a half-filled convex tumbler in the continuous rolling regime
//! (Khakhar, McCarthy, Gilchrist & Ottino 1999; the reference's eqs. 2.46–2.51), and its
//! Poincaré sections: the stroboscopic map of tracer trajectories, sampled once per period of
//! the flow.
//!
//! Dimensionless: lengths in the tumbler's largest half-width A (the semi-major axis; the half
//! side of a square), time t̄ = Ωt, the free surface along y = 0 through the centroid, the
//! tumbler turning clockwise (the bed rises at x < 0 and flows down towards +x, as kiln's drums
//! do). In the lens-shaped flowing layer, |x| < L̄(t) and −ζ(x, t) < y ≤ 0 with
//! ζ = ζ0 (1 − (x/L̄)²) and ζ0 = κ L̄ (eqs. 2.46–2.47):
//!   v_x = (L̄/κ)(1 + y/ζ),  v_y = −x (y/ζ)²
//! (divergence-free); below it the bed turns as a solid body, v = (y, −x). L̄(t) is the half
//! chord the surface cuts: 1 for a circle, eq. 2.48 for an ellipse, eq. 2.49 for a rectangle,
//! with ϑ = t̄ + υ the angle between the surface and the major axis.
//!
//! The layer's lower boundary is not a streamline of the solid-body rotation: the normal
//! velocities differ there by ζ ∂ζ/∂x = O(κ²) (the model's approximation, not the
//! integrator's). Trajectories (eqs. 2.50–2.51) are integrated with the classical fourth-order
//! Runge–Kutta method at a fixed step, [`STEPS_PER_PERIOD`] per period, bisected where a step
//! crosses the layer's boundary (tested by halving the step: one period moves by < 1e-5).

use glam::DVec2;
use std::f64::consts::PI;

/// The reference's layer thickness ratio ζ0/L (section 2.2.3).
pub const REFERENCE_KAPPA: f64 = 0.15;

/// Runge–Kutta steps per period of the flow (h = π/2000 ≈ 1.6e-3: a tracer crosses the
/// layer's thickness in about 15 steps at its fastest).
pub const STEPS_PER_PERIOD: usize = 2000;

/// Halvings of a Runge–Kutta step that crosses the layer's boundary.
const REFINE_DEPTH: u32 = 8;

/// The cross-section of a tumbler, in units of its largest half-width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Circle,
    /// Semi-axes 1 and `aspect` = B̄ = B_E/A_E.
    Ellipse {
        aspect: f64,
    },
    /// Half sides 1 and `aspect` (1: a square).
    Rectangle {
        aspect: f64,
    },
}

impl Shape {
    /// Whether the body-frame point (u along the major axis, w across it) is inside.
    fn contains_body(&self, u: f64, w: f64) -> bool {
        match *self {
            Shape::Circle => u * u + w * w <= 1.0,
            Shape::Ellipse { aspect } => u * u + (w / aspect).powi(2) <= 1.0,
            Shape::Rectangle { aspect } => u.abs() <= 1.0 && w.abs() <= aspect,
        }
    }

    /// The outline in the body frame, `n` points.
    pub fn outline(&self, n: usize) -> Vec<DVec2> {
        (0..n)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / n as f64;
                let (c, s) = (a.cos(), a.sin());
                match *self {
                    Shape::Circle => DVec2::new(c, s),
                    Shape::Ellipse { aspect } => DVec2::new(c, aspect * s),
                    // The ray from the centre at angle a, to the rectangle's side.
                    Shape::Rectangle { aspect } => {
                        let t = (1.0 / c.abs().max(1e-300)).min(aspect / s.abs().max(1e-300));
                        DVec2::new(t * c, t * s)
                    }
                }
            })
            .collect()
    }
}

/// The flow of one half-filled tumbler.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowModel {
    pub shape: Shape,
    /// ζ0/L̄ (the reference: 0.15).
    pub kappa: f64,
    /// υ: the angle between the free surface and the major axis at t̄ = 0 [rad].
    pub initial_angle: f64,
}

impl FlowModel {
    /// ϑ = (t̄ + υ) mod 2π.
    fn angle(&self, t: f64) -> f64 {
        (t + self.initial_angle).rem_euclid(2.0 * PI)
    }

    /// L̄(t̄): the half chord of the free surface (eq. 2.48 for ellipses, 2.49 for rectangles).
    pub fn layer_length(&self, t: f64) -> f64 {
        let th = self.angle(t);
        match self.shape {
            Shape::Circle => 1.0,
            Shape::Ellipse { aspect: b } => {
                b / (b * b * th.cos().powi(2) + th.sin().powi(2)).sqrt()
            }
            Shape::Rectangle { aspect: b } => {
                let d = b.atan();
                if th < d || (PI - th).abs() < d || th > 2.0 * PI - d {
                    1.0 / th.cos().abs()
                } else {
                    b / th.sin().abs()
                }
            }
        }
    }

    /// ζ(x̄, t̄) = κ L̄ (1 − (x̄/L̄)²): the layer's depth below the surface.
    pub fn layer_thickness(&self, x: f64, t: f64) -> f64 {
        let l = self.layer_length(t);
        self.kappa * l * (1.0 - (x / l).powi(2))
    }

    /// The velocity at `p` and time `t` (eqs. 2.46–2.47 in the layer, solid-body rotation
    /// below it).
    pub fn velocity(&self, p: DVec2, t: f64) -> DVec2 {
        let l = self.layer_length(t);
        if p.x.abs() < l {
            let zeta = self.kappa * l * (1.0 - (p.x / l).powi(2));
            if p.y > -zeta {
                let s = p.y / zeta;
                return DVec2::new(l / self.kappa * (1.0 + s), -p.x * s * s);
            }
        }
        DVec2::new(p.y, -p.x)
    }

    /// Whether `p` is in the flowing layer at time `t`.
    fn in_layer(&self, p: DVec2, t: f64) -> bool {
        let l = self.layer_length(t);
        p.x.abs() < l && p.y > -self.kappa * l * (1.0 - (p.x / l).powi(2))
    }

    /// A step of `h` from (p, t): classical Runge–Kutta, bisected where the step crosses the
    /// layer's boundary (the velocity is discontinuous there, by O(κ), which would leave a
    /// first-order error of h·Δv per crossing; `REFINE_DEPTH` halvings cut it 2^8-fold).
    pub fn step(&self, p: DVec2, t: f64, h: f64) -> DVec2 {
        self.refined_step(p, t, h, REFINE_DEPTH)
    }

    fn refined_step(&self, p: DVec2, t: f64, h: f64, depth: u32) -> DVec2 {
        let q = self.rk4(p, t, h);
        if depth == 0 || self.in_layer(p, t) == self.in_layer(q, t + h) {
            return q;
        }
        let half = 0.5 * h;
        let mid = self.refined_step(p, t, half, depth - 1);
        self.refined_step(mid, t + half, half, depth - 1)
    }

    fn rk4(&self, p: DVec2, t: f64, h: f64) -> DVec2 {
        let k1 = self.velocity(p, t);
        let k2 = self.velocity(p + 0.5 * h * k1, t + 0.5 * h);
        let k3 = self.velocity(p + 0.5 * h * k2, t + 0.5 * h);
        let k4 = self.velocity(p + h * k3, t + h);
        p + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    }

    /// The period of the flow: π for every shape here, each symmetric under a half turn
    /// (a circle's flow is steady, and any sampling interval shows its streamlines).
    pub fn period(&self) -> f64 {
        PI
    }

    /// Where `p` is one period after t̄ = k·period, in `steps` Runge–Kutta steps.
    pub fn period_map(&self, p: DVec2, k: usize, steps: usize) -> DVec2 {
        let h = self.period() / steps as f64;
        let t0 = k as f64 * self.period();
        (0..steps).fold(p, |q, s| self.step(q, t0 + s as f64 * h, h))
    }

    /// Whether `p` lies in the bed at time `t`: inside the turned cross-section, below the
    /// free surface.
    pub fn in_bed(&self, p: DVec2, t: f64) -> bool {
        let (u, w) = self.body_coordinates(p, t);
        p.y <= 0.0 && self.shape.contains_body(u, w)
    }

    /// The body's axes in the surface frame at time `t` (turned clockwise by ϑ).
    fn axes(&self, t: f64) -> (DVec2, DVec2) {
        let th = self.angle(t);
        (
            DVec2::new(th.cos(), -th.sin()),
            DVec2::new(th.sin(), th.cos()),
        )
    }

    /// A surface-frame point in body-frame coordinates at time `t`.
    fn body_coordinates(&self, p: DVec2, t: f64) -> (f64, f64) {
        let (major, minor) = self.axes(t);
        (p.dot(major), p.dot(minor))
    }

    /// The cross-section's outline at time `t` in the surface frame.
    pub fn outline(&self, t: f64, n: usize) -> Vec<DVec2> {
        let (major, minor) = self.axes(t);
        self.shape
            .outline(n)
            .into_iter()
            .map(|b| b.x * major + b.y * minor)
            .collect()
    }

    /// About `n` tracers on a regular grid over the bed at t̄ = 0, each half a spacing clear of
    /// the surface and the wall.
    pub fn seed_tracers(&self, n: usize) -> Vec<DVec2> {
        let spacing = (self.bed_area() / n.max(1) as f64).sqrt();
        let reach = (2.0 / spacing).ceil() as i64 + 1;
        let mut out = Vec::new();
        for i in -reach..=reach {
            for j in -reach..=0 {
                let p = DVec2::new(i as f64 * spacing, (j as f64 - 0.5) * spacing);
                let clear = [DVec2::X, -DVec2::X, -DVec2::Y]
                    .iter()
                    .all(|d| self.in_bed(p + 0.5 * spacing * *d, 0.0));
                if self.in_bed(p, 0.0) && clear {
                    out.push(p);
                }
            }
        }
        out
    }

    /// The bed's area at t̄ = 0, counted on a fine grid.
    fn bed_area(&self) -> f64 {
        let n = 400;
        let cell = 3.0 / n as f64;
        let mut count = 0usize;
        for i in 0..n {
            for j in 0..n / 2 {
                let p = DVec2::new(-1.5 + (i as f64 + 0.5) * cell, -(j as f64 + 0.5) * cell);
                count += usize::from(self.in_bed(p, 0.0));
            }
        }
        count as f64 * cell * cell
    }
}

/// A Poincaré section: each tracer's position after every period, from its seed on.
#[derive(Clone, Debug, PartialEq)]
pub struct PoincareSection {
    pub model: FlowModel,
    /// `orbits[i][k]`: tracer i after k periods (k = 0 its seed).
    pub orbits: Vec<Vec<DVec2>>,
}

/// Iterates the period map of `model` `periods` times from each seed, in parallel over the
/// available cores (each orbit on one thread, so the result does not depend on their number).
pub fn poincare_section(
    model: FlowModel,
    seeds: &[DVec2],
    periods: usize,
    steps_per_period: usize,
) -> PoincareSection {
    let orbit = |seed: DVec2| {
        let mut p = seed;
        let mut out = Vec::with_capacity(periods + 1);
        out.push(p);
        for k in 0..periods {
            p = model.period_map(p, k, steps_per_period);
            out.push(p);
        }
        out
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = seeds.len().div_ceil(threads).max(1);
    let orbits = std::thread::scope(|scope| {
        let handles: Vec<_> = seeds
            .chunks(chunk)
            .map(|c| scope.spawn(move || c.iter().map(|&s| orbit(s)).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a Poincaré orbit thread panicked"))
            .collect()
    });
    PoincareSection { model, orbits }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(shape: Shape) -> FlowModel {
        FlowModel {
            shape,
            kappa: REFERENCE_KAPPA,
            initial_angle: 0.0,
        }
    }

    const SHAPES: [Shape; 4] = [
        Shape::Circle,
        Shape::Ellipse { aspect: 0.6 },
        Shape::Rectangle { aspect: 1.0 },
        Shape::Rectangle { aspect: 0.6 },
    ];

    #[test]
    fn the_layer_is_divergence_free() {
        for shape in SHAPES {
            let m = model(shape);
            let t = 0.4;
            let l = m.layer_length(t);
            let e = 1e-6;
            for (fx, fy) in [(-0.5, -0.3), (0.2, -0.8), (0.7, -0.5)] {
                let x = fx * l;
                let p = DVec2::new(x, fy * m.layer_thickness(x, t));
                let dvx = (m.velocity(p + DVec2::X * e, t).x - m.velocity(p - DVec2::X * e, t).x)
                    / (2.0 * e);
                let dvy = (m.velocity(p + DVec2::Y * e, t).y - m.velocity(p - DVec2::Y * e, t).y)
                    / (2.0 * e);
                assert!(
                    (dvx + dvy).abs() < 1e-5,
                    "{shape:?} at {p}: div {}",
                    dvx + dvy
                );
            }
        }
    }

    /// The half chord the surface cuts, found by bisection along it from the centre.
    fn chord(m: &FlowModel, t: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, 2.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            let (u, w) = m.body_coordinates(DVec2::new(mid, 0.0), t);
            if m.shape.contains_body(u, w) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    #[test]
    fn the_layer_length_is_the_half_chord_of_the_turned_section() {
        for shape in SHAPES {
            let m = model(shape);
            for k in 0..40 {
                let t = 0.157 * k as f64;
                let (a, b) = (m.layer_length(t), chord(&m, t));
                assert!((a - b).abs() < 1e-9, "{shape:?} t {t}: eq. {a} against {b}");
            }
        }
    }

    #[test]
    fn the_integrator_converges_and_the_solid_body_turns_exactly() {
        let m = model(Shape::Ellipse { aspect: 0.6 });
        for seed in [DVec2::new(-0.3, -0.4), DVec2::new(0.1, -0.1)] {
            let coarse = m.period_map(seed, 0, STEPS_PER_PERIOD);
            let fine = m.period_map(seed, 0, 2 * STEPS_PER_PERIOD);
            assert!(
                (coarse - fine).length() < 1e-5,
                "{seed}: {coarse} against {fine}"
            );
        }
        // Deep in a circle's solid-body region: turned clockwise, exactly to RK4's order.
        let c = model(Shape::Circle);
        let (p, t, n) = (DVec2::new(0.0, -0.6), 0.3, 200);
        let q = (0..n).fold(p, |q, s| c.step(q, s as f64 * t / n as f64, t / n as f64));
        let turned = DVec2::new(-0.6 * f64::sin(t), -0.6 * f64::cos(t));
        assert!((q - turned).length() < 1e-12, "{q} against {turned}");
    }

    #[test]
    fn a_circles_trajectories_close_after_one_circulation() {
        // From (0, −r) below the layer the tracer turns left, rises, runs down the layer and
        // comes back round; it crosses x = 0 below the layer again at (0, −r).
        let m = model(Shape::Circle);
        for r in [0.3, 0.5, 0.7, 0.9] {
            let h = PI / STEPS_PER_PERIOD as f64;
            let (mut p, mut t) = (DVec2::new(0.0, -r), 0.0);
            let back = loop {
                let q = m.step(p, t, h);
                t += h;
                if p.x > 0.0 && q.x <= 0.0 && q.y < -m.kappa {
                    break p.y + (q.y - p.y) * p.x / (p.x - q.x);
                }
                p = q;
                assert!(t < 20.0, "r {r}: no return");
            };
            assert!((back + r).abs() < 1e-5, "r {r}: returned at {back}");
        }
    }

    #[test]
    fn the_layer_carries_what_the_rising_bed_brings_it() {
        // Khakhar's mass balance: the layer's flux at x is the solid body's flux across the
        // surface line upstream of it, ∫ from −L to x of (−x') dx' = (L² − x²)/2 (eq. 2.46
        // integrated over the layer's depth by Simpson's rule). The bed under the layer brings
        // (L² − x² − ζ²)/2 through the layer's lower boundary instead: the model's O(κ²)
        // mismatch, 2.25 % of the flux at κ = 0.15.
        let m = model(Shape::Rectangle { aspect: 0.6 });
        let t = 0.3;
        let l = m.layer_length(t);
        for x in [-0.8 * l, -0.3 * l, 0.0, 0.5 * l] {
            let zeta = m.layer_thickness(x, t);
            let n = 200;
            let dy = zeta / n as f64;
            let flux: f64 = (0..=n)
                .map(|k| {
                    let w = if k == 0 || k == n {
                        1.0
                    } else if k % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    // Just inside the layer at its lower edge.
                    let y = -zeta + (k as f64 * dy).max(1e-12);
                    w * m.velocity(DVec2::new(x, y.min(0.0)), t).x
                })
                .sum::<f64>()
                * dy
                / 3.0;
            let expected = 0.5 * (l * l - x * x);
            assert!(
                (flux / expected - 1.0).abs() < 1e-9,
                "x {x}: {flux} against {expected}"
            );
        }
    }

    /// The map's Jacobian at `p`, by central differences over 1e-4 (the integrated map is
    /// exact to ~1e-7, see the step test).
    fn jacobian(m: &FlowModel, p: DVec2, steps: usize) -> glam::DMat2 {
        let map = |p: DVec2| m.period_map(p, 0, steps);
        let e = 1e-4;
        let dx = (map(p + DVec2::X * e) - map(p - DVec2::X * e)) / (2.0 * e);
        let dy = (map(p + DVec2::Y * e) - map(p - DVec2::Y * e)) / (2.0 * e);
        glam::DMat2::from_cols(dx, dy)
    }

    /// Newton on P(p) − p from `seed`: a period-one point of the stroboscopic map, and how far
    /// the map moves it.
    fn period_one_point(m: &FlowModel, seed: DVec2, steps: usize) -> (DVec2, f64) {
        let mut p = seed;
        for _ in 0..12 {
            let j = jacobian(m, p, steps) - glam::DMat2::IDENTITY;
            p -= j.inverse() * (m.period_map(p, 0, steps) - p);
        }
        (p, (m.period_map(p, 0, steps) - p).length())
    }

    /// The islands that must show in the square and the ellipse B̄ = 0.6 (seeds where `kiln
    /// poincare` draws them): the centre of each is an elliptic period-one point, and it stays
    /// put when the integration step is halved.
    const ISLANDS: [(Shape, DVec2); 2] = [
        (Shape::Rectangle { aspect: 1.0 }, DVec2::new(0.43, -0.48)),
        // The long closed orbits under the ellipse's surface.
        (Shape::Ellipse { aspect: 0.6 }, DVec2::new(0.05, -0.08)),
    ];

    #[test]
    fn the_islands_stay_put_under_a_finer_step() {
        for (shape, seed) in ISLANDS {
            let m = model(shape);
            let (a, _) = period_one_point(&m, seed, STEPS_PER_PERIOD);
            let (b, _) = period_one_point(&m, seed, 2 * STEPS_PER_PERIOD);
            assert!((a - b).length() < 1e-5, "{shape:?}: {a} against {b}");
        }
    }

    /// How far two tracers 1e-9 apart have drifted after `periods`.
    fn separation(m: &FlowModel, seed: DVec2, periods: usize) -> f64 {
        let other = seed + DVec2::new(1e-9, 0.0);
        let s = poincare_section(*m, &[seed, other], periods, STEPS_PER_PERIOD);
        (s.orbits[0][periods] - s.orbits[1][periods]).length()
    }

    #[test]
    fn the_circles_flow_is_regular_the_squares_and_the_ellipses_chaotic() {
        // A steady flow is integrable: neighbours part only by shear, linearly in time.
        // The square's time-periodic flow stretches and folds: neighbours in its chaotic sea
        // part exponentially, to the size of the sea, within 60 periods.
        let seed = DVec2::new(0.05, -0.1);
        let circle = separation(&model(Shape::Circle), seed, 60);
        let square = separation(&model(Shape::Rectangle { aspect: 1.0 }), seed, 60);
        assert!(circle < 1e-5, "circle: {circle:e}");
        assert!(square > 1e-2, "square: {square:e}");
        // The ellipse B̄ = 0.6's sea lies deeper, between its surface island and the wall.
        let ellipse = separation(
            &model(Shape::Ellipse { aspect: 0.6 }),
            DVec2::new(0.2, -0.3),
            60,
        );
        assert!(ellipse > 1e-2, "ellipse: {ellipse:e}");
    }

    #[test]
    fn each_island_has_an_elliptic_period_one_point_at_its_centre() {
        // The fixed point exists, and the map's Jacobian there has |trace| < 2 (elliptic: an
        // island of regular orbits, the cold islands of Fig. 44).
        for (shape, seed) in ISLANDS {
            let m = model(shape);
            let (p, residual) = period_one_point(&m, seed, STEPS_PER_PERIOD);
            assert!(
                residual < 1e-8,
                "{shape:?}: no fixed point near the island: {p}"
            );
            let j = jacobian(&m, p, STEPS_PER_PERIOD);
            let trace = j.x_axis.x + j.y_axis.y;
            assert!(
                trace.abs() < 2.0,
                "{shape:?}: trace {trace} at {p}: not elliptic"
            );
            // Area-preserving to the model's O(κ²) flux mismatch at the layer's boundary.
            assert!(
                (j.determinant() - 1.0).abs() < 0.05,
                "{shape:?}: det {}",
                j.determinant()
            );
        }
    }
}
