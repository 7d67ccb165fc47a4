//! Soft cosine repulsion, eq. 3 of the paper:
//! E(r) = A (1 + cos(π r / r_c)) for r < r_c, 0 beyond.
//! The force on the first particle is F = −dE/dr · r̂ = (A π / r_c) sin(π r / r_c) r̂,
//! repulsive, largest (A π / r_c) at r = r_c / 2, and zero at 0 and at r_c.

/// Energy (J) and the factor `f` (N/m) such that the force on particle i is
/// `f * (x_i − x_j)`, for squared distance `r2` (m²). Zero at and beyond `rc`.
#[inline]
pub fn soft(a: f64, rc: f64, r2: f64) -> (f64, f64) {
    if r2 >= rc * rc {
        return (0.0, 0.0);
    }
    let r = r2.sqrt();
    let k = std::f64::consts::PI / rc;
    let (sin, cos) = (k * r).sin_cos();
    let e = a * (1.0 + cos);
    // sin(kr)/r stays finite as r → 0 (→ k); use the limit there.
    let sinc = if r > 1e-12 * rc { sin / r } else { k };
    (e, a * k * sinc)
}

#[cfg(test)]
mod tests {
    use super::super::fd::{max_rel_error, Lcg};
    use super::super::{scale, sub, V3};
    use super::*;

    fn pair_energy(a: f64, rc: f64) -> impl Fn(&[V3]) -> f64 {
        move |x: &[V3]| {
            let d = sub(x[0], x[1]);
            soft(a, rc, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).0
        }
    }

    #[test]
    fn force_is_minus_the_gradient() {
        let (a, rc) = (5e-15, 2e-6);
        let mut g = Lcg(1);
        for _ in 0..200 {
            let x: Vec<V3> = (0..2)
                .map(|_| [g.next() * 2.4e-6, g.next() * 2.4e-6, g.next() * 1e-6])
                .collect();
            let d = sub(x[0], x[1]);
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let (_, f) = soft(a, rc, r2);
            // Skip the kink at the cutoff where a difference straddles it.
            if (r2.sqrt() - rc).abs() < 1e-9 {
                continue;
            }
            let forces = [scale(d, f), scale(d, -f)];
            let err = max_rel_error(&pair_energy(a, rc), &forces, &x, 1e-12);
            assert!(err < 1e-6, "relative error {err} at r = {}", r2.sqrt());
        }
    }

    #[test]
    fn peak_force_is_a_pi_over_rc() {
        let (a, rc) = (5e-15, 2e-6);
        let r = rc / 2.0;
        let (_, f) = soft(a, rc, r * r);
        let peak = f * r;
        assert!((peak - a * std::f64::consts::PI / rc).abs() < 1e-12 * peak);
        assert_eq!(soft(a, rc, rc * rc), (0.0, 0.0));
    }
}
