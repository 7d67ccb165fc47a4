//! Colour maps and the colour bar that says what a colour means.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot_error;

/// A perceptually ordered map, dark blue (0) through green to yellow (1)
/// (after viridis), for time and for magnitudes.
pub fn viridis(a: f64) -> RGBColor {
    let a = a.clamp(0.0, 1.0);
    let stops = [
        (68.0, 1.0, 84.0),
        (33.0, 145.0, 140.0),
        (253.0, 231.0, 37.0),
    ];
    let (i, f) = if a < 0.5 {
        (0, a * 2.0)
    } else {
        (1, a * 2.0 - 1.0)
    };
    let (r0, g0, b0) = stops[i];
    let (r1, g1, b1) = stops[i + 1];
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(r0, r1), mix(g0, g1), mix(b0, b1))
}

/// Greys for a field under other marks: white (0) to mid grey (1).
pub fn grey(a: f64) -> RGBColor {
    let v = (255.0 - 150.0 * a.clamp(0.0, 1.0)).round() as u8;
    RGBColor(v, v, v)
}

/// A vertical colour bar in `area`: `paint` over `bottom .. top`, the
/// values labelled on its left with `desc` (the quantity and its unit).
pub fn bar(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    bottom: f64,
    top: f64,
    desc: &str,
    paint: &dyn Fn(f64) -> RGBColor,
) -> std::io::Result<()> {
    let top = if top > bottom { top } else { bottom + 1.0 };
    let mut legend = ChartBuilder::on(area)
        .margin_top(44)
        .margin_bottom(52)
        .margin_right(25)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, bottom..top)
        .map_err(plot_error)?;
    legend
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(5)
        .y_label_formatter(&|v| tick(*v, top.abs().max(bottom.abs())))
        .y_desc(desc)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(plot_error)?;
    legend
        .draw_series((0..50).map(|k| {
            let a = k as f64 / 50.0;
            Rectangle::new(
                [
                    (0.0, bottom + a * (top - bottom)),
                    (1.0, bottom + (a + 0.02) * (top - bottom)),
                ],
                paint(a).filled(),
            )
        }))
        .map_err(plot_error)?;
    Ok(())
}

/// A tick label for `v` on an axis whose largest magnitude is `big`: plain
/// decimals for ordinary magnitudes, else a mantissa and an exponent.
fn tick(v: f64, big: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&big) {
        format!("{v:.2}")
    } else {
        format!("{v:.1e}")
    }
}
