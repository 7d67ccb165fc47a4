//! Interaction kernels: pure functions from a configuration to an energy and
//! the forces on the particles involved. Each states its formula; each is
//! checked against a finite difference of its energy in its own tests.

pub mod angle;
pub mod bond;
pub mod lj;
pub mod soft;

/// A 3-vector (z is 0 in 2-D scenes).
pub type V3 = [f64; 3];

#[inline]
pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub(crate) fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline]
pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
pub(crate) fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// atan2(y, x) for y ≥ 0, i.e. the angle of (x, y) in [0, π], rad.
///
/// The algorithm of fdlibm (Sun Microsystems 1993, as in FreeBSD's msun):
/// within one unit in the last place of the exact value, and exactly
/// `std::f64::atan2` at the axes (0 for (x > 0, 0), fl(π) for (x < 0, 0)).
/// glibc's atan2, which rounds correctly, costs several times as much, and
/// angle springs evaluate one per joint per step.
#[inline]
pub(crate) fn atan2_upper(y: f64, x: f64) -> f64 {
    /// π − fl(π).
    const PI_LO: f64 = 1.224_646_799_147_353_2e-16;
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
#[inline]
fn atan_nonneg(x: f64) -> f64 {
    const HI: [f64; 4] = [
        4.636_476_090_008_060_935_15e-1,
        7.853_981_633_974_482_789_99e-1,
        9.827_937_232_473_290_540_82e-1,
        1.570_796_326_794_896_558_00,
    ];
    const LO: [f64; 4] = [
        2.269_877_745_296_168_709_24e-17,
        3.061_616_997_868_383_017_93e-17,
        1.390_331_103_123_099_845_16e-17,
        6.123_233_995_736_766_035_87e-17,
    ];
    const A: [f64; 11] = [
        3.333_333_333_333_293_180_27e-1,
        -1.999_999_999_987_648_324_76e-1,
        1.428_571_427_250_346_637_11e-1,
        -1.111_111_040_546_235_578_80e-1,
        9.090_887_133_436_506_561_96e-2,
        -7.691_876_205_044_829_994_95e-2,
        6.661_073_137_387_531_206_69e-2,
        -5.833_570_133_790_573_486_45e-2,
        4.976_877_994_615_932_360_17e-2,
        -3.653_157_274_421_691_552_70e-2,
        1.628_582_011_536_578_236_23e-2,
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

#[cfg(test)]
mod tests {
    use super::fd::Lcg;
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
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

#[cfg(test)]
pub(crate) mod fd {
    //! Finite-difference checks shared by the kernel tests.
    use super::V3;

    /// Central difference of `energy` with respect to coordinate `c` of
    /// particle `p`, with a step relative to the configuration's scale.
    pub fn gradient(energy: &dyn Fn(&[V3]) -> f64, x: &[V3], p: usize, c: usize, h: f64) -> f64 {
        let mut plus = x.to_vec();
        let mut minus = x.to_vec();
        plus[p][c] += h;
        minus[p][c] -= h;
        (energy(&plus) - energy(&minus)) / (2.0 * h)
    }

    /// Relative error between a force and −∇E, over all particles and
    /// coordinates, against the largest force component.
    pub fn max_rel_error(energy: &dyn Fn(&[V3]) -> f64, forces: &[V3], x: &[V3], h: f64) -> f64 {
        let scale = forces
            .iter()
            .flatten()
            .fold(0f64, |m, f| m.max(f.abs()))
            .max(1e-300);
        let mut worst = 0f64;
        for p in 0..x.len() {
            for c in 0..3 {
                let g = gradient(energy, x, p, c, h);
                worst = worst.max((forces[p][c] + g).abs() / scale);
            }
        }
        worst
    }

    /// A small deterministic generator for random configurations.
    pub struct Lcg(pub u64);

    impl Lcg {
        /// Uniform in [0, 1).
        pub fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }
}
