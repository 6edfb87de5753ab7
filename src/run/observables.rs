//! `summary.json`: the end-of-run observables of one run in one small file that scripts,
//! spreadsheets and sweep collectors read (the reference's tables are made of these numbers).

use serde::{Deserialize, Serialize};

use super::report::HeatingSummary;
use super::RunSummary;
use crate::scene::Scene;

/// File name of the observables in the output folder.
pub const SUMMARY_FILE: &str = "summary.json";

/// The numbers a run ends with; absent where the scene has no such analysis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observables {
    pub scene: String,
    pub complete: bool,
    pub steps: u64,
    /// Simulated time [s].
    pub simulated_s: f64,
    /// Wall-clock seconds of the run's last session, and its throughput over the steps of
    /// that session.
    pub wall_s: f64,
    /// Wall-clock seconds of the whole run, over every session that ran it (`wall_time.csv`;
    /// null where a resumed state's earlier time is not recorded).
    pub run_wall_s: Option<f64>,
    pub particles: usize,
    pub particle_steps_per_s: f64,
    /// Rotating tumblers: revolutions turned after settling.
    pub revolutions: Option<f64>,
    /// The scene's own temperature field: h_T, R², wall conductance, Pe, Nu.
    #[serde(flatten)]
    pub heat: HeatObservables,
    /// Mixing rate k_mix [1/s] (eq. 6.1), the final and asymptotic IS (eq. 2.43).
    pub k_mix: Option<f64>,
    pub intensity_of_segregation: Option<f64>,
    pub asymptotic_is: Option<f64>,
    /// With `[heat.companion]`: the same numbers of its field.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub companion: Option<CompanionObservables>,
    /// Heated scenes: mean and median duration [s] of the wall–particle contacts that ended
    /// (the reference's Fig. 42 sets h_T against it).
    pub wall_contact_mean_s: Option<f64>,
    pub wall_contact_median_s: Option<f64>,
    /// Dynamic angle of repose [degrees]: mean and standard deviation over its window.
    pub dynamic_angle_deg: Option<f64>,
    pub dynamic_angle_sd_deg: Option<f64>,
    /// Static angle of repose of a hopper's heap [degrees], or the steepness of a face that
    /// had no slope to fit.
    pub static_angle_deg: Option<f64>,
    pub heap_face_deg: Option<f64>,
    /// Discharged fraction of a hopper's mass, and when its flow stopped [s].
    pub discharged: Option<f64>,
    pub flow_stopped_s: Option<f64>,
    /// Adhesive binary mixtures: the Bond-number ratios ℜ1, ℜ2 (eqs. 3.2–3.3, what `kiln bond`
    /// prints) and the asymptotic state they predict, "mixed" or "segregated".
    pub bond_ratio_1: Option<f64>,
    pub bond_ratio_2: Option<f64>,
    pub predicted_state: Option<String>,
    /// The unit of every number above, by key ("1" for a pure number), so that a reader need
    /// not know the suffixes (the keys stay as they are for the readers that do).
    #[serde(default)]
    pub units: std::collections::BTreeMap<String, String>,
}

/// The units of `summary.json`'s numbers (the companion block's keys share the top level's).
pub const UNITS: [(&str, &str); 26] = [
    ("steps", "1"),
    ("simulated_s", "s"),
    ("wall_s", "s"),
    ("run_wall_s", "s"),
    ("particles", "1"),
    ("particle_steps_per_s", "1/s"),
    ("revolutions", "1"),
    ("h_t", "W/(m2 K)"),
    ("h_t_r_squared", "1"),
    ("wall_conductance", "W/(m2 K)"),
    ("final_mean_temperature", "K"),
    ("peclet", "1"),
    ("nusselt", "1"),
    ("k_mix", "1/s"),
    ("intensity_of_segregation", "1"),
    ("asymptotic_is", "1"),
    ("wall_contact_mean_s", "s"),
    ("wall_contact_median_s", "s"),
    ("dynamic_angle_deg", "degree"),
    ("dynamic_angle_sd_deg", "degree"),
    ("static_angle_deg", "degree"),
    ("heap_face_deg", "degree"),
    ("discharged", "fraction of the hopper's mass"),
    ("flow_stopped_s", "s"),
    ("bond_ratio_1", "1"),
    ("bond_ratio_2", "1"),
];

/// The heat numbers of one temperature field (in `summary.json` as keys of the enclosing
/// object).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HeatObservables {
    /// Apparent heat transfer coefficient h_T [W/(m² K)] (eq. 6.3) and its fit's R².
    pub h_t: Option<f64>,
    pub h_t_r_squared: Option<f64>,
    /// Σ Hc of the final state's wall contacts over the wetted wall area [W/(m² K)]: the
    /// bound h_T meets when the wall contacts limit the heating.
    pub wall_conductance: Option<f64>,
    /// ⟨T⟩ at the end of the run [K].
    pub final_mean_temperature: Option<f64>,
    /// Péclet number (eq. 6.2) and Nusselt number h_T λ / k_bed.
    pub peclet: Option<f64>,
    pub nusselt: Option<f64>,
}

impl HeatObservables {
    fn of(heating: Option<&HeatingSummary>, peclet: Option<f64>, nusselt: Option<f64>) -> Self {
        HeatObservables {
            h_t: heating.map(|h| h.h_t),
            h_t_r_squared: heating.map(|h| h.fit.r_squared),
            wall_conductance: heating.map(|h| h.wall_conductance),
            final_mean_temperature: heating.map(|h| h.final_mean_temperature),
            peclet,
            nusselt,
        }
    }
}

/// The companion temperature field's numbers in `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompanionObservables {
    pub label: String,
    pub conductivity_factor: f64,
    #[serde(flatten)]
    pub heat: HeatObservables,
}

impl Observables {
    pub fn of(scene: &Scene, s: &RunSummary) -> Observables {
        let mixing = s.mixing.as_ref();
        let bond = crate::analysis::bond::scene_binary_bond(scene);
        Observables {
            scene: scene.name.clone(),
            complete: s.complete,
            steps: s.steps,
            simulated_s: s.steps as f64 * scene.time.dt,
            wall_s: s.wall_seconds,
            run_wall_s: s.run_wall_seconds,
            particles: s.particles,
            particle_steps_per_s: s.particles as f64 * (s.steps - s.first_step) as f64
                / s.wall_seconds.max(1e-9),
            revolutions: match scene.container {
                crate::scene::Container::Tumbler { omega, .. } if omega != 0.0 => {
                    Some(scene.container_angle(s.steps) / std::f64::consts::TAU)
                }
                _ => None,
            },
            heat: HeatObservables::of(
                s.heating.as_ref(),
                mixing.and_then(|m| m.peclet),
                mixing.and_then(|m| m.nusselt),
            ),
            k_mix: mixing.map(|m| m.k_mix),
            intensity_of_segregation: mixing.map(|m| m.last.intensity_of_segregation),
            asymptotic_is: mixing.and_then(|m| m.asymptotic_is.map(|a| a.0)),
            companion: s.companion.as_ref().map(|c| CompanionObservables {
                label: c.label.clone(),
                conductivity_factor: c.conductivity_factor,
                heat: HeatObservables::of(c.heating.as_ref(), c.peclet, c.nusselt),
            }),
            wall_contact_mean_s: s.wall_contacts.as_ref().map(|c| c.mean),
            wall_contact_median_s: s.wall_contacts.as_ref().map(|c| c.median),
            dynamic_angle_deg: s.repose.as_ref().map(|r| r.mean_deg),
            dynamic_angle_sd_deg: s.repose.as_ref().map(|r| r.std_deg),
            static_angle_deg: s
                .hopper
                .as_ref()
                .and_then(|h| h.surface.as_ref().map(|f| f.angle_deg.abs())),
            heap_face_deg: s.hopper.as_ref().and_then(|h| h.steepest_face),
            discharged: s.hopper.as_ref().map(|h| h.discharged),
            flow_stopped_s: s.hopper.as_ref().and_then(|h| h.stopped_at),
            bond_ratio_1: bond.map(|b| b.ratio_1),
            bond_ratio_2: bond.map(|b| b.ratio_2),
            predicted_state: bond.map(|b| {
                if b.predicts_mixing() {
                    "mixed".to_owned()
                } else {
                    "segregated".to_owned()
                }
            }),
            units: UNITS
                .iter()
                .map(|(k, u)| (k.to_string(), u.to_string()))
                .collect(),
        }
    }

    /// The observables of an earlier run in `folder`, if it wrote a readable summary (files
    /// from before a field existed read it as absent).
    pub fn read(folder: &std::path::Path) -> Option<Observables> {
        let text = std::fs::read_to_string(folder.join(SUMMARY_FILE)).ok()?;
        serde_json::from_str(&text).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A summary written before a field existed still reads (a study run again goes on from
    /// it), and one written now reads back as it was, its heat numbers at the top level and in
    /// the companion block.
    #[test]
    fn summaries_of_earlier_versions_read_and_new_ones_round_trip() {
        // Written by an earlier kiln: no run_wall_s, final_mean_temperature or companion.
        let old = include_str!("../../docs/chapter6/circle_glass_18rpm_f0.5_stated/summary.json");
        let mut read: Observables = serde_json::from_str(old).expect("an earlier summary reads");
        assert!(read.complete);
        assert!(read.heat.h_t.is_some_and(|h| h > 0.0));
        let mut companion = read.heat.clone();
        companion.h_t = read.heat.h_t.map(|h| h * 200.0);
        read.companion = Some(CompanionObservables {
            label: "al".into(),
            conductivity_factor: 1000.0,
            heat: companion,
        });
        let text = serde_json::to_string(&read).unwrap();
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        for key in [
            "h_t",
            "h_t_r_squared",
            "wall_conductance",
            "peclet",
            "nusselt",
        ] {
            assert!(value.get(key).is_some(), "{key} at the top level: {text}");
            assert!(
                value["companion"].get(key).is_some(),
                "{key} in companion: {text}"
            );
        }
        assert_eq!(serde_json::from_str::<Observables>(&text).unwrap(), read);
        // Every number has its unit, and every unit its number.
        let units: Vec<&str> = UNITS.iter().map(|(k, _)| *k).collect();
        for (key, _) in value.as_object().unwrap() {
            let text_only = ["scene", "complete", "predicted_state", "companion", "units"];
            assert!(
                text_only.contains(&key.as_str()) || units.contains(&key.as_str()),
                "{key} has no unit in UNITS"
            );
        }
        for key in units {
            assert!(
                value.get(key).is_some(),
                "UNITS names {key}, summary.json has none"
            );
        }
    }
}
