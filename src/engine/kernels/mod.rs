//! Interaction kernels: pure functions from a configuration to an energy and
//! the forces on the particles involved. Each states its formula; each is
//! checked against a finite difference of its energy in its own tests.

pub mod angle;
pub mod bond;
pub mod lj;
pub mod smoothing;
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
