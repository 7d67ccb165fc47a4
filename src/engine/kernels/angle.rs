//! Harmonic angle, eq. 1 of the paper: U = ½ k (θ − θ0)², θ the angle at the
//! vertex b between b→a and b→c.
//!
//! With u = a − b, v = c − b, û, v̂ their directions and θ = atan2(|u×v|, u·v):
//!
//!   F_a = k (θ − θ0) / s · (v̂ − cos θ û) / |u|
//!   F_c = k (θ − θ0) / s · (û − cos θ v̂) / |v|
//!   F_b = −(F_a + F_c)
//!
//! where s = |v̂ − cos θ û| = sin θ. The ratio (θ − θ0)/s is formed from two
//! accurately computed small numbers, so the force stays exact as the joint
//! straightens (θ → π), where the textbook 1/sin θ form loses precision and
//! LAMMPS clamps sin θ at 1e-3. At an exactly straight or folded joint the
//! direction is undefined: with θ0 = θ there the force is zero; otherwise any
//! perpendicular is a valid subgradient and one is chosen.

use super::{cross, dot, norm, scale, sub, V3};

/// Energy (J) and forces on a, b, c (N).
#[inline]
pub fn harmonic_angle(k: f64, theta0: f64, a: V3, b: V3, c: V3) -> (f64, [V3; 3]) {
    let u = sub(a, b);
    let v = sub(c, b);
    let (lu, lv) = (norm(u), norm(v));
    if lu == 0.0 || lv == 0.0 {
        return (0.0, [[0.0; 3]; 3]);
    }
    let uh = scale(u, 1.0 / lu);
    let vh = scale(v, 1.0 / lv);
    let cos = dot(uh, vh);
    let sin = norm(cross(uh, vh));
    let theta = sin.atan2(cos);
    let d = theta - theta0;
    let energy = 0.5 * k * d * d;
    // Perpendicular parts: |wa| = |wc| = sin θ, computed without cancellation
    // in θ itself.
    let wa = sub(vh, scale(uh, cos));
    let wc = sub(uh, scale(vh, cos));
    let s = norm(wa);
    let (wa, wc, s) = if s > 0.0 {
        (wa, wc, s)
    } else if d == 0.0 {
        return (energy, [[0.0; 3]; 3]);
    } else {
        // Straight or folded: any perpendicular to u will do; stay in the xy
        // plane when possible so that 2-D scenes keep to their plane.
        let n = (uh[0] * uh[0] + uh[1] * uh[1]).sqrt();
        let p = if n > 0.0 {
            [-uh[1] / n, uh[0] / n, 0.0]
        } else {
            [1.0, 0.0, 0.0]
        };
        (p, scale(p, if cos < 0.0 { 1.0 } else { -1.0 }), 1.0)
    };
    let g = k * d / s;
    let fa = scale(wa, g / lu);
    let fc = scale(wc, g / lv);
    let fb = [-(fa[0] + fc[0]), -(fa[1] + fc[1]), -(fa[2] + fc[2])];
    (energy, [fa, fb, fc])
}

/// The angle at b, rad, in [0, π].
pub fn angle(a: V3, b: V3, c: V3) -> f64 {
    let u = sub(a, b);
    let v = sub(c, b);
    norm(cross(u, v)).atan2(dot(u, v))
}

#[cfg(test)]
mod tests {
    use super::super::fd::{max_rel_error, Lcg};
    use super::*;

    fn energy(k: f64, t0: f64) -> impl Fn(&[V3]) -> f64 {
        move |x: &[V3]| harmonic_angle(k, t0, x[0], x[1], x[2]).0
    }

    #[test]
    fn force_is_minus_the_gradient_at_random_configurations() {
        let k = 2.5e-14;
        let mut g = Lcg(11);
        for t in 0..300 {
            let three_d = t % 2 == 0;
            let z = |g: &mut Lcg| if three_d { g.next() * 2e-6 } else { 0.0 };
            let x: Vec<V3> = (0..3)
                .map(|_| [g.next() * 4e-6, g.next() * 4e-6, z(&mut g)])
                .collect();
            let t0 = g.next() * std::f64::consts::PI;
            let (_, f) = harmonic_angle(k, t0, x[0], x[1], x[2]);
            let err = max_rel_error(&energy(k, t0), &f, &x, 1e-13);
            assert!(
                err < 1e-6,
                "relative error {err} at θ = {}",
                angle(x[0], x[1], x[2])
            );
        }
    }

    #[test]
    fn nearly_straight_joints_keep_their_exact_restoring_force() {
        // A cilium joint bent by 1e-5 rad from straight, rest angle 180°.
        let k = 2.5e-14;
        let eps: f64 = 1e-5;
        let b = [0.0, 0.0, 0.0];
        let a = [-2e-6, 0.0, 0.0];
        let c = [2e-6 * eps.cos(), 2e-6 * eps.sin(), 0.0];
        let (_, f) = harmonic_angle(k, std::f64::consts::PI, a, b, c);
        let x = [a, b, c];
        let err = max_rel_error(&energy(k, std::f64::consts::PI), &f, &x, 1e-14);
        assert!(err < 1e-6, "relative error {err}");
        // |F_c| = k (π − θ) / |v| exactly.
        let expected = k * eps / 2e-6;
        let got = norm(f[2]);
        assert!(
            (got - expected).abs() < 1e-9 * expected,
            "{got} vs {expected}"
        );
        // A straight joint at rest feels nothing.
        let (e, f) = harmonic_angle(k, std::f64::consts::PI, a, b, [2e-6, 0.0, 0.0]);
        assert_eq!(e, 0.0);
        assert!(f.iter().flatten().all(|&x| x == 0.0));
    }

    #[test]
    fn forces_sum_to_zero_and_exert_no_torque() {
        let mut g = Lcg(5);
        for _ in 0..50 {
            let x: Vec<V3> = (0..3).map(|_| [g.next(), g.next(), g.next()]).collect();
            let (_, f) = harmonic_angle(1.0, 1.0, x[0], x[1], x[2]);
            for c in 0..3 {
                assert!((f[0][c] + f[1][c] + f[2][c]).abs() < 1e-12);
            }
            let torque: V3 = (0..3).fold([0.0; 3], |t, i| {
                let r = cross(x[i], f[i]);
                [t[0] + r[0], t[1] + r[1], t[2] + r[2]]
            });
            assert!(norm(torque) < 1e-12);
        }
    }
}
