//! Finite-difference checks shared by the potentials' tests.
use super::vector::V3;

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
