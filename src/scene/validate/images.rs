//! `[[output.image]]` series.

use super::{Checker, SceneError};
use crate::scene::output::{ImageSeries, RenderOptions, MAX_IMAGE_SIDE};
use crate::scene::{Container, TimeControl};

impl Checker<'_> {
    pub(super) fn image_series(
        &self,
        k: usize,
        im: &crate::scene::file::ImageFile,
        time: &TimeControl,
        container: &Container,
    ) -> Result<ImageSeries, SceneError> {
        let key = |field: &str| format!("output.image[{k}].{field}");
        let side = |field: &str, v: Option<u32>, default: u32| -> Result<u32, SceneError> {
            let v = v.unwrap_or(default);
            if (64..=MAX_IMAGE_SIDE).contains(&v) {
                Ok(v)
            } else {
                Err(self.bad(
                    key(field),
                    v,
                    format!("must be in 64..={MAX_IMAGE_SIDE} pixels"),
                ))
            }
        };
        let defaults = RenderOptions::default();
        let options = RenderOptions {
            width: side("width", im.width, defaults.width)?,
            height: side("height", im.height, defaults.height)?,
            coloring: match &im.color {
                Some(c) => c
                    .parse()
                    .map_err(|e: String| self.bad(key("color"), format!("\"{c}\""), e))?,
                None => defaults.coloring,
            },
            view: match &im.view {
                Some(v) => v
                    .parse()
                    .map_err(|e: String| self.bad(key("view"), format!("\"{v}\""), e))?,
                None => defaults.view,
            },
            show_walls: im.show_walls.unwrap_or(true),
            slice_thickness: match im.slice_d {
                Some(s) => Some(
                    self.range(
                        &key("slice_d"),
                        s,
                        0.0,
                        1e6,
                        "a positive thickness in particle diameters",
                    )? * self.diameter,
                ),
                None => None,
            },
            field_map: im.field_map.unwrap_or(false),
        };
        if options.field_map && options.view != crate::scene::output::View::Axial {
            return Err(self.bad(
                key("field_map"),
                "true",
                "field maps are cross-sections: use view = \"axial\"",
            ));
        }
        let dt = time.dt;
        let end = time.total_steps;
        let every_steps = |every: f64, what: &str| -> Result<Vec<u64>, SceneError> {
            let n = (every / dt).round() as u64;
            if !(every.is_finite() && n >= 1) {
                return Err(self.bad(
                    key(what),
                    every,
                    "must be a positive interval of at least one time step",
                ));
            }
            Ok((1..=end / n).map(|m| m * n).collect())
        };
        if options.coloring == crate::scene::output::Coloring::Temperature && self.heated.is_none()
        {
            return Err(self.bad(
                key("color"),
                "\"temperature\"",
                "the scene has no [heat] table, so no temperatures",
            ));
        }
        let steps = match (im.every, im.every_revolutions, &im.at) {
            (Some(e), None, None) => every_steps(e, "every")?,
            (None, Some(r), None) => match container {
                Container::Tumbler { omega, .. } if *omega > 0.0 => {
                    // Revolutions count from the end of settling.
                    let per = r * std::f64::consts::TAU / omega;
                    let n = (per / dt).round().max(1.0) as u64;
                    (1..)
                        .map(|m| time.settle_steps + m * n)
                        .take_while(|&s| s <= end)
                        .collect()
                }
                _ => {
                    return Err(self.bad(
                        key("every_revolutions"),
                        r,
                        "only a rotating tumbler counts revolutions; use `every` [s]",
                    ))
                }
            },
            (None, None, Some(at)) => {
                let mut steps = Vec::new();
                for &t in at {
                    let s = (t / dt).round();
                    if !(t.is_finite() && t >= 0.0) || s as u64 > end {
                        return Err(self.bad(
                            key("at"),
                            t,
                            format!(
                                "snapshot times must lie within the run, 0..={:.6} s",
                                end as f64 * dt
                            ),
                        ));
                    }
                    steps.push(s as u64);
                }
                steps.sort_unstable();
                steps.dedup();
                steps
            }
            _ => {
                return Err(self.bad(
                    key("every"),
                    "(schedule)",
                    "give exactly one of every [s], every_revolutions or at = [times in s]",
                ))
            }
        };
        Ok(ImageSeries {
            name: im.name.clone().unwrap_or_else(|| format!("image{k}")),
            steps,
            options,
        })
    }
}
