//! Time-step estimates from the contact laws.

/// Duration of an elastic Hertz impact of two spheres at relative speed `speed`:
/// t_c = 2.868 (m*² / (R* E*² v))^{1/5} (Johnson, Contact Mechanics, §11.4) [s].
pub fn hertz_contact_time(m_star: f64, r_star: f64, e_star: f64, speed: f64) -> f64 {
    2.868 * (m_star * m_star / (r_star * e_star * e_star * speed)).powf(0.2)
}

/// Maximum overlap of the same impact: η_max = (15 m* v² / (16 E* √R*))^{2/5} [m].
pub fn hertz_max_overlap(m_star: f64, r_star: f64, e_star: f64, speed: f64) -> f64 {
    (15.0 * m_star * speed * speed / (16.0 * e_star * r_star.sqrt())).powf(0.4)
}
