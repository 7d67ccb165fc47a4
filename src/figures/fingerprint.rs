//! A fingerprint as a map (paper Fig. 9): one column per channel (the
//! sorter's 11 roots), one row per frame (15), coloured by the magnitude
//! from 0 to the largest of the figures compared, with the frames' times on
//! the axis and a colour bar in the sensor's unit.

use plotters::prelude::*;

use super::colour::{bar, viridis};
use super::{plot_error, Canvas};
use crate::units::{format_quantity, Dimension};

/// What the map's axes and title say.
pub struct Axes<'a> {
    /// The title (the run and its population).
    pub title: &'a str,
    /// The sensor's name and quantity, for the colour bar.
    pub quantity: &'a str,
    /// The sensor's unit.
    pub dimension: Dimension,
    /// Time of the first frame and between frames, s.
    pub start: f64,
    /// Between frames, s.
    pub every: f64,
}

/// `values` frame-major (`channels` per frame); `scale` is the magnitude
/// at the top of the colour map (shared by the figures to compare, so they
/// are comparable). PNG.
pub fn draw(
    values: &[f64],
    channels: usize,
    scale: f64,
    axes: &Axes<'_>,
) -> std::io::Result<Vec<u8>> {
    let channels = channels.max(1);
    let frames = values.len() / channels;
    // Times in ms when the fingerprint lasts less than a second.
    let last = axes.start + axes.every * frames as f64;
    let (k, time_unit) = if last < 1.0 { (1e3, "ms") } else { (1.0, "s") };
    let t = |f: f64| (axes.start + axes.every * f) * k;
    let scale = if scale > 0.0 { scale } else { 1.0 };
    let mut c = Canvas::new(800, 560);
    {
        let area = c.area();
        let (plot, legend) = area.split_horizontally(640);
        let mut chart = ChartBuilder::on(&plot)
            .caption(axes.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5..channels as f64 - 0.5, t(-0.5)..t(frames as f64 - 0.5))
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("channel")
            .x_labels(channels.min(12))
            .x_label_formatter(&|x| format!("{}", x.round() as i64))
            .y_desc(format!("frame time ({time_unit})"))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series((0..frames * channels).map(|i| {
                let (f, ch) = ((i / channels) as f64, (i % channels) as f64);
                let v = values[i].abs() / scale;
                Rectangle::new(
                    [(ch - 0.5, t(f - 0.5)), (ch + 0.5, t(f + 0.5))],
                    viridis(v).filled(),
                )
            }))
            .map_err(plot_error)?;
        let unit = format_quantity(1.0, axes.dimension);
        let unit = unit.trim_start_matches('1').trim();
        let desc = format!(
            "|{}| ({})",
            axes.quantity,
            if unit.is_empty() { "1" } else { unit }
        );
        bar(&legend, 0.0, scale, &desc, &viridis)?;
        area.present().map_err(plot_error)?;
    }
    c.png()
}
