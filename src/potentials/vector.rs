//! Small 3-vector arithmetic and the angle function the bonded potentials
//! share. Positions and forces are `[f64; 3]` (z is 0 in 2-D scenes), so the
//! engine's structure-of-arrays columns are plain slices of them.

/// A 3-vector (z is 0 in 2-D scenes).
pub type V3 = [f64; 3];

/// a − b.
#[inline]
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// a · b.
#[inline]
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a s.
#[inline]
pub fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// a × b.
#[inline]
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// |a|.
#[inline]
pub fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// atan2(y, x) for y ≥ 0, i.e. the angle of (x, y) in [0, π], rad.
///
/// The algorithm of fdlibm (Sun Microsystems 1993, as in FreeBSD's msun):
/// within one unit in the last place of the exact value, and exactly
/// `std::f64::atan2` at the axes (0 for (x > 0, 0), fl(π) for (x < 0, 0)).
/// glibc's atan2, which rounds correctly, costs several times as much, and
/// angle springs evaluate one per joint per step.
// Always inlined: in the angle sweep of the force loop the call was kept
// out of line, and the sweep ran 20 % slower (perf on the sorter).
#[inline(always)]
pub fn atan2_upper(y: f64, x: f64) -> f64 {
    /// π − fl(π), 1.2246467991473532e-16.
    const PI_LO: f64 = f64::from_bits(0x3CA1_A626_3314_5C07);
    debug_assert!(!(y < 0.0), "atan2_upper takes y >= 0, got {y}");
    if x > 0.0 {
        atan_nonneg(y / x)
    } else if x < 0.0 {
        std::f64::consts::PI - (atan_nonneg(y / -x) - PI_LO)
    } else if x == 0.0 && y > 0.0 {
        std::f64::consts::FRAC_PI_2
    } else if x == 0.0 && y == 0.0 {
        // atan2(±0, +0) = 0, atan2(±0, −0) = π, as std has it.
        if x.is_sign_negative() {
            std::f64::consts::PI
        } else {
            0.0
        }
    } else {
        // A NaN.
        x + y
    }
}

/// atan(x) for x ≥ 0 (NaN gives NaN): fdlibm's reduction to |t| ≤ 7/16
/// around atan(0), atan(1/2), atan(1), atan(3/2) or atan(∞), and its odd
/// polynomial of degree 23 on the reduced argument.
#[inline(always)]
fn atan_nonneg(x: f64) -> f64 {
    // fdlibm's tables, bit for bit: atan(1/2), atan(1), atan(3/2), atan(∞)
    // in two parts (hi + lo), and the coefficients of the polynomial.
    const HI: [f64; 4] = [
        f64::from_bits(0x3FDD_AC67_0561_BB4F), // 4.63647609000806093515e-01
        f64::from_bits(0x3FE9_21FB_5444_2D18), // 7.85398163397448278999e-01
        f64::from_bits(0x3FEF_730B_D281_F69B), // 9.82793723247329054082e-01
        f64::from_bits(0x3FF9_21FB_5444_2D18), // 1.57079632679489655800e+00
    ];
    const LO: [f64; 4] = [
        f64::from_bits(0x3C7A_2B7F_222F_65E2), // 2.26987774529616870924e-17
        f64::from_bits(0x3C81_A626_3314_5C07), // 3.06161699786838301793e-17
        f64::from_bits(0x3C70_0788_7AF0_CBBD), // 1.39033110312309984516e-17
        f64::from_bits(0x3C91_A626_3314_5C07), // 6.12323399573676603587e-17
    ];
    const A: [f64; 11] = [
        f64::from_bits(0x3FD5_5555_5555_550D), // 3.33333333333329318027e-01
        f64::from_bits(0xBFC9_9999_9998_EBC4), // -1.99999999998764832476e-01
        f64::from_bits(0x3FC2_4924_9200_83FF), // 1.42857142725034663711e-01
        f64::from_bits(0xBFBC_71C6_FE23_1671), // -1.11111104054623557880e-01
        f64::from_bits(0x3FB7_45CD_C54C_206E), // 9.09088713343650656196e-02
        f64::from_bits(0xBFB3_B0F2_AF74_9A6D), // -7.69187620504482999495e-02
        f64::from_bits(0x3FB1_0D66_A0D0_3D51), // 6.66107313738753120669e-02
        f64::from_bits(0xBFAD_DE2D_52DE_FD9A), // -5.83357013379057348645e-02
        f64::from_bits(0x3FA9_7B4B_2476_0DEB), // 4.97687799461593236017e-02
        f64::from_bits(0xBFA2_B444_2C6A_6C2F), // -3.65315727442169155270e-02
        f64::from_bits(0x3F90_AD3A_E322_DA11), // 1.62858201153657823623e-02
    ];
    let (id, t) = if x < 0.4375 {
        if x < 7.450_580_596_923_828e-9 {
            // Below 2⁻²⁷ atan(x) rounds to x.
            return x;
        }
        (None, x)
    } else if x < 0.6875 {
        (Some(0), (2.0 * x - 1.0) / (2.0 + x))
    } else if x < 1.1875 {
        (Some(1), (x - 1.0) / (x + 1.0))
    } else if x < 2.4375 {
        (Some(2), (x - 1.5) / (1.0 + 1.5 * x))
    } else {
        (Some(3), -1.0 / x)
    };
    let z = t * t;
    let w = z * z;
    let s1 = z * (A[0] + w * (A[2] + w * (A[4] + w * (A[6] + w * (A[8] + w * A[10])))));
    let s2 = w * (A[1] + w * (A[3] + w * (A[5] + w * (A[7] + w * A[9]))));
    match id {
        None => t - t * (s1 + s2),
        Some(i) => HI[i] - ((t * (s1 + s2) - LO[i]) - t),
    }
}

/// sin x and cos x for x in [0, π] (a phase that a pair kernel takes from
/// r / r_c < 1), within one unit in the last place of `f64::sin_cos`'s.
///
/// The range is cut in three at π/4 and 3π/4, each part brought to
/// [−π/4, π/4] by one subtraction that is exact (Sterbenz) followed by
/// the low part of π/2 or π, and evaluated as the Taylor polynomials of
/// sin (to x¹⁹) and cos (to x¹⁸), whose first omitted terms are below
/// 1e-19 there. glibc's `sin`, which handles any argument, cost the soft
/// disk gas a quarter of its instructions; this is a few multiply-adds.
/// Outside [0, π] (or NaN) it falls back to `f64::sin_cos`.
#[inline(always)]
pub fn sin_cos_upper(x: f64) -> (f64, f64) {
    const PI_HI: f64 = std::f64::consts::PI;
    /// π − fl(π).
    const PI_LO: f64 = 1.2246467991473532e-16;
    const PIO2_HI: f64 = std::f64::consts::FRAC_PI_2;
    /// π/2 − fl(π/2).
    const PIO2_LO: f64 = 6.123233995736766e-17;
    const PIO4: f64 = std::f64::consts::FRAC_PI_4;
    if !(0.0..=PI_HI).contains(&x) {
        return x.sin_cos();
    }
    if x <= PIO4 {
        (sin_poly(x), cos_poly(x))
    } else if x <= 3.0 * PIO4 {
        // x = π/2 + y: sin x = cos y, cos x = −sin y.
        let y = (x - PIO2_HI) - PIO2_LO;
        (cos_poly(y), -sin_poly(y))
    } else {
        // x = π − y: sin x = sin y, cos x = −cos y.
        let y = (PI_HI - x) + PI_LO;
        (sin_poly(y), -cos_poly(y))
    }
}

/// sin x for x in [0, π], as [`sin_cos_upper`] gives it.
#[inline(always)]
pub fn sin_upper(x: f64) -> f64 {
    const PIO4: f64 = std::f64::consts::FRAC_PI_4;
    if x <= PIO4 && x >= 0.0 {
        sin_poly(x)
    } else {
        sin_cos_upper(x).0
    }
}

/// The Taylor polynomial of sin to x¹⁹, for |x| ≤ π/4.
#[inline(always)]
fn sin_poly(x: f64) -> f64 {
    let w = x * x;
    let p = -1.666_666_666_666_666_6e-1
        + w * (8.333_333_333_333_333e-3
            + w * (-1.984_126_984_126_984e-4
                + w * (2.755_731_922_398_589_3e-6
                    + w * (-2.505_210_838_544_172e-8
                        + w * (1.605_904_383_682_161_3e-10
                            + w * (-7.647_163_731_819_816e-13
                                + w * (2.811_457_254_345_520_6e-15
                                    + w * -8.220_635_246_624_33e-18)))))));
    x + x * w * p
}

/// The Taylor polynomial of cos to x¹⁸, for |x| ≤ π/4.
#[inline(always)]
fn cos_poly(x: f64) -> f64 {
    let w = x * x;
    let q = 4.166_666_666_666_666_4e-2
        + w * (-1.388_888_888_888_889e-3
            + w * (2.480_158_730_158_73e-5
                + w * (-2.755_731_922_398_589e-7
                    + w * (2.087_675_698_786_81e-9
                        + w * (-1.147_074_559_772_972_5e-11
                            + w * (4.779_477_332_387_385e-14
                                + w * -1.561_920_696_858_622_5e-16))))));
    // 1 − w/2 + w² q, the small part formed first.
    1.0 + (w * w * q - 0.5 * w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::potentials::fd::Lcg;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn sin_cos_upper_is_within_one_ulp_of_std_on_zero_to_pi() {
        let mut g = Lcg(5);
        let (mut ws, mut wc) = (0, 0);
        let pi = std::f64::consts::PI;
        let mut check = |x: f64| {
            let (s, c) = sin_cos_upper(x);
            let (es, ec) = x.sin_cos();
            ws = ws.max(ulps(s, es));
            wc = wc.max(ulps(c, ec));
            assert_eq!(sin_upper(x).to_bits(), s.to_bits(), "x = {x}");
        };
        for _ in 0..2_000_000 {
            check(g.next() * pi);
        }
        // The ends and the joins, and the phases of pairs near contact and
        // near the cutoff.
        for x in [
            0.0,
            1e-300,
            1e-9,
            pi / 4.0,
            3.0 * pi / 4.0,
            pi / 2.0,
            pi,
            pi - 1e-9,
        ] {
            for k in -3i64..=3 {
                let y = f64::from_bits((x.to_bits() as i64 + k).max(0) as u64);
                if y <= pi {
                    check(y);
                }
            }
        }
        assert!(ws <= 1 && wc <= 1, "sin {ws} ulps, cos {wc} ulps");
        assert_eq!(sin_cos_upper(4.0), 4f64.sin_cos());
        assert!(sin_cos_upper(f64::NAN).0.is_nan());
    }

    #[test]
    fn atan2_upper_is_within_one_ulp_of_std() {
        let mut g = Lcg(3);
        let mut worst = 0;
        for k in 0..1_000_000 {
            // Magnitudes over many decades, both signs of x, and the
            // nearly straight joints (y ≪ |x|) that angle springs meet most.
            let y = g.next() * 10f64.powi((g.next() * 24.0) as i32 - 12);
            let x = (g.next() - 0.5) * 10f64.powi((g.next() * 24.0) as i32 - 12);
            let y = if k % 4 == 0 { y * 1e-9 } else { y };
            worst = worst.max(ulps(atan2_upper(y, x), y.atan2(x)));
        }
        assert!(worst <= 1, "{worst} ulps");
        for x in [2.0, 1e-300, -1e-300, -3.0, 0.0, -0.0] {
            assert_eq!(
                atan2_upper(0.0, x).to_bits(),
                0f64.atan2(x).to_bits(),
                "x = {x}"
            );
        }
        assert_eq!(atan2_upper(1.0, 0.0), 1f64.atan2(0.0));
        assert!(atan2_upper(f64::NAN, 1.0).is_nan() && atan2_upper(1.0, f64::NAN).is_nan());
        assert!(atan2_upper(f64::NAN, 0.0).is_nan());
    }
}
