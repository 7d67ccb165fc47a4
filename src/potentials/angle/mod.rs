//! Angle potentials: an energy E(θ) of the angle θ at the vertex b between
//! the arms b→a and b→c of a triple listed by an `angle` statement.
//!
//! The geometry is shared by every angle potential ([`Arms`]). With
//! u = a − b, v = c − b, x = |u × v| = |u||v| sin θ, c = u·v,
//! θ = atan2(x, c) and g = dE/dθ:
//!
//!   F_a = g (v |u|² − c u) / (x |u|²)
//!   F_c = g (u |v|² − c v) / (x |v|²)
//!   F_b = −(F_a + F_c)
//!
//! (the textbook
//! g / sin θ · (v̂ − cos θ û) / |u| with the lengths multiplied through: one
//! square root, for x, and one division). For a harmonic spring g/x is
//! formed from two accurately computed small numbers, so the force stays
//! exact as the joint straightens (θ → π), where the 1/sin θ form loses
//! precision and LAMMPS clamps sin θ at 1e-3. At an exactly straight or
//! folded joint the direction is undefined: with g = 0 the force is zero;
//! otherwise any perpendicular is a valid subgradient and one is chosen.

use super::vector::{atan2_upper, cross, dot, norm, scale, sub, V3};
use super::{family, Potential};

/// An angle potential.
pub trait AnglePotential: Potential {
    /// Energy (J) and its derivative dE/dθ (J/rad) at the angle `theta`
    /// (rad, in [0, π]).
    fn eval(&self, theta: f64) -> (f64, f64);
}

family! {
    /// The registry of angle potentials: `angle NAME` in a scene.
    pub enum Angle: AnglePotential {
        Harmonic(harmonic::Harmonic),
        Cosine(cosine::Cosine),
    }
    forward {
        fn eval(&self, theta: f64) -> (f64, f64);
    }
}

/// The arms of an angle, u = a − b and v = c − b (m), with the products its
/// energy and forces are made of. The engine evaluates many angles in
/// sweeps (arms, then angles, then forces), so that the long chain of each
/// atan2 overlaps with other angles' work instead of stalling its own.
#[derive(Debug, Clone, Copy, Default)]
pub struct Arms {
    u: V3,
    v: V3,
    /// |u|², |v|², m².
    uu: f64,
    vv: f64,
    /// u·v and |u × v|, m².
    c: f64,
    x: f64,
}

impl Arms {
    /// The arms and their products.
    #[inline]
    pub fn new(u: V3, v: V3) -> Arms {
        // In a plane the cross product is its z part; its norm is then that
        // part's magnitude exactly, without a square root.
        let x = if u[2] == 0.0 && v[2] == 0.0 {
            (u[0] * v[1] - u[1] * v[0]).abs()
        } else {
            norm(cross(u, v))
        };
        Arms {
            u,
            v,
            uu: dot(u, u),
            vv: dot(v, v),
            c: dot(u, v),
            x,
        }
    }

    /// The angle θ between the arms, rad, in [0, π].
    #[inline]
    pub fn angle(&self) -> f64 {
        atan2_upper(self.x, self.c)
    }

    /// The energy and the forces on a, b, c (N) of a potential whose energy
    /// at this angle is `energy` (J) and whose slope is `g` = dE/dθ
    /// (J/rad); nothing when an arm has no length.
    #[inline(always)]
    pub fn forces(&self, energy: f64, g: f64) -> (f64, [V3; 3]) {
        let Arms { u, v, uu, vv, c, x } = *self;
        if uu == 0.0 || vv == 0.0 {
            return (0.0, [[0.0; 3]; 3]);
        }
        let (fa, fc) = if x > 0.0 {
            // The perpendicular parts of v and u, |v|u|² − c u| = |u| x.
            let t = g / (x * uu * vv);
            let pa = sub(scale(v, uu), scale(u, c));
            let pc = sub(scale(u, vv), scale(v, c));
            (scale(pa, t * vv), scale(pc, t * uu))
        } else if g == 0.0 {
            return (energy, [[0.0; 3]; 3]);
        } else {
            // Straight or folded: any perpendicular to u will do; stay in
            // the xy plane when possible so that 2-D scenes keep to their
            // plane.
            let n = (u[0] * u[0] + u[1] * u[1]).sqrt();
            let p = if n > 0.0 {
                [-u[1] / n, u[0] / n, 0.0]
            } else {
                [1.0, 0.0, 0.0]
            };
            let toward = if c < 0.0 { 1.0 } else { -1.0 };
            (scale(p, g / uu.sqrt()), scale(p, toward * g / vv.sqrt()))
        };
        let fb = [-(fa[0] + fc[0]), -(fa[1] + fc[1]), -(fa[2] + fc[2])];
        (energy, [fa, fb, fc])
    }
}

/// Energy (J) and forces on a, b, c (N) of `pot` at the triple (a, b, c).
pub fn evaluate(pot: &Angle, a: V3, b: V3, c: V3) -> (f64, [V3; 3]) {
    let arms = Arms::new(sub(a, b), sub(c, b));
    let (e, g) = pot.eval(arms.angle());
    arms.forces(e, g)
}

/// The angle at b, rad, in [0, π].
pub fn angle(a: V3, b: V3, c: V3) -> f64 {
    let u = sub(a, b);
    let v = sub(c, b);
    norm(cross(u, v)).atan2(dot(u, v))
}

#[cfg(test)]
mod tests {
    use super::harmonic::Harmonic;
    use super::*;
    use crate::potentials::fd::{max_rel_error, Lcg};

    fn spring(k: f64, theta0: f64) -> Angle {
        Angle::Harmonic(Harmonic { k, theta0 })
    }

    fn energy(pot: Angle) -> impl Fn(&[V3]) -> f64 {
        move |x: &[V3]| evaluate(&pot, x[0], x[1], x[2]).0
    }

    #[test]
    fn nearly_straight_joints_keep_their_exact_restoring_force() {
        // A cilium joint bent by 1e-5 rad from straight, rest angle 180°.
        let k = 2.5e-14;
        let pi = std::f64::consts::PI;
        let eps: f64 = 1e-5;
        let b = [0.0, 0.0, 0.0];
        let a = [-2e-6, 0.0, 0.0];
        let c = [2e-6 * eps.cos(), 2e-6 * eps.sin(), 0.0];
        let (_, f) = evaluate(&spring(k, pi), a, b, c);
        let x = [a, b, c];
        let err = max_rel_error(&energy(spring(k, pi)), &f, &x, 1e-14);
        assert!(err < 1e-6, "relative error {err}");
        // |F_c| = k (π − θ) / |v| exactly.
        let expected = k * eps / 2e-6;
        let got = norm(f[2]);
        assert!(
            (got - expected).abs() < 1e-9 * expected,
            "{got} vs {expected}"
        );
        // Closer still, with arms of different lengths: |F_a| = k (π − θ) / |u|.
        for eps in [1e-3f64, 1e-6, 1e-9, 1e-12] {
            let a = [-3e-6, 0.0, 0.0];
            let c = [2e-6 * eps.cos(), 2e-6 * eps.sin(), 0.0];
            let (_, f) = evaluate(&spring(k, pi), a, b, c);
            let expected = k * (pi - angle(a, b, c)) / 3e-6;
            let got = norm(f[0]);
            let rel = (got - expected).abs() / expected;
            assert!(
                rel < 1e-9,
                "bent by {eps:e}: {got:e} vs {expected:e} ({rel:e})"
            );
        }
        // A straight joint at rest feels nothing.
        let (e, f) = evaluate(&spring(k, pi), a, b, [2e-6, 0.0, 0.0]);
        assert_eq!(e, 0.0);
        assert!(f.iter().flatten().all(|&x| x == 0.0));
    }

    #[test]
    fn forces_sum_to_zero_and_exert_no_torque() {
        let mut g = Lcg(5);
        for _ in 0..50 {
            let x: Vec<V3> = (0..3).map(|_| [g.next(), g.next(), g.next()]).collect();
            let (_, f) = evaluate(&spring(1.0, 1.0), x[0], x[1], x[2]);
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
