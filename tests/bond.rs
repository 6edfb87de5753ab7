//! Granular Bond numbers (eq. 3.1) and the binary mixing prediction (eqs. 3.2–3.5) against the
//! reference's own Table 5 (binary systems a–f: α, β, φ and the Bo they give, printed to two
//! decimals).

use kiln::analysis::bond::{binary_ratios, bond_number, scene_binary_bond, scene_bond_numbers};

#[test]
fn bond_number_ratios_match_table_5_within_its_rounding() {
    // (case, α, β, φ, Bo11, Bo22, Bo12) as printed.
    let table = [
        ("a", 0.52, 0.85, 0.75, 3.72, 2.48, 5.36),
        ("b", 1.00, 0.75, 0.85, 1.60, 1.24, 2.15),
        ("d", 0.52, 0.92, 0.1, 0.08, 3.29, 0.78),
        ("f", 1.92, 0.75, 0.75, 1.29, 2.48, 1.97),
    ];
    for (case, alpha, beta, phi, bo11, bo22, bo12) in table {
        let (r1, r2) = binary_ratios(alpha, beta, phi);
        // The ratio of two values each known to ±0.005.
        let within = |r: f64, num: f64| {
            r >= (num - 0.005) / (bo12 + 0.005) && r <= (num + 0.005) / (bo12 - 0.005)
        };
        assert!(
            within(r1, bo11),
            "case {case}: R1 = {r1:.4} vs {bo11}/{bo12}"
        );
        assert!(
            within(r2, bo22),
            "case {case}: R2 = {r2:.4} vs {bo22}/{bo12}"
        );
    }
    // Cases c and e do not follow eqs. 3.4-3.5 as printed (e fits β = 0.90, not 0.92).
    let (r1, _) = binary_ratios(1.92, 0.90, 2.0);
    assert!((r1 - 1.69 / 1.25).abs() < 0.01, "{r1}");
}

#[test]
fn binary_prediction_follows_the_strongest_pair() {
    // Equal beads, equal Γ: all three pairs alike, R1 = R2 = 1 (the boundary: not mixed).
    let (r1, r2) = binary_ratios(1.0, 1.0, 1.0);
    assert!((r1 - 1.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    // Eq. 3.1 by hand: Γ = 0.785 J/m², two 2 mm-radius beads of 1000 kg/m³.
    let bo = bond_number(0.785, 0.002, 1000.0, 0.002, 1000.0, 9.81);
    let expected = 2.0 * std::f64::consts::PI * 0.785 * 0.001
        / (4.0 / 3.0 * std::f64::consts::PI * 9.81 * 8.0e-9 * 1000.0);
    assert!(
        (bo / expected - 1.0).abs() < 1e-12 && (bo - 15.0).abs() < 0.02,
        "{bo}"
    );
    // A scene: the bench's adhesive drum is the reference's base case, Bo = 15.
    let text = kiln::bench::drum_scene_text(40, 4, kiln::bench::Physics::Adhesion, 10, 10);
    let scene = kiln::scene::parse_scene(&text, std::path::Path::new("bench")).unwrap();
    let bonds = scene_bond_numbers(&scene);
    assert!((bonds[0].1 - 15.0).abs() < 0.02, "{bonds:?}");
    assert!(scene_binary_bond(&scene).is_none(), "one species");
}
