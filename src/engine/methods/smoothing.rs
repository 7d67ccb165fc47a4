//! SPH smoothing kernels W(r, h) with support 2h, normalised so that
//! ∫ W dV = 1 in 2-D and in 3-D.

use crate::potentials::methods::SmoothingKernel;

/// A smoothing kernel for one smoothing length and dimension, with its
/// normalisation folded in.
#[derive(Debug, Clone, Copy)]
pub struct Smoothing {
    kind: SmoothingKernel,
    /// 1 / h, 1/m.
    inv_h: f64,
    /// Normalisation σ / h^D, 1/m^D.
    norm: f64,
}

impl Smoothing {
    /// The kernel of `kind` for smoothing length `h` (m) in `dim` dimensions (2 or 3).
    pub fn new(kind: SmoothingKernel, h: f64, dim: usize) -> Smoothing {
        use std::f64::consts::PI;
        let sigma = match (kind, dim) {
            (SmoothingKernel::Wendland, 2) => 7.0 / (4.0 * PI),
            (SmoothingKernel::Wendland, _) => 21.0 / (16.0 * PI),
            (SmoothingKernel::Cubic, 2) => 10.0 / (7.0 * PI),
            (SmoothingKernel::Cubic, _) => 1.0 / PI,
        };
        Smoothing {
            kind,
            inv_h: 1.0 / h,
            norm: sigma / h.powi(dim as i32),
        }
    }

    /// W(r), 1/m^D.
    #[inline]
    pub fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        self.norm
            * match self.kind {
                SmoothingKernel::Wendland => {
                    if q >= 2.0 {
                        0.0
                    } else {
                        let a = 1.0 - 0.5 * q;
                        let a2 = a * a;
                        a2 * a2 * (2.0 * q + 1.0)
                    }
                }
                SmoothingKernel::Cubic => {
                    if q >= 2.0 {
                        0.0
                    } else if q >= 1.0 {
                        let a = 2.0 - q;
                        0.25 * a * a * a
                    } else {
                        1.0 - 1.5 * q * q + 0.75 * q * q * q
                    }
                }
            }
    }

    /// (dW/dr) / r, 1/m^(D+2): multiplied by the separation vector x_i − x_j
    /// it gives ∇_i W. Finite at r = 0.
    #[inline]
    pub fn grad_over_r(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        let h2 = self.inv_h * self.inv_h;
        self.norm
            * h2
            * match self.kind {
                // d/dq [(1 − q/2)⁴ (2q + 1)] = −5 q (1 − q/2)³
                SmoothingKernel::Wendland => {
                    if q >= 2.0 {
                        0.0
                    } else {
                        let a = 1.0 - 0.5 * q;
                        -5.0 * a * a * a
                    }
                }
                SmoothingKernel::Cubic => {
                    if q >= 2.0 {
                        0.0
                    } else if q >= 1.0 {
                        let a = 2.0 - q;
                        -0.75 * a * a / q.max(f64::MIN_POSITIVE)
                    } else {
                        -3.0 + 2.25 * q
                    }
                }
            }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ W dV by the midpoint rule on shells.
    fn integral(s: &Smoothing, h: f64, dim: usize) -> f64 {
        let n = 20_000;
        let dr = 2.0 * h / n as f64;
        (0..n)
            .map(|k| {
                let r = (k as f64 + 0.5) * dr;
                let shell = if dim == 2 {
                    2.0 * std::f64::consts::PI * r
                } else {
                    4.0 * std::f64::consts::PI * r * r
                };
                s.w(r) * shell * dr
            })
            .sum()
    }

    #[test]
    fn kernels_are_normalised() {
        for kind in [SmoothingKernel::Wendland, SmoothingKernel::Cubic] {
            for dim in [2, 3] {
                let h = 1.3e-3;
                let s = Smoothing::new(kind, h, dim);
                let i = integral(&s, h, dim);
                assert!((i - 1.0).abs() < 1e-6, "{kind:?} {dim}-D integrates to {i}");
                assert_eq!(s.w(2.0 * h), 0.0);
            }
        }
    }

    #[test]
    fn gradient_matches_finite_difference() {
        for kind in [SmoothingKernel::Wendland, SmoothingKernel::Cubic] {
            let h = 2e-3;
            let s = Smoothing::new(kind, h, 2);
            for k in 1..40 {
                let r = k as f64 * 0.05 * h;
                let e = 1e-9 * h;
                let fd = (s.w(r + e) - s.w(r - e)) / (2.0 * e);
                let an = s.grad_over_r(r) * r;
                let scale = s.grad_over_r(0.5 * h).abs() * h;
                assert!(
                    (fd - an).abs() < 1e-6 * scale,
                    "{kind:?} r/h {}: {fd} vs {an}",
                    r / h
                );
            }
        }
    }
}
