//! An RGB image in memory, drawn on by plotters and encoded as PNG.

/// An RGB image, 3 bytes per pixel, rows top to bottom.
pub struct Canvas {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// The pixels.
    pub rgb: Vec<u8>,
}

impl Canvas {
    /// A white image.
    pub fn new(width: u32, height: u32) -> Canvas {
        Canvas {
            width,
            height,
            rgb: vec![255; (width * height * 3) as usize],
        }
    }

    /// A plotters drawing area over the pixels.
    pub fn area(
        &mut self,
    ) -> plotters::drawing::DrawingArea<plotters::prelude::BitMapBackend<'_>, plotters::coord::Shift>
    {
        use plotters::prelude::*;
        super::font();
        BitMapBackend::with_buffer(&mut self.rgb, (self.width, self.height)).into_drawing_area()
    }

    /// Encode as an 8-bit RGB PNG.
    pub fn png(&self) -> std::io::Result<Vec<u8>> {
        encode(&self.rgb, self.width, self.height, png::ColorType::Rgb)
    }
}

/// Encode pixels as PNG.
pub fn encode(
    pixels: &[u8],
    width: u32,
    height: u32,
    color: png::ColorType,
) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(color);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().map_err(std::io::Error::other)?;
        w.write_image_data(pixels).map_err(std::io::Error::other)?;
    }
    Ok(out)
}
