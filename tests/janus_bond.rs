//! `kiln bond`'s numbers against the reference's Tables 1, 2 (binary systems of chapter 3) and
//! 5 (binary systems with Janus particles, chapter 4), each from its α, β, φ (and α_J, β_J,
//! φ_A, φ_B) to the printed digits: a computed value passes when it can round to the printed
//! one given that its scale (the printed Bo12 or Bo22) is itself rounded. Where a printed
//! table does not agree with itself, the test names the entry and what it would need.

use kiln::analysis::bond::binary_ratios;
use kiln::analysis::janus::{JanusRole, JanusSystem, TABLE_5};

/// The half-unit of the last printed digit of `printed`.
fn half_ulp(printed: &str) -> f64 {
    let decimals = printed.split('.').nth(1).map_or(0, str::len);
    0.5 * 10f64.powi(-(decimals as i32))
}

/// Whether `ratio × scale` can print as `printed` for some scale that prints as `scale`.
fn can_print(ratio: f64, scale: &str, printed: &str) -> bool {
    let (s, p): (f64, f64) = (scale.parse().unwrap(), printed.parse().unwrap());
    let (hs, hp) = (half_ulp(scale), half_ulp(printed));
    let (lo, hi) = (ratio * (s - hs), ratio * (s + hs));
    lo <= p + hp + 1e-12 && hi >= p - hp - 1e-12
}

/// Tables 1 and 2 print Bo11, Bo22, Bo12 and ℜ1, ℜ2 but not α, β, φ; these are the phase
/// diagram's points (Fig. 13) the text names: b: β = 0.75, no density difference; e, f: the
/// smaller particle denser (α = 1.92); h, i: the smaller particle lighter (α = 0.52), h with
/// φ = 2; a, c, d, g: β = 0.5, c with φ = 2. The φ of b, f, i are read from ℜ1.
const CHAPTER_3: [(&str, f64, f64, f64, [&str; 5]); 13] = [
    // case, α, β, φ, [Bo11, Bo22, Bo12, ℜ1, ℜ2] as printed
    (
        "b",
        1.00,
        0.75,
        0.85,
        ["11.3", "8.77", "15.2", "0.74", "0.58"],
    ),
    (
        "e",
        1.92,
        0.75,
        2.0,
        ["26.6", "7.18", "15.2", "1.75", "0.47"],
    ),
    (
        "f",
        1.92,
        0.75,
        0.5,
        ["6.65", "28.7", "15.2", "0.44", "1.89"],
    ),
    (
        "h",
        0.52,
        0.85,
        2.0,
        ["28.04", "2.65", "15.1", "1.85", "0.17"],
    ),
    (
        "i",
        0.52,
        0.85,
        0.75,
        ["10.6", "7.13", "15.3", "0.69", "0.47"],
    ),
    (
        "a",
        1.00,
        0.5,
        1.0,
        ["11.34", "2.83", "15.1", "0.75", "0.19"],
    ),
    (
        "c",
        1.00,
        0.5,
        2.0,
        ["22.75", "1.42", "15.2", "1.5", "0.09"],
    ),
    ("d", 1.92, 0.5, 1.0, ["11.3", "5.4", "15.1", "0.75", "0.36"]),
    ("g", 0.52, 0.5, 1.0, ["11.3", "1.47", "15.1", "0.75", "0.1"]),
    (
        "a more adhesive",
        1.00,
        0.5,
        1.0,
        ["22.4", "5.6", "29.8", "0.75", "0.19"],
    ),
    (
        "c more adhesive",
        1.00,
        0.5,
        2.0,
        ["44.8", "2.8", "29.8", "1.5", "0.09"],
    ),
    (
        "d more adhesive",
        1.92,
        0.5,
        1.0,
        ["22.5", "10.8", "30.0", "0.75", "0.36"],
    ),
    (
        "g more adhesive",
        0.52,
        0.5,
        1.0,
        ["22.9", "3.0", "30.6", "0.75", "0.1"],
    ),
];

#[test]
fn tables_1_and_2_follow_from_alpha_beta_phi() {
    // Entries that do not follow from the rest of their row at any rounding:
    let known = [
        // ℜ1 = φ(1+β)/2 = 1.85 exactly, so Bo11 = 28.04 needs Bo12 = 15.157; printed 15.1.
        ("h", 0),
        // ℜ2 = 0.17 and Bo12 = 15.1 give Bo22 = 2.62; 2.65 needs α = 0.5235 (not the
        // diagram's 0.52, which Table 5's copy of this system, a, does follow).
        ("h", 1),
        // ℜ2 = 0.4634 at α = 0.52 prints 0.46 and gives Bo22 = 7.09; 0.47 and 7.13 need
        // α = 0.5235 as h does.
        ("i", 1),
        ("i", 4),
    ];
    let mut failed = Vec::new();
    for (case, alpha, beta, phi, printed) in CHAPTER_3 {
        let (r1, r2) = binary_ratios(alpha, beta, phi);
        let bo12 = printed[2];
        let checks = [
            can_print(r1, bo12, printed[0]),
            can_print(r2, bo12, printed[1]),
            true,
            can_print(r1, "1.000000", printed[3]),
            can_print(r2, "1.000000", printed[4]),
        ];
        for (k, ok) in checks.iter().enumerate() {
            let expected_fail = known.contains(&(case, k));
            if !ok && !expected_fail {
                failed.push(format!(
                    "{case} entry {k} ({}): R1 {r1:.4}, R2 {r2:.4}",
                    printed[k]
                ));
            }
            if *ok && expected_fail {
                failed.push(format!(
                    "{case} entry {k} now agrees: drop it from the known list"
                ));
            }
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

/// Table 5's printed numbers per system: Bo11, Bo22, Bo12, Bo1J1, Bo2J2, Bo1J2, Bo2J1.
const TABLE_5_PRINTED: [[&str; 7]; 6] = [
    ["3.72", "2.48", "5.36", "18.6", "2.48", "14.9", "14.9"],
    ["1.60", "1.24", "2.15", "4.69", "2.66", "2.66", "2.66"],
    ["0.78", "0.75", "1.46", "5.13", "2.61", "2.61", "2.61"],
    ["0.08", "3.29", "0.78", "0.62", "2.63", "3.36", "0.62"],
    ["1.69", "0.66", "1.25", "1.54", "1.13", "1.72", "1.13"],
    ["1.29", "2.48", "1.97", "1.9", "2.34", "2.59", "1.89"],
];

fn values(b: &kiln::analysis::janus::JanusBond) -> [f64; 7] {
    [
        b.bo_11, b.bo_22, b.bo_12, b.bo_1j1, b.bo_2j2, b.bo_1j2, b.bo_2j1,
    ]
}

#[test]
fn table_5_follows_from_its_dimensionless_properties() {
    let names = ["Bo11", "Bo22", "Bo12", "Bo1J1", "Bo2J2", "Bo1J2", "Bo2J1"];
    let mut failed = Vec::new();
    for ((label, row), printed) in TABLE_5.iter().zip(TABLE_5_PRINTED) {
        let mut system = JanusSystem::from_row(*row);
        let mut known: Vec<usize> = Vec::new();
        match *label {
            // Bo2J2 is printed as Bo22 (2.48); Table 3 gives min(φ_A, φ_B)·2β_J/(1+β_J)·Bo22
            // = 8.50 with φ_A = φ_B = 4.
            "a" => known.push(4),
            // Printed φ = 1.00, but Bo11 = 0.78 and Bo12 = 1.46 need φ = √0.5 = 0.71 (Bo11 =
            // 1.56 and Bo12 = 2.08 at φ = 1); Bo1J1 and Bo2J2 then need φ_A = φ_B = 3.48,
            // printed rounded as 3.5. (The text gives β_J = 1.25, φ_A = φ_B = 0.95: no row
            // follows from those.)
            "c" => {
                system.phi = 0.5f64.sqrt();
                system.phi_a = 3.48;
                system.phi_b = 3.48;
            }
            // Printed β = 0.92, but Bo11 = 1.69 and Bo12 = 1.25 both need β = 0.90; the Janus
            // rows Bo1J1 = 1.54, Bo2J2 = Bo2J1 = 1.13 then need φ_A = 1.81 (printed 2.0), and
            // Bo1J2 = 1.72 follows from neither φ_A (1.54 at 1.81, 1.70 at 2.0).
            "e" => {
                system.beta = 0.90;
                system.phi_a = 1.81;
                known.push(5);
            }
            // φ is printed to one digit (0.1): Bo11 = 0.08 needs φ ≥ 0.1017.
            "d" => known.push(0),
            _ => {}
        }
        let computed = values(&system.bond());
        for k in 0..7 {
            let ok = can_print(computed[k] / system.bo_22, printed[1], printed[k]);
            if !ok && !known.contains(&k) {
                failed.push(format!(
                    "system {label}: {} = {:.3}, printed {}",
                    names[k], computed[k], printed[k]
                ));
            }
            if ok && known.contains(&k) {
                failed.push(format!("system {label}: {} now agrees", names[k]));
            }
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

#[test]
fn table_5_classifies_a_to_c_as_extractants_and_d_to_f_as_surfactants() {
    for (label, row) in TABLE_5 {
        // The properties as printed (the reference chose them by these roles).
        let system = JanusSystem::from_row(row);
        let b = system.bond();
        let expected = if "abc".contains(label) {
            JanusRole::Extractant
        } else {
            JanusRole::Surfactant
        };
        assert_eq!(
            b.role(),
            expected,
            "system {label}: {b:?}, R_J = {}",
            b.ratio()
        );
        // System f's α_J = 0.2 lies on the edge of eq. 4.3's open domain.
        assert!(
            system.feasible() || label == "f",
            "system {label} inside eq. 4.3"
        );
        // Eq. 4.4: surfactants raise R_J above 1, extractants lower it below.
        assert_eq!(
            b.ratio() > 1.0,
            expected == JanusRole::Surfactant,
            "{label}"
        );
    }
}

#[test]
fn janus_janus_rows_of_table_5_keep_their_face_ratios_but_not_eq_3_1s_scale() {
    // Bo_JAJA : Bo_JAJB : Bo_JBJB = φ_A² : φ_A φ_B : φ_B² (d, e, f print them so to 2 %), while
    // eq. 3.1 over the printed α_J, β_J gives another scale: system a's Bo_JAJA would be
    // φ_A²/(α_J β_J²)·Bo22 = 117.5, printed 11.7; system b's 3.63, printed 2.29.
    let printed = [
        ("d", 10.5, 1.6, 0.27),
        ("e", 0.29, 0.67, 1.55),
        ("f", 1.65, 1.21, 0.89),
    ];
    for (label, aa, ab, bb) in printed {
        let row = TABLE_5.iter().find(|r| r.0 == label).unwrap().1;
        let s = JanusSystem::from_row(row);
        let b = s.bond();
        let face_ratio = (b.bo_jaja / b.bo_jbjb, b.bo_jajb / b.bo_jbjb);
        let printed_ratio = (aa / bb, ab / bb);
        let close = |x: f64, y: f64| (x / y - 1.0).abs() < 0.08;
        assert!(
            close(face_ratio.0, printed_ratio.0) && close(face_ratio.1, printed_ratio.1),
            "system {label}: {face_ratio:?} vs {printed_ratio:?}"
        );
    }
    let a = JanusSystem::from_row(TABLE_5[0].1).bond();
    assert!((a.bo_jaja - 117.5).abs() < 0.5, "{}", a.bo_jaja);
    // Where the printed scale comes from, as far as the table shows it: for a, b and f (all
    // β_J = 0.75, α_J 0.6, 3.8 and 0.2) the printed Bo_JAJA is Bo_22 φ_A² / (6 β_J²) to
    // 0.2 % — the Janus bead's density left out; c, d and e fit no one factor.
    use kiln::analysis::janus::TABLE_5_JANUS_JANUS;
    for label in ["a", "b", "f"] {
        let row = TABLE_5.iter().find(|r| r.0 == label).unwrap().1;
        let s = JanusSystem::from_row(row);
        let printed = TABLE_5_JANUS_JANUS.iter().find(|r| r.0 == label).unwrap().1[0];
        let without_density = s.bo_22 * s.phi_a * s.phi_a / (6.0 * s.beta_j * s.beta_j);
        assert!(
            (printed / without_density - 1.0).abs() < 0.005,
            "system {label}: printed {printed}, Bo22 phi_A^2/(6 beta_J^2) = {without_density}"
        );
    }
    let ratios: Vec<f64> = TABLE_5
        .iter()
        .zip(TABLE_5_JANUS_JANUS)
        .map(|((_, row), (_, printed))| printed[0] / JanusSystem::from_row(*row).bond().bo_jaja)
        .collect();
    let (lo, hi) = ratios
        .iter()
        .fold((f64::MAX, 0.0f64), |(l, h), &r| (l.min(r), h.max(r)));
    assert!(
        lo < 0.05 && hi > 1.0,
        "printed / eq. 3.1 over the table: {ratios:?}"
    );
}

#[test]
fn every_mixing_system_admits_an_extractant_and_only_some_segregating_ones_a_surfactant() {
    // Section 4.1.2 on Fig. 22: "for every adhesive system predicted to mix it is possible to
    // find Janus beads that would serve as extractant particles"; surfactants only "for a
    // reduced space in the region where segregation is predicted".
    use kiln::analysis::janus::best_janus;
    let (mut mixing, mut segregating, mut surfactant) = (0, 0, 0);
    for alpha in [0.52, 1.0, 1.92] {
        for i in 1..=9 {
            for j in 1..=12 {
                let (beta, phi) = (0.1 * i as f64, 0.2 * j as f64);
                let (r1, r2) = binary_ratios(alpha, beta, phi);
                if r1 < 1.0 && r2 < 1.0 {
                    mixing += 1;
                    assert!(
                        best_janus(alpha, beta, phi, JanusRole::Extractant, 7).is_some(),
                        "no extractant for alpha {alpha}, beta {beta}, phi {phi}"
                    );
                } else {
                    segregating += 1;
                    surfactant += usize::from(
                        best_janus(alpha, beta, phi, JanusRole::Surfactant, 7).is_some(),
                    );
                }
            }
        }
    }
    eprintln!("{mixing} mixing systems, {segregating} segregating, {surfactant} with a surfactant");
    assert!(
        surfactant > 0 && surfactant * 3 < segregating,
        "{surfactant} of {segregating}"
    );
}

#[test]
fn surfactants_must_be_janus_while_extractants_may_be_symmetric() {
    // Section 4.1.3 on Fig. 24: no functional surfactant lies on or near φ_A = φ_B; the
    // extractants' region includes it.
    for (label, row) in TABLE_5 {
        let s = JanusSystem::from_row(row);
        let role = if "abc".contains(label) {
            JanusRole::Extractant
        } else {
            JanusRole::Surfactant
        };
        let symmetric_works = (1..200).any(|k| {
            let phi = 0.05 * k as f64;
            JanusSystem {
                phi_a: phi,
                phi_b: phi,
                ..s
            }
            .bond()
            .role()
                == role
        });
        assert_eq!(
            symmetric_works,
            role == JanusRole::Extractant,
            "system {label}"
        );
    }
}
