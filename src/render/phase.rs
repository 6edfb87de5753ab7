//! Phase diagrams as PNG (the reference's Figs. 13, 22–24 in `janus_phase.rs`, Fig. 31 here):
//! panels side by side over the same two dimensionless axes, each shaded by the regions a
//! prediction assigns, with dotted contour lines, open or filled symbols and labelled systems.

use std::path::Path;

use plotters::prelude::*;

use super::plot::{register_font, PlotError};

/// One panel: its title, the shade index at (x, y) (0 = unshaded; k = the k-th of the
/// diagram's shades, drawn darker as k grows), dotted contours and labelled points.
pub struct Panel<'a> {
    pub title: String,
    pub shade: &'a dyn Fn(f64, f64) -> usize,
    pub contours: Vec<(String, Vec<(f64, f64)>)>,
    pub points: Vec<(String, f64, f64)>,
    /// Unlabelled symbols (x, y, filled): open or filled circles.
    pub symbols: Vec<(f64, f64, bool)>,
}

/// Axes and legend shared by the panels.
pub struct Axes<'a> {
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    /// Legend of shades 1, 2, …
    pub shades: &'a [&'a str],
}

/// Shade cells per panel side.
const CELLS: usize = 160;

/// Writes `panels` three to a row, 480 × 520 px each.
pub fn phase_diagram(
    path: &Path,
    title: &str,
    axes: &Axes<'_>,
    panels: &[Panel<'_>],
) -> Result<(), PlotError> {
    let fail = |e: &dyn std::fmt::Display| PlotError {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    register_font();
    // Three panels to a row.
    let columns = panels.len().clamp(1, 3);
    let rows = panels.len().div_ceil(columns).max(1);
    let (width, height) = (480 * columns as u32, 40 + 520 * rows as u32);
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| fail(&e))?;
    let greys = |k: usize| {
        let level = 235 - (k.min(6) as u8) * 35;
        RGBColor(level, level, level)
    };
    let (x0, x1) = axes.x_range;
    let (y0, y1) = axes.y_range;
    for (area, panel) in root.split_evenly((rows, columns)).iter().zip(panels) {
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| fail(&e))?;
        let (dx, dy) = ((x1 - x0) / CELLS as f64, (y1 - y0) / CELLS as f64);
        let cells = (0..CELLS).flat_map(|i| (0..CELLS).map(move |j| (i, j)));
        chart
            .draw_series(cells.filter_map(|(i, j)| {
                let (x, y) = (x0 + (i as f64 + 0.5) * dx, y0 + (j as f64 + 0.5) * dy);
                let k = (panel.shade)(x, y);
                (k > 0).then(|| {
                    let (xa, ya) = (x0 + i as f64 * dx, y0 + j as f64 * dy);
                    Rectangle::new([(xa, ya), (xa + dx, ya + dy)], greys(k).filled())
                })
            }))
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(axes.x_label)
            .y_desc(axes.y_label)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(|e| fail(&e))?;
        for (label, curve) in &panel.contours {
            let inside: Vec<(f64, f64)> = curve
                .iter()
                .copied()
                .filter(|&(x, y)| x >= x0 && x <= x1 && y >= y0 && y <= y1)
                .collect();
            chart
                .draw_series(
                    inside
                        .iter()
                        .step_by(3)
                        .map(|&p| Circle::new(p, 1, BLACK.filled())),
                )
                .map_err(|e| fail(&e))?;
            // The label sits on the curve where it has 3/4 of the x range behind it, or where
            // it leaves the top of the panel.
            let at = inside
                .iter()
                .find(|p| p.0 >= x0 + 0.75 * (x1 - x0))
                .filter(|p| p.1 < y0 + 0.92 * (y1 - y0))
                .or_else(|| inside.iter().find(|p| p.1 < y0 + 0.92 * (y1 - y0)));
            if let Some(&(x, y)) = at {
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at((x, y))
                            + Text::new(label.clone(), (2, -16), ("sans-serif", 13)),
                    ))
                    .map_err(|e| fail(&e))?;
            }
        }
        chart
            .draw_series(panel.symbols.iter().map(|&(x, y, filled)| {
                let style = if filled {
                    BLACK.filled()
                } else {
                    BLACK.stroke_width(1)
                };
                Circle::new((x, y), 4, style)
            }))
            .map_err(|e| fail(&e))?;
        for (label, x, y) in &panel.points {
            chart
                .draw_series([EmptyElement::at((*x, *y))
                    + Circle::new((0, 0), 4, RGBColor(180, 30, 30).filled())
                    + Text::new(label.clone(), (6, -14), ("sans-serif", 14))])
                .map_err(|e| fail(&e))?;
        }
        // The legend of the shades, in the first panel's upper right.
        for (k, name) in axes.shades.iter().enumerate() {
            let colour = greys(k + 1);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x0, y0)],
                    colour.filled(),
                )))
                .map_err(|e| fail(&e))?
                .label(*name)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 16, y + 6)], colour.filled())
                });
        }
        if !axes.shades.is_empty() {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(|e| fail(&e))?;
        }
    }
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}

/// Table 7's aids as (label, α, β, φ) (B with φ = 0.05, see `analysis::flow_aid`).
pub const TABLE_7_AIDS: [(&str, f64, f64, f64); 7] = [
    ("A", 1.0, 0.5, 0.2),
    ("B", 1.0, 0.5, 0.05),
    ("C1", 1.0, 0.5, 0.3),
    ("C2", 1.0, 0.5, 0.5),
    ("C3", 1.0, 0.5, 0.7),
    ("D", 0.5, 0.5, 0.1),
    ("E", 2.0, 0.5, 0.4),
];

/// Fig. 31: the flow-aid phase diagram in the β–φ plane at α = 0.5, 1, 2; shades where the
/// aids mix with the host (eq. 5.3) at k1 = 1, 0.5, 0.25; dotted contours of ℜ3 (eq. 5.2);
/// `marked` systems (label, α, β, φ) drawn in the panel of their α.
pub fn flow_aid_diagram(path: &Path, marked: &[(String, f64, f64, f64)]) -> Result<(), PlotError> {
    use crate::analysis::flow_aid::mixing_ratios;
    let alphas = [0.5, 1.0, 2.0];
    let shades: Vec<Box<dyn Fn(f64, f64) -> usize>> = alphas
        .iter()
        .map(|&alpha| {
            Box::new(move |beta: f64, phi: f64| {
                let (r1, r2) = mixing_ratios(alpha, beta, phi);
                let worst = r1.max(r2);
                [1.0, 0.5, 0.25].iter().filter(|&&k1| worst < k1).count()
            }) as Box<dyn Fn(f64, f64) -> usize>
        })
        .collect();
    let contours = || -> Vec<(String, Vec<(f64, f64)>)> {
        [0.05, 0.1, 0.25, 0.5, 1.0]
            .iter()
            .map(|&k2| {
                // ℜ3 = 2φβ/(1+β) = k2  ⇔  φ = k2 (1 + β) / (2β).
                let curve = (1..=400)
                    .map(|i| {
                        let beta = i as f64 / 400.0;
                        (beta, k2 * (1.0 + beta) / (2.0 * beta))
                    })
                    .collect();
                (format!("R3={k2}"), curve)
            })
            .collect()
    };
    let panels: Vec<Panel<'_>> = alphas
        .iter()
        .zip(&shades)
        .map(|(&alpha, shade)| Panel {
            title: format!("alpha = rho_a/rho_1 = {alpha}"),
            shade: shade.as_ref(),
            contours: contours(),
            points: marked
                .iter()
                .filter(|m| (m.1 - alpha).abs() < 1e-9)
                .map(|(label, _, beta, phi)| (label.clone(), *beta, *phi))
                .collect(),
            symbols: Vec::new(),
        })
        .collect();
    phase_diagram(
        path,
        "Flow aids (Fig. 31): aids mix with the host (eq. 5.3) where shaded; dotted: R3 = Bo_1a1/Bo_11 (eq. 5.2)",
        &Axes {
            x_label: "beta = R_a / R_1",
            y_label: "phi = sqrt(G_aa / G_11)",
            x_range: (0.0, 1.0),
            y_range: (0.0, 1.5),
            shades: &["R1, R2 < 1", "R1, R2 < 0.5", "R1, R2 < 0.25"],
        },
        &panels,
    )
}
