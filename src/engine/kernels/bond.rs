//! Harmonic bond U = ½ k (r − r0)², and the tether of eq. 4, U = ½ k |x − x0|²
//! (a bond to a fixed point of rest length 0: F = −k (x − x0)).

/// Energy (J) and the factor `f` (N/m) such that the force on particle i is
/// `f * (x_i − x_j)`, for distance vector squared `r2`.
#[inline]
pub fn harmonic(k: f64, r0: f64, r2: f64) -> (f64, f64) {
    let r = r2.sqrt();
    let dr = r - r0;
    let f = if r > 0.0 { -k * dr / r } else { 0.0 };
    (0.5 * k * dr * dr, f)
}

#[cfg(test)]
mod tests {
    use super::super::fd::{max_rel_error, Lcg};
    use super::super::{scale, sub, V3};
    use super::*;

    #[test]
    fn force_is_minus_the_gradient() {
        let (k, r0) = (0.2, 2e-6);
        let energy = |x: &[V3]| {
            let d = sub(x[0], x[1]);
            harmonic(k, r0, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).0
        };
        let mut g = Lcg(3);
        for _ in 0..200 {
            let x: Vec<V3> = (0..2)
                .map(|_| [g.next() * 3e-6, g.next() * 3e-6, g.next() * 3e-6])
                .collect();
            let d = sub(x[0], x[1]);
            let (_, f) = harmonic(k, r0, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            let err = max_rel_error(&energy, &[scale(d, f), scale(d, -f)], &x, 1e-13);
            assert!(err < 1e-6, "relative error {err}");
        }
    }
}
