//! One frame of a scene's particles, seen from above (2-D scenes; a 3-D
//! scene is drawn projected on x–y): each particle a disc of its type's
//! radius, frozen types grey, the others in a colour per type.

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
    let height = ((y1 - y0) * scale).ceil() as u32 + top;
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
        area.present().map_err(plot_error)?;
    }
    Ok(c)
}
