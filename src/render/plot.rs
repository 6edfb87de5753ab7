//! Curves as PNG plots with labelled axes (plotters, bitmap backend), with the DejaVu Sans font
//! compiled in so that plotting needs no system fonts.

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

pub(super) static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Registers the compiled-in font as "sans-serif" (once).
pub(super) fn register_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("cannot plot {path}: {reason}")]
pub struct PlotError {
    pub path: String,
    pub reason: String,
}

/// A tick label showing enough digits to tell neighbouring ticks apart.
fn axis_label(v: f64, span: f64, scale: f64) -> String {
    if (1e-3..1e5).contains(&scale) && span > 0.0 {
        let decimals = (2.0 - span.log10().floor()).clamp(0.0, 8.0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}

/// One named curve.
pub struct Series<'a> {
    pub name: &'a str,
    pub points: &'a [(f64, f64)],
    /// Draw as markers instead of a line (measured points under a fitted line).
    pub markers: bool,
}

/// How an axis maps values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Linear,
    /// Decades; non-positive values are left out.
    Log,
}

/// Writes a line plot of `series` to `path` (800 × 560 px).
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<(), PlotError> {
    scaled_plot(
        path,
        title,
        x_label,
        y_label,
        (Scale::Linear, Scale::Linear),
        series,
    )
}

/// Writes a plot of `series` with the given (x, y) axis scales. Log axes are drawn over log10
/// of the values with ticks labelled in the values themselves.
pub fn scaled_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    scales: (Scale, Scale),
    series: &[Series<'_>],
) -> Result<(), PlotError> {
    let map = |v: f64, scale: Scale| match scale {
        Scale::Linear => v,
        Scale::Log if v > 0.0 => v.log10(),
        Scale::Log => f64::NAN,
    };
    let mapped: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .map(|&(x, y)| (map(x, scales.0), map(y, scales.1)))
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect()
        })
        .collect();
    let series: Vec<Series<'_>> = series
        .iter()
        .zip(&mapped)
        .map(|(s, m)| Series {
            name: s.name,
            points: m,
            markers: s.markers,
        })
        .collect();
    let fail = |e: &dyn std::fmt::Display| PlotError {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    register_font();
    let all = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(x0.is_finite() && y0.is_finite()) {
        return Err(fail(&"no finite points"));
    }
    let pad = |lo: f64, hi: f64| {
        let span = (hi - lo).abs().max(1e-12 * hi.abs().max(1e-30));
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let ((x0, x1), (y0, y1)) = (pad(x0, x1), pad(y0, y1));
    let x_span = x1 - x0;
    let (y_span, y_scale) = (y1 - y0, y0.abs().max(y1.abs()));
    let root = BitMapBackend::new(path, (800, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(84)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| fail(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .x_label_formatter(&|v| match scales.0 {
            Scale::Log => format!("{:.1e}", 10f64.powf(*v)),
            Scale::Linear if !(0.01..=1e4).contains(&x_span) => format!("{v:.2e}"),
            Scale::Linear => format!("{v:.3}"),
        })
        .y_label_formatter(&|v| match scales.1 {
            Scale::Log => format!("{:.1e}", 10f64.powf(*v)),
            Scale::Linear => axis_label(*v, y_span, y_scale),
        })
        .draw()
        .map_err(|e| fail(&e))?;
    let palette = [
        RGBColor(31, 58, 147),
        RGBColor(242, 142, 43),
        RGBColor(140, 20, 30),
        RGBColor(40, 150, 60),
        RGBColor(120, 190, 235),
        RGBColor(95, 45, 140),
    ];
    for (k, s) in series.iter().enumerate() {
        let colour = palette[k % palette.len()];
        if s.markers {
            chart
                .draw_series(
                    s.points
                        .iter()
                        .map(|&(x, y)| Circle::new((x, y), 3, colour.filled())),
                )
                .map_err(|e| fail(&e))?
                .label(s.name)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
        } else {
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(|e| fail(&e))?
                .label(s.name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}
