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
            temperature_scale: match &im.temperature_scale {
                Some(t) => t.parse().map_err(|e: String| {
                    self.bad(key("temperature_scale"), format!("\"{t}\""), e)
                })?,
                None => defaults.temperature_scale,
            },
            scaled_top: im.scaled_top.unwrap_or(defaults.scaled_top),
        };
        if let Some(why) =
            crate::scene::output::scaled_top_refusal(options.scaled_top, options.temperature_scale)
        {
            return Err(self.bad(key("scaled_top"), options.scaled_top, why));
        }
        if options.field_map && options.view != crate::scene::output::View::Axial {
            return Err(self.bad(
                key("field_map"),
                "true",
                "field maps are cross-sections: use view = \"axial\"",
            ));
        }
        if options.coloring == crate::scene::output::Coloring::Temperature && self.heated.is_none()
        {
            return Err(self.bad(
                key("color"),
                "\"temperature\"",
                "the scene has no [heat] table, so no temperatures",
            ));
        }
        if options.temperature_scale == crate::scene::output::TemperatureScale::Walls
            && self
                .heated
                .as_ref()
                .is_none_or(|h| h.wall_temperature.is_none())
        {
            return Err(self.bad(
                key("temperature_scale"),
                "\"walls\"",
                "the walls' scale runs from the bed's initial temperature to the wall \
                 temperature; this scene holds no wall at a temperature (heat.wall_temperature)",
            ));
        }
        let steps = self.schedule(
            &format!("output.image[{k}]"),
            (im.every, im.every_revolutions, im.at.as_deref()),
            time,
            container,
        )?;
        let name = im.name.clone().unwrap_or_else(|| format!("image{k}"));
        self.file_stem(&key("name"), &name)?;
        Ok(ImageSeries {
            name,
            steps,
            options,
        })
    }
}
