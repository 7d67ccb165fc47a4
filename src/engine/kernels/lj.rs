//! Lennard-Jones, truncated and shifted so the energy is zero at the cutoff:
//! E(r) = 4ε((σ/r)¹² − (σ/r)⁶) − E_lj(r_c) for r < r_c.

/// Energy (J) and the factor `f` (N/m) such that the force on particle i is
/// `f * (x_i − x_j)`. `shift` is the unshifted energy at the cutoff.
#[inline]
pub fn lj(epsilon: f64, sigma: f64, rc: f64, shift: f64, r2: f64) -> (f64, f64) {
    if r2 >= rc * rc {
        return (0.0, 0.0);
    }
    let s2 = sigma * sigma / r2;
    let s6 = s2 * s2 * s2;
    let e = 4.0 * epsilon * (s6 * s6 - s6) - shift;
    let f = 24.0 * epsilon * (2.0 * s6 * s6 - s6) / r2;
    (e, f)
}

/// The unshifted energy at the cutoff.
pub fn shift(epsilon: f64, sigma: f64, rc: f64) -> f64 {
    let s6 = (sigma / rc).powi(6);
    4.0 * epsilon * (s6 * s6 - s6)
}

#[cfg(test)]
mod tests {
    use super::super::fd::{max_rel_error, Lcg};
    use super::super::{scale, sub, V3};
    use super::*;

    #[test]
    fn force_is_minus_the_gradient() {
        let (eps, sigma) = (1e-20, 1e-6);
        let rc = 2.5 * sigma;
        let sh = shift(eps, sigma, rc);
        let energy = |x: &[V3]| {
            let d = sub(x[0], x[1]);
            lj(eps, sigma, rc, sh, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).0
        };
        let mut g = Lcg(7);
        for _ in 0..200 {
            let x: Vec<V3> = vec![
                [0.0; 3],
                [
                    0.85e-6 + g.next() * 1.6e-6,
                    g.next() * 1e-7,
                    g.next() * 1e-7,
                ],
            ];
            let d = sub(x[0], x[1]);
            let (_, f) = lj(eps, sigma, rc, sh, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            let err = max_rel_error(&energy, &[scale(d, f), scale(d, -f)], &x, 1e-13);
            assert!(err < 1e-6, "relative error {err}");
        }
    }

    #[test]
    fn minimum_at_two_to_the_sixth_sigma() {
        let (eps, sigma) = (1e-20, 1e-6);
        let r = 2f64.powf(1.0 / 6.0) * sigma;
        let (e, f) = lj(eps, sigma, 3.0 * sigma, 0.0, r * r);
        assert!(f.abs() < 1e-9 * eps / (sigma * sigma));
        assert!((e + eps).abs() < 1e-12 * eps);
    }
}
