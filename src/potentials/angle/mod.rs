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
//!
//! `angle harmonic` with `sin_floor` > 0 takes LAMMPS's geometry instead
//! ([`Arms::forces_sin_floor`]), for runs that follow LAMMPS to rounding.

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

impl Angle {
    /// The energy (J) and the forces on a, b, c (N) at `arms`, whose angle
    /// is `theta` (rad, [`Arms::angle`]): the exact gradient, or for a
    /// harmonic spring with a `sin_floor`, LAMMPS's convention.
    #[inline(always)]
    pub fn forces(&self, arms: &Arms, theta: f64) -> (f64, [V3; 3]) {
        match self {
            Angle::Harmonic(h) if h.sin_floor > 0.0 => {
                arms.forces_sin_floor(h.k, h.theta0, h.sin_floor)
            }
            _ => {
                let (e, g) = self.eval(theta);
                arms.forces(e, g)
            }
        }
    }
}

impl Arms {
    /// The energy (J) and the forces on a, b, c (N) of a harmonic spring
    /// E = ½ k (θ − θ0)² (k in J/rad², θ0 in rad) computed as LAMMPS's
    /// `AngleHarmonic::compute` does, operation by operation, with K = k/2:
    /// c = u·v/(|u||v|) clamped to [−1, 1], s = max(√(1 − c²), `floor`),
    /// θ = acos c, a = −2 K (θ − θ0)/s, F_a = a c/|u|² u − a/(|u||v|) v,
    /// F_c = a c/|v|² v − a/(|u||v|) u. Nothing when an arm has no length.
    #[inline]
    pub fn forces_sin_floor(&self, k: f64, theta0: f64, floor: f64) -> (f64, [V3; 3]) {
        let Arms { u, v, uu, vv, .. } = *self;
        if uu == 0.0 || vv == 0.0 {
            return (0.0, [[0.0; 3]; 3]);
        }
        let (r1, r2) = (uu.sqrt(), vv.sqrt());
        // LAMMPS sums the products in this order.
        let mut c = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        c /= r1 * r2;
        c = c.clamp(-1.0, 1.0);
        let mut s = (1.0 - c * c).sqrt();
        if s < floor {
            s = floor;
        }
        s = 1.0 / s;
        let dtheta = c.acos() - theta0;
        let tk = (0.5 * k) * dtheta;
        let energy = tk * dtheta;
        let a = -2.0 * tk * s;
        let a11 = a * c / uu;
        let a12 = -a / (r1 * r2);
        let a22 = a * c / vv;
        let fa = [
            a11 * u[0] + a12 * v[0],
            a11 * u[1] + a12 * v[1],
            a11 * u[2] + a12 * v[2],
        ];
        let fc = [
            a22 * v[0] + a12 * u[0],
            a22 * v[1] + a12 * u[1],
            a22 * v[2] + a12 * u[2],
        ];
        let fb = [-(fa[0] + fc[0]), -(fa[1] + fc[1]), -(fa[2] + fc[2])];
        (energy, [fa, fb, fc])
    }
}

/// Energy (J) and forces on a, b, c (N) of `pot` at the triple (a, b, c).
pub fn evaluate(pot: &Angle, a: V3, b: V3, c: V3) -> (f64, [V3; 3]) {
    let arms = Arms::new(sub(a, b), sub(c, b));
    pot.forces(&arms, arms.angle())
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
        Angle::Harmonic(Harmonic {
            k,
            theta0,
            sin_floor: 0.0,
        })
    }

    #[test]
    fn the_sin_floor_weakens_the_force_of_nearly_straight_joints_as_lammps_does() {
        let (k, pi) = (2.5e-14, std::f64::consts::PI);
        let floored = Angle::Harmonic(Harmonic {
            k,
            theta0: pi,
            sin_floor: 1e-3,
        });
        let b = [0.0, 0.0, 0.0];
        let a = [-2e-6, 0.0, 0.0];
        // Bent by 0.3 rad: sin θ ≫ 1e-3, the same force as the exact one.
        for eps in [0.3f64, 0.01] {
            let c = [2e-6 * eps.cos(), 2e-6 * eps.sin(), 0.0];
            let (e0, f0) = evaluate(&spring(k, pi), a, b, c);
            let (e1, f1) = evaluate(&floored, a, b, c);
            assert!((e1 - e0).abs() < 1e-9 * e0, "{e1} vs {e0}");
            for p in 0..3 {
                for x in 0..3 {
                    assert!((f1[p][x] - f0[p][x]).abs() < 1e-8 * norm(f0[2]));
                }
            }
        }
        // Bent by 1e-5 rad: sin θ ≈ 1e-5 < 1e-3, the force is k ε / (s |v|),
        // times sin θ: 1e-5 / 1e-3 of the exact one.
        let eps: f64 = 1e-5;
        let c = [2e-6 * eps.cos(), 2e-6 * eps.sin(), 0.0];
        let (_, f) = evaluate(&floored, a, b, c);
        let exact = k * eps / 2e-6;
        let got = norm(f[2]);
        let expected = exact * eps.sin() / 1e-3;
        // acos near −1 keeps about half the digits of π − θ.
        assert!(
            (got - expected).abs() < 1e-4 * expected,
            "{got:e} vs {expected:e}"
        );
        let sum: V3 = [0, 1, 2].map(|x| f[0][x] + f[1][x] + f[2][x]);
        assert!(norm(sum) < 1e-12 * exact);
        // A straight joint at rest feels nothing.
        let (e, f) = evaluate(&floored, a, b, [2e-6, 0.0, 0.0]);
        assert_eq!(e, 0.0);
        assert!(f.iter().flatten().all(|&x| x == 0.0));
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
