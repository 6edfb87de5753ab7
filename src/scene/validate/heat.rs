//! The `[heat]` table.

use super::{Checker, SceneError};
use crate::scene::{Container, Heat, HeatCompanion, Material, Species};

impl Checker<'_> {
    pub(super) fn heat(
        &self,
        h: &crate::scene::file::HeatFile,
        materials: &[Material],
        species: &[Species],
        container: &Container,
    ) -> Result<Heat, SceneError> {
        let initial_temperature = self.range(
            "heat.initial_temperature",
            h.initial_temperature,
            0.0,
            f64::INFINITY,
            "a positive absolute temperature in K",
        )?;
        let wall_temperature = match (h.wall_temperature, container) {
            (Some(t), Container::Collision { .. }) => {
                return Err(self.bad(
                    "heat.wall_temperature",
                    t,
                    "a collision rig has no walls to heat",
                ))
            }
            (Some(t), _) => Some(self.range(
                "heat.wall_temperature",
                t,
                0.0,
                f64::INFINITY,
                "a positive absolute temperature in K",
            )?),
            (None, _) => None,
        };
        let wall_conductance_ratio = self.range(
            "heat.wall_conductance_ratio",
            h.wall_conductance_ratio.unwrap_or(1.0),
            0.0,
            f64::INFINITY,
            "a positive ratio Hc_WP / Hc_PP",
        )?;
        // Every material in thermal contact needs both properties.
        let mut used: Vec<usize> = species.iter().map(|s| s.material).collect();
        if let (Some(wall_material), Some(_)) = (container.wall_material(), wall_temperature) {
            used.push(wall_material);
        }
        for &m in &used {
            let mat = &materials[m];
            for (field, value) in [
                ("conductivity", mat.conductivity),
                ("heat_capacity", mat.heat_capacity),
            ] {
                if value.is_none() {
                    return Err(self.bad(
                        format!("material[{m}].{field}"),
                        "(missing)",
                        format!(
                            "material \"{}\" is used in a heated scene and needs {field}",
                            mat.name
                        ),
                    ));
                }
            }
        }
        let profile_angles = h
            .profile_angles
            .clone()
            .unwrap_or_else(|| vec![30.0, 60.0, 90.0, 120.0, 150.0]);
        for &a in &profile_angles {
            self.range(
                "heat.profile_angles",
                a,
                0.0,
                180.0,
                "angles in (0, 180) degrees from the free surface into the bed",
            )?;
        }
        let companion = match &h.companion {
            None => None,
            Some(c) => Some(self.companion(c)?),
        };
        Ok(Heat {
            wall_temperature,
            wall_conductance_ratio,
            initial_temperature,
            profile_angles,
            companion,
        })
    }

    fn companion(
        &self,
        c: &crate::scene::file::CompanionFile,
    ) -> Result<HeatCompanion, SceneError> {
        let conductivity_factor = self.range(
            "heat.companion.conductivity_factor",
            c.conductivity_factor,
            0.0,
            f64::INFINITY,
            "a positive factor on every conductivity",
        )?;
        let simple = |ch: char| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_';
        if c.label.is_empty() || !c.label.chars().all(simple) {
            return Err(self.bad(
                "heat.companion.label",
                format!("\"{}\"", c.label),
                "a label names output files: use letters, digits, - and _ (e.g. \"aluminium\")",
            ));
        }
        Ok(HeatCompanion {
            label: c.label.clone(),
            conductivity_factor,
        })
    }
}
