//! The agents' paths in one episode of an `each` network: each agent's
//! centroid at every control step, coloured by time, over the field its
//! network senses (its value at the episode's end, in grey), with a colour
//! bar for each and the axes in µm.

use plotters::prelude::*;

use super::{plot_error, Canvas};
use crate::experiment::learning::EpisodeRow;
use crate::model::Field;
use crate::units::format_quantity;

use super::colour::{bar, grey, viridis as colour};

/// The figure of `row`'s tracks (D = 2 values per control step) with the
/// control steps' times from `dt`; `bounds` the plotted box (m), `field`
/// the field drawn under them, if any.
pub fn paths(
    row: &EpisodeRow,
    dt: f64,
    bounds: [(f64, f64); 2],
    field: Option<&Field>,
    title: &str,
) -> std::io::Result<Vec<u8>> {
    let um = 1e6;
    let [(x0, x1), (y0, y1)] = bounds;
    let end = row.steps as f64 * dt;
    let times: Vec<f64> = row.episode.steps.iter().map(|&s| s as f64 * dt).collect();
    // The field on a grid, at the episode's end.
    let n = 120;
    let mut values = Vec::with_capacity(n * n);
    if let Some(f) = field {
        let mut stack = Vec::with_capacity(f.value.depth);
        for j in 0..n {
            for i in 0..n {
                let x = x0 + (i as f64 + 0.5) / n as f64 * (x1 - x0);
                let y = y0 + (j as f64 + 0.5) / n as f64 * (y1 - y0);
                values.push(f.value.at([x, y, 0.0], end, &mut stack));
            }
        }
    }
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let hi = finite.clone().fold(f64::NEG_INFINITY, f64::max);
    let lo = finite.fold(f64::INFINITY, f64::min);
    let span = if hi > lo { hi - lo } else { 1.0 };

    let mut c = Canvas::new(900, 680);
    {
        let area = c.area();
        let (plot, bars) = area.split_horizontally(640);
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(x0 * um..x1 * um, y0 * um..y1 * um)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (µm)")
            .y_desc("y (µm)")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_error)?;
        if field.is_some() {
            let (dx, dy) = ((x1 - x0) / n as f64 * um, (y1 - y0) / n as f64 * um);
            chart
                .draw_series(values.iter().enumerate().map(|(k, v)| {
                    let (i, j) = ((k % n) as f64, (k / n) as f64);
                    let (x, y) = (x0 * um + i * dx, y0 * um + j * dy);
                    Rectangle::new([(x, y), (x + dx, y + dy)], grey((v - lo) / span).filled())
                }))
                .map_err(plot_error)?;
        }
        for track in &row.tracks {
            let points: Vec<(f64, f64)> = track
                .chunks_exact(2)
                .map(|p| (p[0] * um, p[1] * um))
                .collect();
            for (k, w) in points.windows(2).enumerate() {
                let a = times.get(k).copied().unwrap_or(0.0) / end.max(f64::MIN_POSITIVE);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![w[0], w[1]],
                        colour(a).stroke_width(2),
                    )))
                    .map_err(plot_error)?;
            }
            if let Some(&p) = points.last() {
                chart
                    .draw_series(std::iter::once(Circle::new(p, 3, BLACK.filled())))
                    .map_err(plot_error)?;
            }
        }
        // Colour bars: time, then the field.
        let (time_bar, field_bar) = bars.split_horizontally(130);
        bar(&time_bar, 0.0, end, "time (s)", &colour)?;
        if let Some(f) = field {
            let unit = format_quantity(1.0, f.dimension);
            let unit = unit.trim_start_matches('1').trim();
            let desc = if unit.is_empty() {
                f.name.clone()
            } else {
                format!("{} ({unit})", f.name)
            };
            bar(&field_bar, lo, lo + span, &desc, &grey)?;
        }
        area.present().map_err(plot_error)?;
    }
    c.png()
}
