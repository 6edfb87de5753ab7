//! Table 7 of the reference (flow aids A–E on the host of Table 4) reproduced from its α, β, φ
//! and Bo11 = 9.3 to the printed digits, and the ratios of eqs. 5.2–5.3 in closed form.

use kiln::analysis::flow_aid::{mixing_ratios, r3, FlowAidSystem};

/// Whether `value` agrees with a printed entry: within one unit of its last digit (the table
/// both rounds and truncates: ℜ3 of E = 0.2667 is printed 0.26, of A = 0.1333 is 0.13), or
/// within 1 % where the table divided rounded entries (ℜ1 of B: 9.3/2.49 = 3.73, exactly
/// 0.125/(0.05·2/3) = 3.75).
fn prints_as(value: f64, printed: &str) -> bool {
    let digits = printed.split('.').nth(1).map_or(0, str::len) as i32;
    let p: f64 = printed.parse().unwrap();
    (value - p).abs() <= 10f64.powi(-digits) + 1e-12 || (value - p).abs() <= 0.01 * p
}

#[test]
fn table_7_is_reproduced_from_alpha_beta_phi() {
    // (aid, α, β, φ, Bo_aa, Bo_1a, Bo_1a1, ℜ1, ℜ2, ℜ3); B's φ is 0.05, not the printed 0.01
    // (see flow_aid.rs: every other entry of its column follows from 0.05).
    let table: [(&str, f64, f64, f64, [&str; 6]); 8] = [
        (
            "A",
            1.0,
            0.5,
            0.2,
            ["1.49", "9.9", "1.24", "0.94", "0.15", "0.13"],
        ),
        (
            "B",
            1.0,
            0.5,
            0.05,
            ["0.09", "2.49", "0.31", "3.73", "0.03", "0.03"],
        ),
        (
            "C1",
            1.0,
            0.5,
            0.3,
            ["3.3", "14.9", "1.86", "0.62", "0.22", "0.20"],
        ),
        (
            "C2",
            1.0,
            0.5,
            0.5,
            ["9.3", "24.8", "3.11", "0.37", "0.37", "0.33"],
        ),
        (
            "C3",
            1.0,
            0.5,
            0.7,
            ["18.2", "34.8", "4.34", "0.27", "0.52", "0.47"],
        ),
        (
            "D",
            0.5,
            0.5,
            0.1,
            ["0.74", "9.9", "0.62", "0.94", "0.07", "0.067"],
        ),
        (
            "E",
            2.0,
            0.5,
            0.4,
            ["2.98", "9.9", "2.48", "0.94", "0.30", "0.26"],
        ),
        // The host alone: Bo11 only.
        (
            "host",
            1.0,
            1.0,
            1.0,
            ["9.3", "9.3", "9.3", "1.00", "1.00", "1.00"],
        ),
    ];
    for (aid, alpha, beta, phi, printed) in table {
        let b = FlowAidSystem {
            bo_11: 9.3,
            alpha,
            beta,
            phi,
        }
        .bond();
        let values = [b.bo_aa, b.bo_1a, b.bo_1a1, b.r1, b.r2, b.r3];
        let names = ["Bo_aa", "Bo_1a", "Bo_1a1", "R1", "R2", "R3"];
        for ((v, p), name) in values.iter().zip(printed).zip(names) {
            assert!(
                prints_as(*v, p),
                "aid {aid}: {name} = {v:.4}, Table 7 prints {p}"
            );
        }
        // Eq. 5.2 in closed form, and eq. 5.3 from α, β, φ alone.
        assert!((b.r3 - r3(beta, phi)).abs() < 1e-12);
        let (r1, r2) = mixing_ratios(alpha, beta, phi);
        assert!((r1 - b.r1).abs() < 1e-12 && (r2 - b.r2).abs() < 1e-12);
    }
    // The printed φ = 0.01 for B does not give its column.
    let misprint = FlowAidSystem {
        bo_11: 9.3,
        alpha: 1.0,
        beta: 0.5,
        phi: 0.01,
    }
    .bond();
    assert!(!prints_as(misprint.bo_aa, "0.09"));
    // Every aid of Table 7 improves flow (eq. 5.1); A, D, E mix at k1 = 1 (eq. 5.3), B does
    // not (ℜ1 = 3.7: its aids cling to each other less than to nothing at all).
    for (phi, alpha, mixes) in [
        (0.2, 1.0, true),
        (0.05, 1.0, false),
        (0.1, 0.5, true),
        (0.4, 2.0, true),
    ] {
        let b = FlowAidSystem {
            bo_11: 9.3,
            alpha,
            beta: 0.5,
            phi,
        }
        .bond();
        assert!(b.aids_flow());
        assert_eq!(b.mixes(1.0), mixes, "phi {phi}, alpha {alpha}");
    }
}

/// The flow-aid scenarios carry Table 7's systems: their scene Bond numbers (eq. 3.1 over
/// their materials) print as the table's columns for the aid each is named after.
#[test]
fn the_flow_aid_scenarios_are_table_7s_systems() {
    let columns = [
        ("B", ["0.09", "2.49", "0.31", "0.03"]),
        ("D", ["0.74", "9.9", "0.62", "0.067"]),
        ("A", ["1.49", "9.9", "1.24", "0.13"]),
        ("E", ["2.98", "9.9", "2.48", "0.26"]),
    ];
    let mut seen = 0;
    for entry in std::fs::read_dir("scenarios/flow_aids").unwrap() {
        let path = entry.unwrap().path();
        let aid = path
            .file_stem()
            .unwrap()
            .to_str()
            .unwrap()
            .rsplit('_')
            .next()
            .unwrap()
            .to_owned();
        let scene = kiln::scene::load_scene(&path).unwrap();
        let system = kiln::analysis::flow_aid::scene_flow_aid(&scene).expect("host + aid");
        let b = system.bond();
        assert!(
            prints_as(b.bo_11, "9.3"),
            "{}: Bo11 {}",
            path.display(),
            b.bo_11
        );
        let (_, printed) = columns.iter().find(|c| c.0 == aid).expect("aid of Table 7");
        for (v, p) in [b.bo_aa, b.bo_1a, b.bo_1a1, b.r3].iter().zip(printed) {
            assert!(prints_as(*v, p), "{}: {v} against {p}", path.display());
        }
        seen += 1;
    }
    assert_eq!(seen, 5, "two hoppers (B, D) and three tumblers (E, A, D)");
}

/// `area_share` fills the bed by cross-section area, N r² (the reference's "occupied area"):
/// 25 % aids D of half the host's radius are four times as many per unit of area.
#[test]
fn area_shares_fill_the_bed_by_particle_area() {
    let path = std::path::Path::new("scenarios/flow_aids/hopper_aid_D.toml");
    let area = |set: &[&str]| {
        let overrides: Vec<kiln::scene::Override> =
            set.iter().map(|s| s.parse().unwrap()).collect();
        let scene = kiln::scene::load_scene_with(path, &overrides).unwrap();
        let p = kiln::setup::initial_particles(&scene).unwrap();
        let mut by_species = [0.0f64; 2];
        for i in 0..p.n_free {
            by_species[p.body[i] as usize] += p.radius[i].powi(2);
        }
        (by_species[1] / (by_species[0] + by_species[1]), scene)
    };
    for (set, expected) in [
        (&[][..], 0.25),
        (&["species.aid.area_share=0.33"][..], 0.33),
    ] {
        let (share, _) = area(set);
        // Counts are rounded to whole particles (a few hundred of each).
        assert!(
            (share - expected).abs() < 0.005,
            "{set:?}: aid area share {share}"
        );
    }
    // The host alone: no aids, and the aids' contacts no longer set the time step.
    let (share, alone) = area(&["species.aid.area_share=0"]);
    let with_aids = kiln::scene::load_scene(path).unwrap();
    assert_eq!(share, 0.0);
    assert!(
        alone.time.dt > 2.0 * with_aids.time.dt,
        "host alone dt {:e} against {:e} with aids",
        alone.time.dt,
        with_aids.time.dt
    );
}

/// The aids-alone variant of a tumbler: the lattice is spaced for the aids (the host, absent,
/// sets only the drum's size in its diameters).
#[test]
fn an_aids_alone_bed_is_laid_out_for_the_aids() {
    let path = std::path::Path::new("scenarios/flow_aids/tumbler_aid_A.toml");
    let set: Vec<kiln::scene::Override> = [
        "species.aid.area_share=1",
        "species.host.area_share=0",
        "fill.placement=lattice",
    ]
    .iter()
    .map(|s| s.parse().unwrap())
    .collect();
    let scene = kiln::scene::load_scene_with(path, &set).unwrap();
    let host_alone = kiln::scene::load_scene_with(
        path,
        &[
            "species.aid.area_share=0".parse().unwrap(),
            "fill.placement=lattice".parse().unwrap(),
        ],
    )
    .unwrap();
    let p = kiln::setup::initial_particles(&scene).unwrap();
    let q = kiln::setup::initial_particles(&host_alone).unwrap();
    assert!((0..p.n_free).all(|i| p.body[i] == 1), "aids only");
    // The count is planned from the bed's volume, eight times the host's for half the radius;
    // a lattice spaced for the absent host had room for a fifth of it.
    let ratio = p.n_free as f64 / q.n_free as f64;
    assert!(
        (ratio / 8.0 - 1.0).abs() < 0.2,
        "{} aids, {} hosts",
        p.n_free,
        q.n_free
    );
}
