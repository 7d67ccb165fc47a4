//! Numbers as text that reads back to the same `f64`.
//!
//! The shortest digits come from `zmij` (Schubfach, several times faster
//! than `std::fmt`, which the trajectory writers spent most of their time
//! in); they are laid out here exactly as `std`'s `{}` and `{:e}` lay them
//! out, so the files are byte for byte what they were. Where two shortest
//! forms are equally close (the number is exactly halfway, as
//! 3676116640988.78125 between …7812 and …7813) `zmij` takes the even
//! digit and `std` the larger magnitude: those numbers go through `std`.

use std::io::{self, Write};

/// Longest text [`format`] writes: a sign, 17 digits, a point, up to 5
/// leading zeros (`0.00001…`) or 15 trailing ones, `e-308`.
pub const MAX_LEN: usize = 40;

/// Write `x` in its shortest form that parses back to exactly `x`: plain
/// decimals for magnitudes in [1e-5, 1e16), `1.25e-7` outside them, `0` for
/// zero (either sign), and `NaN`, `inf`, `-inf` for the non-finite (which
/// Python's `float` and C's `strtod` read). Writes nothing else and
/// allocates nothing.
#[inline]
pub fn num(w: &mut impl Write, x: f64) -> io::Result<()> {
    let mut b = [0u8; MAX_LEN];
    let n = format(&mut b, x);
    w.write_all(&b[..n])
}

/// [`num`] into `out`; returns the length written.
pub fn format(out: &mut [u8; MAX_LEN], x: f64) -> usize {
    let put = |out: &mut [u8; MAX_LEN], s: &[u8]| {
        out[..s.len()].copy_from_slice(s);
        s.len()
    };
    if x == 0.0 {
        return put(out, b"0");
    }
    if x.is_nan() {
        return put(out, b"NaN");
    }
    if x.is_infinite() {
        return put(out, if x > 0.0 { b"inf" } else { b"-inf" });
    }
    let mut zb = zmij::Buffer::new();
    let (digits, n, exp) = shortest(zb.format_finite(x).as_bytes());
    let digits = &digits[..n];
    if halfway(x, digits, exp) {
        return with_std(out, x);
    }
    let mut k = 0;
    let mut push = |c: u8| {
        out[k] = c;
        k += 1;
    };
    if x < 0.0 {
        push(b'-');
    }
    let a = x.abs();
    if (1e-5..1e16).contains(&a) {
        // As `{}`: no exponent, no trailing `.0`.
        if exp >= 0 {
            let whole = exp as usize + 1;
            for i in 0..whole.max(n) {
                if i == whole {
                    push(b'.');
                }
                push(digits.get(i).copied().unwrap_or(b'0'));
            }
        } else {
            push(b'0');
            push(b'.');
            for _ in 0..(-exp - 1) {
                push(b'0');
            }
            digits.iter().for_each(|&d| push(d));
        }
    } else {
        // As `{:e}`: `d.ddde-7`, `de16`, no `+`.
        push(digits[0]);
        if n > 1 {
            push(b'.');
            digits[1..].iter().for_each(|&d| push(d));
        }
        push(b'e');
        if exp < 0 {
            push(b'-');
        }
        let mut e = exp.unsigned_abs();
        let mut rev = [0u8; 3];
        let mut m = 0;
        loop {
            rev[m] = b'0' + (e % 10) as u8;
            m += 1;
            e /= 10;
            if e == 0 {
                break;
            }
        }
        rev[..m].iter().rev().for_each(|&d| push(d));
    }
    k
}

/// `std`'s text of `x` (in `out`, as [`format`]).
#[cold]
fn with_std(out: &mut [u8; MAX_LEN], x: f64) -> usize {
    let mut w = &mut out[..];
    let room = w.len();
    let _ = if (1e-5..1e16).contains(&x.abs()) {
        write!(w, "{x}")
    } else {
        write!(w, "{x:e}")
    };
    room - w.len()
}

/// Whether `x` (finite, nonzero) lies exactly halfway between the decimal
/// `digits` × 10^k (k = `exp` − count + 1) and its neighbour in the last
/// digit: `2|x| = (2D + 1) · 10^k` with D the digits as a whole number.
/// With 2|x| = m′ · 2^s (m′ odd) and 10^k = 5^k · 2^k, as 2D + 1 is odd
/// the powers of two must cancel, s = k, and then m′ · 5^−k = 2D + 1 for
/// k < 0, m′ = (2D + 1) · 5^k for k ≥ 0.
fn halfway(x: f64, digits: &[u8], exp: i32) -> bool {
    let k = exp - (digits.len() as i32 - 1);
    // 2D + 1 < 2e17 < 5^26, and m′ < 2^53 < 5^23: a larger power of five
    // cannot divide either.
    if !(-25..=22).contains(&k) {
        return false;
    }
    let bits = x.to_bits();
    let frac = bits & ((1 << 52) - 1);
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let (m, q) = match biased {
        0 => (frac, -1074),
        _ => (frac | (1 << 52), biased - 1075),
    };
    let t = m.trailing_zeros() as i32;
    let odd = u128::from(m >> t);
    let s = q + t + 1;
    let d = digits
        .iter()
        .fold(0u128, |a, &c| a * 10 + u128::from(c - b'0'));
    let five = 5u128.pow(k.unsigned_abs());
    if k < 0 {
        s == k && odd * five == 2 * d + 1
    } else {
        s == k && odd == (2 * d + 1) * five
    }
}

/// The significant digits of a number as `zmij` writes it (`-0.00123`,
/// `12340000000.0`, `1.5e+300`): at most 17 digits without leading or
/// trailing zeros, their count, and the decimal exponent of the first
/// (`1.23e-3` → `123`, 3, −3).
fn shortest(s: &[u8]) -> ([u8; 17], usize, i32) {
    let mut digits = [0u8; 17];
    let mut n = 0;
    // Position of the point after the first significant digit, counted
    // in digits from the start of the integer part.
    let mut point: i32 = 0;
    let mut seen_point = false;
    let mut lead: i32 = 0;
    let mut i = 0;
    while i < s.len() {
        let c = s[i];
        match c {
            b'-' => {}
            b'.' => seen_point = true,
            b'0'..=b'9' => {
                if n == 0 && c == b'0' {
                    if seen_point {
                        lead += 1;
                    }
                } else if n < digits.len() {
                    digits[n] = c;
                    n += 1;
                }
                if !seen_point && n > 0 {
                    point += 1;
                }
            }
            _ => break,
        }
        i += 1;
    }
    let mut exp = if n == 0 { 0 } else { point - 1 - lead };
    if point == 0 {
        exp = -lead - 1;
    }
    if i < s.len() {
        // `e`, then an optional sign and the exponent's digits.
        let mut e: i32 = 0;
        let mut neg = false;
        for &c in &s[i + 1..] {
            match c {
                b'-' => neg = true,
                b'0'..=b'9' => e = e * 10 + i32::from(c - b'0'),
                _ => {}
            }
        }
        exp += if neg { -e } else { e };
    }
    while n > 1 && digits[n - 1] == b'0' {
        n -= 1;
    }
    (digits, n, exp)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(x: f64) -> String {
        let mut v = Vec::new();
        num(&mut v, x).unwrap();
        String::from_utf8(v).unwrap()
    }

    /// What `num` wrote before it used `zmij`: `std`'s own layout.
    fn std_text(x: f64) -> String {
        let a = x.abs();
        if x == 0.0 {
            "0".into()
        } else if (1e-5..1e16).contains(&a) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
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
        assert_eq!(text(f64::INFINITY), "inf");
    }

    #[test]
    fn the_text_is_std_s_byte_for_byte() {
        let mut edges = vec![
            1.0,
            -1.0,
            10.0,
            100.0,
            0.1,
            123456.0,
            1e15,
            1e16,
            1e17,
            9_999_999_999_999_998.0,
            1e-5,
            9.999_999_999_999_999e-6,
            1e-4,
            0.000_123,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            1e100,
            1.5e300,
            2.5e-7,
            1e-7,
            0.3,
            2.0 / 3.0,
            // Halfway between two shortest forms.
            3_676_116_640_988.781_25,
            233_115_890_514_796.125,
            1_658_206_780_088_562.25,
            // A halfway point of whole numbers: 2^54 + 2 = 18014398509481986,
            // 17 digits ending in 6 (not halfway) and 2^55 + 4.
            18_014_398_509_481_986.0,
            36_028_797_018_963_972.0,
            6.022_140_857e16,
            -1_010_791_494_722.406_25,
            0.5,
            2.5,
            1.125e-3,
            std::f64::consts::PI * 1e20,
        ];
        for e in edges.clone() {
            edges.push(f64::from_bits(e.to_bits() + 1));
            edges.push(f64::from_bits(e.to_bits() - 1));
        }
        for x in edges {
            assert_eq!(text(x), std_text(x), "{x:?}");
        }
        // Every exponent and many mantissas: a fixed sequence of bit patterns.
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..400_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let x = f64::from_bits(s);
            if x.is_finite() {
                assert_eq!(text(x), std_text(x), "{x:?}");
            }
            // Numbers of a simulation: short decimals and their neighbours.
            let y = (s % 2_000_001) as f64 / 1000.0 - 1000.0;
            assert_eq!(text(y), std_text(y), "{y:?}");
            // Masses in amu, momenta, positions in Å: large magnitudes.
            for z in [y * 1e-9, y * 1e12, y * 1e13 + 0.25, y * 6.02e13, y * 1e20] {
                assert_eq!(text(z), std_text(z), "{z:?}");
            }
        }
    }
}
