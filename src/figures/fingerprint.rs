//! A fingerprint as a greyscale image (paper Fig. 9): one column per
//! channel (the sorter's 11 roots), one row per frame (15), black for no
//! force and white for the largest force of the figures compared.

/// Pixels per cell of the image.
const CELL: u32 = 24;

/// `values` frame-major (`channels` per frame); `scale` is the magnitude
/// drawn white (shared by the figures to compare, so they are comparable).
pub fn draw(values: &[f64], channels: usize, scale: f64) -> std::io::Result<Vec<u8>> {
    let frames = values.len() / channels.max(1);
    let (w, h) = (channels as u32 * CELL, frames as u32 * CELL);
    let mut grey = vec![0u8; (w * h) as usize];
    for f in 0..frames {
        for c in 0..channels {
            let v = values[f * channels + c].abs() / scale.max(f64::MIN_POSITIVE);
            let g = (255.0 * v.clamp(0.0, 1.0)).round() as u8;
            for y in f as u32 * CELL..(f as u32 + 1) * CELL {
                let row = (y * w) as usize;
                let x0 = c * CELL as usize;
                grey[row + x0..row + x0 + CELL as usize].fill(g);
            }
        }
    }
    super::canvas::encode(&grey, w, h, png::ColorType::Grayscale)
}
