//! VTK XML unstructured grids (`.vtu`) for ParaView (and meshio, VTK):
//! one file per frame, the particles as points with a vertex cell each, and
//! a `.pvd` collection that lists the frames with their times. SI units.
//!
//! Point data of every frame: `id` (Int64, index + 1, as the LAMMPS dump),
//! `type` (Int32, the type's index + 1 in the scene's order; the names are
//! in a comment at the top of each file), `mass` (kg), `radius` (m),
//! `velocity` (m/s, 3 components), `force` (N, 3), `image` (Int32, 3: the
//! periodic image flags, [`super::images`]), then each declared property
//! in SI under its name (`dmp_NAME` where that is one of these). Points are
//! the positions in m (inside the box on a periodic axis; z = 0 in 2-D).
//! Arrays are written inline as base64 binary (little-endian, a UInt64
//! byte count before each), so every value reads back exactly.

use std::io::Write;

use crate::model::Model;

use super::frame::Frame;
use super::text::num;
use super::xyz::column_name;

/// Base64 encoding into a byte buffer, three bytes at a time.
struct Base64<'a> {
    out: &'a mut Vec<u8>,
    carry: [u8; 3],
    len: usize,
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

impl<'a> Base64<'a> {
    fn new(out: &'a mut Vec<u8>) -> Self {
        Base64 {
            out,
            carry: [0; 3],
            len: 0,
        }
    }

    fn push(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.carry[self.len] = b;
            self.len += 1;
            if self.len == 3 {
                self.emit(3);
            }
        }
    }

    fn emit(&mut self, n: usize) {
        let [a, b, c] = self.carry;
        let v = (u32::from(a) << 16) | (u32::from(b) << 8) | u32::from(c);
        for k in 0..4 {
            if k <= n {
                self.out.push(ALPHABET[((v >> (18 - 6 * k)) & 63) as usize]);
            } else {
                self.out.push(b'=');
            }
        }
        self.carry = [0; 3];
        self.len = 0;
    }

    fn finish(mut self) {
        if self.len > 0 {
            let n = self.len;
            self.emit(n);
        }
    }
}

/// One binary data array: `<DataArray …>` + base64 of (byte count, values)
/// + `</DataArray>`.
#[allow(clippy::too_many_arguments)]
fn array<T: Copy>(
    buf: &mut Vec<u8>,
    ty: &str,
    name: &str,
    components: usize,
    count: usize,
    value: impl Fn(usize) -> T,
    bytes: impl Fn(T) -> [u8; 8],
    width: usize,
) {
    let _ = write!(buf, "        <DataArray type=\"{ty}\" Name=\"{name}\"");
    if components > 1 {
        let _ = write!(buf, " NumberOfComponents=\"{components}\"");
    }
    buf.extend_from_slice(b" format=\"binary\">");
    let mut b64 = Base64::new(buf);
    b64.push(&((count * width) as u64).to_le_bytes());
    for i in 0..count {
        b64.push(&bytes(value(i))[..width]);
    }
    b64.finish();
    buf.extend_from_slice(b"</DataArray>\n");
}

fn f64s(buf: &mut Vec<u8>, name: &str, components: usize, count: usize, v: impl Fn(usize) -> f64) {
    array(
        buf,
        "Float64",
        name,
        components,
        count,
        v,
        f64::to_le_bytes,
        8,
    );
}

fn i32s(buf: &mut Vec<u8>, name: &str, components: usize, count: usize, v: impl Fn(usize) -> i32) {
    array(
        buf,
        "Int32",
        name,
        components,
        count,
        v,
        |x| {
            let mut b = [0; 8];
            b[..4].copy_from_slice(&x.to_le_bytes());
            b
        },
        4,
    );
}

fn i64s(buf: &mut Vec<u8>, name: &str, count: usize, v: impl Fn(usize) -> i64) {
    array(buf, "Int64", name, 1, count, v, i64::to_le_bytes, 8);
}

/// The VTU writer of one run.
#[derive(Debug, Clone)]
pub struct Vtu {
    /// `<!-- … -->` with the scene and the type names.
    comment: String,
    /// Property array names.
    properties: Vec<String>,
}

impl Vtu {
    /// The writer for runs of `model`.
    pub fn new(model: &Model) -> Vtu {
        let types: Vec<String> = model
            .types
            .iter()
            .enumerate()
            .map(|(i, t)| format!("{} {}", i + 1, t.name))
            .collect();
        let reserved = ["id", "type", "mass", "radius", "velocity", "force", "image"];
        Vtu {
            comment: format!(
                "<!-- dmp scene {}: SI units (m, s, kg, m/s, N); types: {} -->\n",
                model.scene.name,
                types.join(", ")
            ),
            properties: model
                .particles
                .properties
                .iter()
                .map(|c| column_name(&c.name, &reserved))
                .collect(),
        }
    }

    /// `frame` as a whole `.vtu` file in `buf` (cleared first; its
    /// capacity is reused, so a frame the size of the last allocates
    /// nothing).
    pub fn frame(&self, buf: &mut Vec<u8>, frame: &Frame) {
        let (state, step, time) = (frame, frame.step, frame.time);
        buf.clear();
        let n = state.len();
        buf.extend_from_slice(b"<?xml version=\"1.0\"?>\n");
        buf.extend_from_slice(self.comment.as_bytes());
        let _ = write!(buf, "<!-- step {step}, time ");
        let _ = num(buf, time);
        buf.extend_from_slice(b" s -->\n");
        buf.extend_from_slice(
            b"<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n",
        );
        let _ = writeln!(
            buf,
            "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n      <PointData Scalars=\"type\" Vectors=\"velocity\">"
        );
        i64s(buf, "id", n, |i| i as i64 + 1);
        i32s(buf, "type", 1, n, |i| state.kind[i] as i32 + 1);
        f64s(buf, "mass", 1, n, |i| state.mass[i]);
        f64s(buf, "radius", 1, n, |i| state.radius[i]);
        f64s(buf, "velocity", 3, 3 * n, |j| state.vel[j / 3][j % 3]);
        f64s(buf, "force", 3, 3 * n, |j| state.force[j / 3][j % 3]);
        let flags = &frame.image;
        i32s(buf, "image", 3, 3 * n, |j| {
            flags.get(j / 3).map_or(0, |f| f[j % 3])
        });
        for (c, name) in state.props.iter().zip(&self.properties) {
            f64s(buf, name, 1, n, |i| c.get(i).copied().unwrap_or(f64::NAN));
        }
        buf.extend_from_slice(b"      </PointData>\n      <Points>\n");
        f64s(buf, "position", 3, 3 * n, |j| state.pos[j / 3][j % 3]);
        buf.extend_from_slice(b"      </Points>\n      <Cells>\n");
        i64s(buf, "connectivity", n, |i| i as i64);
        i64s(buf, "offsets", n, |i| i as i64 + 1);
        array(
            buf,
            "UInt8",
            "types",
            1,
            n,
            |_| 1u8,
            |x| [x, 0, 0, 0, 0, 0, 0, 0],
            1,
        );
        buf.extend_from_slice(b"      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    }
}

/// The `.pvd` collection of the frames written, `(time s, file name)`
/// each, the names relative to the collection's folder.
pub fn collection(frames: &[(f64, String)]) -> Vec<u8> {
    let mut buf = Vec::new();
    buf.extend_from_slice(
        b"<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in frames {
        buf.extend_from_slice(b"    <DataSet timestep=\"");
        let _ = num(&mut buf, *t);
        let _ = writeln!(buf, "\" part=\"0\" file=\"{file}\"/>");
    }
    buf.extend_from_slice(b"  </Collection>\n</VTKFile>\n");
    buf
}

#[cfg(test)]
mod tests {
    use super::*;

    fn encode(bytes: &[u8]) -> String {
        let mut out = Vec::new();
        let mut b = Base64::new(&mut out);
        b.push(bytes);
        b.finish();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn base64_is_the_standard_alphabet_with_padding() {
        assert_eq!(encode(b""), "");
        assert_eq!(encode(b"f"), "Zg==");
        assert_eq!(encode(b"fo"), "Zm8=");
        assert_eq!(encode(b"foo"), "Zm9v");
        assert_eq!(encode(b"foobar"), "Zm9vYmFy");
        assert_eq!(encode(&[0xff, 0xfe, 0x00, 0x01]), "//4AAQ==");
    }
}
