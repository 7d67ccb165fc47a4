//! One frame of a scene's particles, seen from above (2-D scenes; a 3-D
//! scene is drawn projected on x–y): each particle a disc of its type's
//! radius, frozen types grey, the others in a colour per type, with a
//! legend of the types and a scale bar.

use plotters::prelude::*;

use super::{plot_error, Canvas};
use crate::model::Model;

/// Pixels per metre are chosen so the box is `WIDTH` pixels wide.
const WIDTH: u32 = 960;

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

/// The colour of each particle type.
fn colours(m: &Model) -> Vec<RGBColor> {
    let mut k = 0;
    m.types
        .iter()
        .map(|t| {
            if t.frozen {
                RGBColor(150, 150, 150)
            } else {
                k += 1;
                PALETTE[(k - 1) % PALETTE.len()]
            }
        })
        .collect()
}

/// Draw the particles at `pos` (m) with a caption.
pub fn draw(m: &Model, pos: &[[f64; 3]], caption: &str) -> std::io::Result<Canvas> {
    let ax = &m.scene.axes;
    let (x0, x1) = (ax[0].lo, ax[0].hi);
    let (y0, y1) = (ax[1].lo, ax[1].hi);
    let scale = f64::from(WIDTH) / (x1 - x0);
    let top = 32u32;
    // Below the box: the scale bar and the legend.
    let bottom = 40u32;
    let height = ((y1 - y0) * scale).ceil() as u32 + top + bottom;
    let mut c = Canvas::new(WIDTH, height);
    {
        let area = c.area();
        area.draw(&Text::new(caption.to_string(), (8, 6), ("sans-serif", 18)))
            .map_err(plot_error)?;
        let px = |p: &[f64; 3]| {
            (
                ((p[0] - x0) * scale).round() as i32,
                top as i32 + ((y1 - p[1]) * scale).round() as i32,
            )
        };
        let colour = colours(m);
        for (i, p) in pos.iter().enumerate() {
            let t = m.particles.kind[i] as usize;
            let r = (m.types[t].radius * scale).max(1.0).round() as i32;
            area.draw(&Circle::new(px(p), r, colour[t].filled()))
                .map_err(plot_error)?;
        }
        let y = (height - bottom / 2) as i32;
        // The scale bar: a round length near a fifth of the box's width.
        let (length, label) = round_length((x1 - x0) / 5.0);
        let w = (length * scale).round() as i32;
        let right = WIDTH as i32 - 12;
        area.draw(&PathElement::new(
            vec![(right - w, y), (right, y)],
            BLACK.stroke_width(3),
        ))
        .map_err(plot_error)?;
        area.draw(&Text::new(label, (right - w, y - 18), ("sans-serif", 14)))
            .map_err(plot_error)?;
        // The legend: each type present, in its colour.
        let mut x = 8;
        for (t, ty) in m.types.iter().enumerate() {
            if !m.particles.kind.iter().any(|&k| k as usize == t) {
                continue;
            }
            area.draw(&Circle::new((x + 6, y), 6, colour[t].filled()))
                .map_err(plot_error)?;
            area.draw(&Text::new(
                ty.name.clone(),
                (x + 16, y - 8),
                ("sans-serif", 14),
            ))
            .map_err(plot_error)?;
            x += 30 + 8 * ty.name.chars().count() as i32;
        }
        area.present().map_err(plot_error)?;
    }
    Ok(c)
}

/// A round length (1, 2 or 5 times a power of ten) at most `near` (m), and
/// its label in µm, mm or m.
fn round_length(near: f64) -> (f64, String) {
    let p = 10f64.powf(near.log10().floor());
    let m = [5.0, 2.0, 1.0]
        .into_iter()
        .find(|&m| m * p <= near)
        .unwrap_or(1.0);
    let l = m * p;
    let label = if l < 1e-3 {
        format!("{} µm", (l * 1e6).round())
    } else if l < 1.0 {
        format!("{} mm", (l * 1e3).round())
    } else {
        format!("{} m", l.round())
    };
    (l, label)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_scale_bar_is_a_round_length() {
        let (l, label) = super::round_length(93e-6);
        assert!((l - 50e-6).abs() < 1e-18 && label == "50 µm", "{l} {label}");
        assert_eq!(super::round_length(2.4e-3).1, "2 mm");
        assert_eq!(super::round_length(1.0e-5).1, "10 µm");
    }
}
