//! `kiln study`: predict → simulate → compare for a mixing system (chapters 3–4). From one
//! scenario it derives the cases the reference compares — the free-flowing counterpart (no
//! surface energy anywhere, no Janus particles), the adhesive binary system (the Janus species
//! removed, the pair's shares rescaled to the whole bed) and, when the scene has one, the
//! Janus system as given — each with the state its Bond numbers predict (eqs. 3.2–3.5,
//! 4.2–4.4), and gathers the runs' asymptotic IS (the mean over the last half revolution) next
//! to it.

use std::path::Path;

use crate::analysis::bond::scene_binary_bond;
use crate::analysis::janus::scene_janus_system;
use crate::scene::Scene;

/// One case of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyCase {
    /// `free-flowing`, `adhesive` or `janus`.
    pub name: &'static str,
    /// Its scenario text.
    pub text: String,
}

/// The cases of a scenario (already set by any `--set`), in the reference's order.
pub fn study_cases(text: &str) -> Result<Vec<StudyCase>, String> {
    let base: toml::Table = text.parse().map_err(|e| format!("{e}"))?;
    let species = base
        .get("species")
        .and_then(|s| s.as_array())
        .ok_or("the scenario has no [[species]]")?;
    let is_janus = |s: &toml::Value| s.get("janus").is_some();
    let plain = species.iter().filter(|s| !is_janus(s)).count();
    if plain != 2 {
        return Err(format!(
            "a study needs a binary system: two plain species (and optionally a Janus one); this scenario has {plain} plain species"
        ));
    }
    let name = base
        .get("name")
        .and_then(|n| n.as_str())
        .unwrap_or("study")
        .to_owned();
    let renamed = |mut t: toml::Table, case: &str| {
        t.insert("name".into(), format!("{name}_{case}").into());
        t
    };
    // Without the Janus species: the pair's shares scaled up to the whole bed.
    let mut adhesive = base.clone();
    if let Some(toml::Value::Array(list)) = adhesive.get_mut("species") {
        let removed: f64 = list
            .iter()
            .filter(|s| is_janus(s))
            .map(|s| share_of(s).unwrap_or(0.0))
            .sum();
        list.retain(|s| !is_janus(s));
        if removed > 0.0 && removed < 1.0 {
            for s in list.iter_mut() {
                for key in ["share", "area_share"] {
                    if let Some(v) = s.get(key).and_then(toml::Value::as_float) {
                        s.as_table_mut()
                            .map(|t| t.insert(key.into(), (v / (1.0 - removed)).into()));
                    }
                }
            }
        }
    }
    let mut free = adhesive.clone();
    if let Some(toml::Value::Array(list)) = free.get_mut("material") {
        for m in list.iter_mut().filter_map(toml::Value::as_table_mut) {
            m.remove("surface_energy");
        }
    }
    let mut cases = vec![
        StudyCase {
            name: "free-flowing",
            text: toml::to_string(&renamed(free, "free")).map_err(|e| e.to_string())?,
        },
        StudyCase {
            name: "adhesive",
            text: toml::to_string(&renamed(adhesive, "adhesive")).map_err(|e| e.to_string())?,
        },
    ];
    if species.iter().any(is_janus) {
        cases.push(StudyCase {
            name: "janus",
            text: toml::to_string(&renamed(base, "janus")).map_err(|e| e.to_string())?,
        });
    }
    Ok(cases)
}

fn share_of(s: &toml::Value) -> Option<f64> {
    s.get("area_share")
        .or_else(|| s.get("share"))
        .and_then(toml::Value::as_float)
}

/// What a case's Bond numbers predict: `mixed`, `segregated`, or none (free-flowing: no
/// adhesion to predict from).
pub fn prediction(scene: &Scene) -> Option<String> {
    if let Some(j) = scene_janus_system(scene) {
        let b = j.bond();
        return Some(format!(
            "{} (R_J = {:.2}, {})",
            if b.predicts_mixing() {
                "mixed"
            } else {
                "segregated"
            },
            b.ratio(),
            b.role().name()
        ));
    }
    scene_binary_bond(scene).map(|b| {
        format!(
            "{} (R1 = {:.2}, R2 = {:.2})",
            if b.predicts_mixing() {
                "mixed"
            } else {
                "segregated"
            },
            b.ratio_1,
            b.ratio_2
        )
    })
}

/// A finished case's measured mixing: the asymptotic IS from its summary.json and the IS
/// curve (revolutions, IS) from its mixing.csv.
pub fn measured(folder: &Path) -> (Option<f64>, Vec<(f64, f64)>) {
    let asymptotic = crate::run::Observables::read(folder).and_then(|o| o.asymptotic_is);
    let curve = std::fs::read_to_string(folder.join("mixing.csv"))
        .map(|t| {
            t.lines()
                .skip(1)
                .filter_map(|l| {
                    let v: Vec<f64> = l.split(',').filter_map(|x| x.parse().ok()).collect();
                    (v.len() >= 3).then(|| (v[1], v[2]))
                })
                .collect()
        })
        .unwrap_or_default();
    (asymptotic, curve)
}

/// How close to its asymptote a mixing curve (revolutions, IS) has come: the mean IS over its
/// last revolution and over the revolution before (section 3.2 runs "5–12 revolutions,
/// depending on the time required to reach its asymptotic state"; kiln calls a curve
/// asymptotic when the two means differ by less than [`ASYMPTOTE_TOLERANCE`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Asymptote {
    pub last: f64,
    pub before: f64,
}

/// Largest change of the per-revolution mean IS that counts as asymptotic.
pub const ASYMPTOTE_TOLERANCE: f64 = 0.01;

impl Asymptote {
    /// The two means, where the curve spans at least two revolutions (with samples in each).
    pub fn of(curve: &[(f64, f64)]) -> Option<Asymptote> {
        let end = curve.last()?.0;
        let mean = |from: f64, to: f64| {
            let v: Vec<f64> = curve
                .iter()
                .filter(|(r, _)| *r > from && *r <= to)
                .map(|(_, is)| *is)
                .collect();
            (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
        };
        if end < 2.0 {
            return None;
        }
        Some(Asymptote {
            last: mean(end - 1.0, end)?,
            before: mean(end - 2.0, end - 1.0)?,
        })
    }

    pub fn reached(&self) -> bool {
        (self.last - self.before).abs() < ASYMPTOTE_TOLERANCE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_curve_is_asymptotic_when_its_last_two_revolutions_agree() {
        let falling: Vec<(f64, f64)> = (1..=300)
            .map(|k| (k as f64 / 100.0, 0.5 - 0.05 * k as f64 / 100.0))
            .collect();
        let a = Asymptote::of(&falling).unwrap();
        assert!(!a.reached(), "{a:?}");
        let flat: Vec<(f64, f64)> = (1..=300)
            .map(|k| (k as f64 / 100.0, 0.3 + 0.004 * ((k % 7) as f64 - 3.0)))
            .collect();
        assert!(Asymptote::of(&flat).unwrap().reached());
        assert_eq!(Asymptote::of(&flat[..150]), None, "under two revolutions");
    }
}
