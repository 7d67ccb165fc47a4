//! Signals as NumPy `.npy` arrays (format 1.0): one row per frame, the time
//! (s) then one column per channel, SI, as the CSV; little-endian float64,
//! C order, shape (frames, 1 + channels). `numpy.load` reads it.

use std::io::{self, Write};

use crate::engine::Signal;

/// The `.npy` header of a C-order float64 array of `rows` × `cols`.
fn header(rows: usize, cols: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    // Magic (6) + version (2) + length (2) + dict + padding + '\n', a multiple of 64.
    let unpadded = 10 + dict.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    let len = dict.len() + pad + 1;
    let mut h = Vec::with_capacity(10 + len);
    h.extend_from_slice(b"\x93NUMPY\x01\x00");
    h.extend_from_slice(&(len as u16).to_le_bytes());
    h.extend_from_slice(dict.as_bytes());
    h.extend(std::iter::repeat_n(b' ', pad));
    h.push(b'\n');
    h
}

/// Write a signal as `.npy`.
pub fn write_signal(w: &mut impl Write, s: &Signal) -> io::Result<()> {
    let n = s.channels.len();
    w.write_all(&header(s.frames(), 1 + n))?;
    for (f, t) in s.times.iter().enumerate() {
        w.write_all(&t.to_le_bytes())?;
        for v in &s.values[f * n..(f + 1) * n] {
            w.write_all(&v.to_le_bytes())?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_header_is_padded_to_64_bytes_and_the_data_follows() {
        let s = Signal {
            name: "s".into(),
            channels: vec!["a".into(), "b".into()],
            times: vec![0.0, 1e-3],
            values: vec![1.0, 2.0, 3.0, 4.5],
        };
        let mut v = Vec::new();
        write_signal(&mut v, &s).unwrap();
        let len = u16::from_le_bytes([v[8], v[9]]) as usize;
        assert_eq!((10 + len) % 64, 0);
        let h = std::str::from_utf8(&v[10..10 + len]).unwrap();
        assert!(h.contains("'shape': (2, 3)") && h.ends_with('\n'), "{h}");
        let data: Vec<f64> = v[10 + len..]
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(data, [0.0, 1.0, 2.0, 1e-3, 3.0, 4.5]);
    }
}
