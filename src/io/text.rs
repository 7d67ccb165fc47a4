//! Numbers as text that reads back to the same `f64`.

use std::io::{self, Write};

/// Write `x` in its shortest form that parses back to exactly `x`: plain
/// decimals for magnitudes in [1e-5, 1e16), `1.25e-7` outside them, `0` for
/// zero (either sign), and `NaN`, `inf`, `-inf` for the non-finite (which
/// Python's `float` and C's `strtod` read). Writes nothing else and
/// allocates nothing.
#[inline]
pub fn num(w: &mut impl Write, x: f64) -> io::Result<()> {
    let a = x.abs();
    if x == 0.0 {
        w.write_all(b"0")
    } else if (1e-5..1e16).contains(&a) {
        write!(w, "{x}")
    } else {
        write!(w, "{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(x: f64) -> String {
        let mut v = Vec::new();
        num(&mut v, x).unwrap();
        String::from_utf8(v).unwrap()
    }

    #[test]
    fn every_number_reads_back_exactly() {
        let mut x = 1.234_567_890_123_456_7e-300_f64;
        while x < 1e300 {
            for y in [x, -x, x * (1.0 + f64::EPSILON), 1.0 / 3.0 * x] {
                let t = text(y);
                assert_eq!(t.parse::<f64>().unwrap(), y, "{t}");
            }
            x *= 7.3;
        }
        assert_eq!(text(0.0), "0");
        assert_eq!(text(-0.0), "0");
        assert_eq!(text(12.5), "12.5");
        assert_eq!(text(2.5e-7), "2.5e-7");
        assert_eq!(text(f64::NAN), "NaN");
        assert_eq!(text(f64::NEG_INFINITY), "-inf");
    }
}
