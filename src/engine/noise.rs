//! Counter-based Gaussian noise: the number drawn for (stream, step,
//! particle, component) is a pure function of those four, so thermal noise
//! is the same whatever the thread count and whatever else the run draws.

/// SplitMix64's finaliser: a bijective mix of 64 bits (also how seeds of
/// other streams, such as a policy's draws, are derived).
#[inline]
pub fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Uniform in (0, 1], from 53 bits.
#[inline]
fn unit(z: u64) -> f64 {
    ((z >> 11) as f64 + 1.0) / (1u64 << 53) as f64
}

/// A stream of standard normal numbers addressed by counters.
#[derive(Debug, Clone, Copy)]
pub struct Noise {
    key: u64,
}

impl Noise {
    /// The stream of a run (seed, run index) and of one interaction in it.
    pub fn new(seed: u64, run: u64, interaction: u32) -> Noise {
        let key = mix(mix(mix(seed ^ 0x6a09_e667_f3bc_c909) ^ run) ^ interaction as u64);
        Noise { key }
    }

    /// A standard normal number for counters (a, b, c), by Box–Muller on
    /// two independent uniforms.
    #[inline]
    pub fn normal(&self, a: u64, b: u64, c: u64) -> f64 {
        let base = mix(mix(mix(self.key ^ a) ^ b.wrapping_mul(0x9e37_79b9_7f4a_7c15)) ^ c);
        let u1 = unit(mix(base));
        let u2 = unit(mix(base ^ 0xd1b5_4a32_d192_ed03));
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_are_standard_normal() {
        let n = Noise::new(7, 3, 1);
        let count = 400_000u64;
        let (mut s1, mut s2, mut s4) = (0.0, 0.0, 0.0);
        for k in 0..count {
            let x = n.normal(k / 1000, k % 1000, k % 3);
            s1 += x;
            s2 += x * x;
            s4 += x * x * x * x;
        }
        let c = count as f64;
        let (mean, var, kurt) = (s1 / c, s2 / c, s4 / c);
        // Standard errors: 1/√n for the mean, √(2/n) for the variance.
        assert!(mean.abs() < 5.0 / c.sqrt(), "mean {mean}");
        assert!((var - 1.0).abs() < 5.0 * (2.0 / c).sqrt(), "variance {var}");
        assert!((kurt - 3.0).abs() < 0.05, "fourth moment {kurt}");
    }

    #[test]
    fn neighbouring_counters_are_uncorrelated() {
        let n = Noise::new(1, 0, 0);
        let count = 200_000u64;
        let mut s = 0.0;
        for k in 0..count {
            s += n.normal(5, k, 0) * n.normal(5, k + 1, 0) + n.normal(5, k, 0) * n.normal(6, k, 0);
        }
        let r = s / (2.0 * count as f64);
        assert!(r.abs() < 5.0 / (count as f64).sqrt(), "correlation {r}");
    }
}
