//! Dihedral potentials: an energy E(φ) of the torsion φ of a chain of four
//! particles i–j–k–l listed by a `dihedral` statement (3-D scenes only).
//!
//! φ is the angle between the planes (i, j, k) and (j, k, l), in (−π, π],
//! with the IUPAC sign: looking along j → k, φ > 0 when the near bond j–i
//! turns clockwise, by less than 180°, onto the far bond k–l. It is 0 for
//! the cis (eclipsed) chain and π for the trans one. With the bonds
//! b1 = x_j − x_i, b2 = x_k − x_j, b3 = x_l − x_k and the normals
//! n1 = b1 × b2, n2 = b2 × b3:
//!
//!   φ = atan2(|b2| b1·n2, n1·n2)
//!
//! and, g = dE/dφ, the forces of Blondel & Karplus (1996, J. Comput. Chem.
//! 17, 1132) in the form of Bekker (1996; the GROMACS manual's):
//!
//!   F_i = g |b2| n1 / |n1|²,   F_l = −g |b2| n2 / |n2|²,
//!   F_j = s3 F_l − (1 + s1) F_i,   F_k = s1 F_i − (1 + s3) F_l,
//!
//! with s1 = b1·b2 / |b2|², s3 = b3·b2 / |b2|². They sum to zero and exert
//! no torque. Neither φ nor the forces go through an arccosine or a
//! 1/sin φ, so they stay exact at φ near 0 and π; a bond angle near 180°
//! (|n1| or |n2| → 0) makes the torsion ill-defined and the force of a
//! potential with g ≠ 0 grows as 1/sin of that angle, as it physically
//! does. At an exactly straight i–j–k or j–k–l, or coincident j and k, φ is
//! undefined: it is taken as 0 and the forces are zero.

use super::vector::{cross, dot, scale, sub, V3};
use super::{family, Potential};

/// A dihedral potential.
pub trait DihedralPotential: Potential {
    /// Energy (J) and its derivative dE/dφ (J/rad) at the torsion `phi`
    /// (rad, in (−π, π]).
    fn eval(&self, phi: f64) -> (f64, f64);
}

family! {
    /// The registry of dihedral potentials: `dihedral NAME` in a scene.
    pub enum Dihedral: DihedralPotential {
        Harmonic(harmonic::Harmonic),
        Cosine(cosine::Cosine),
    }
    forward {
        fn eval(&self, phi: f64) -> (f64, f64);
    }
}

/// `x` reduced into (−π, π], rad.
#[inline]
pub fn wrap(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if x > -PI && x <= PI {
        return x;
    }
    let y = x - TAU * (x / TAU).round();
    if y <= -PI {
        y + TAU
    } else if y > PI {
        y - TAU
    } else {
        y
    }
}

/// The bonds of a torsion, b1 = x_j − x_i, b2 = x_k − x_j, b3 = x_l − x_k
/// (m), with the products its angle and forces are made of.
#[derive(Debug, Clone, Copy, Default)]
pub struct Torsion {
    b1: V3,
    b2: V3,
    b3: V3,
    /// n1 = b1 × b2 and n2 = b2 × b3, m².
    n1: V3,
    n2: V3,
}

impl Torsion {
    /// The torsion of the bonds `b1`, `b2`, `b3` (m).
    #[inline]
    pub fn new(b1: V3, b2: V3, b3: V3) -> Torsion {
        Torsion {
            b1,
            b2,
            b3,
            n1: cross(b1, b2),
            n2: cross(b2, b3),
        }
    }

    /// The torsion of the chain i–j–k–l at these positions.
    pub fn of(xi: V3, xj: V3, xk: V3, xl: V3) -> Torsion {
        Torsion::new(sub(xj, xi), sub(xk, xj), sub(xl, xk))
    }

    /// The dihedral angle φ, rad, in (−π, π] (IUPAC sign); 0 when it is
    /// undefined.
    #[inline]
    pub fn angle(&self) -> f64 {
        let b2 = dot(self.b2, self.b2).sqrt();
        let y = b2 * dot(self.b1, self.n2);
        let x = dot(self.n1, self.n2);
        if y == 0.0 && x == 0.0 {
            return 0.0;
        }
        let phi = y.atan2(x);
        // atan2 gives [−π, π]; −π is the same torsion as π.
        if phi == -std::f64::consts::PI {
            std::f64::consts::PI
        } else {
            phi
        }
    }

    /// The forces on i, j, k, l (N) of a potential whose slope at this
    /// torsion is `g` = dE/dφ (J/rad); zero where φ is undefined.
    #[inline]
    pub fn forces(&self, g: f64) -> [V3; 4] {
        let (nn1, nn2, bb2) = (
            dot(self.n1, self.n1),
            dot(self.n2, self.n2),
            dot(self.b2, self.b2),
        );
        if nn1 == 0.0 || nn2 == 0.0 || bb2 == 0.0 || g == 0.0 {
            return [[0.0; 3]; 4];
        }
        let b2 = bb2.sqrt();
        let fi = scale(self.n1, g * b2 / nn1);
        let fl = scale(self.n2, -g * b2 / nn2);
        let s1 = dot(self.b1, self.b2) / bb2;
        let s3 = dot(self.b3, self.b2) / bb2;
        let fj = sub(scale(fl, s3), scale(fi, 1.0 + s1));
        let fk = sub(scale(fi, s1), scale(fl, 1.0 + s3));
        [fi, fj, fk, fl]
    }
}

/// Energy (J) and forces on i, j, k, l (N) of `pot` at the chain
/// (xi, xj, xk, xl).
pub fn evaluate(pot: &Dihedral, xi: V3, xj: V3, xk: V3, xl: V3) -> (f64, [V3; 4]) {
    let t = Torsion::of(xi, xj, xk, xl);
    let (e, g) = pot.eval(t.angle());
    (e, t.forces(g))
}

/// The dihedral angle of i–j–k–l, rad, in (−π, π] (IUPAC sign).
pub fn dihedral(xi: V3, xj: V3, xk: V3, xl: V3) -> f64 {
    Torsion::of(xi, xj, xk, xl).angle()
}

#[cfg(test)]
mod tests {
    use super::harmonic::Harmonic;
    use super::*;
    use crate::potentials::fd::{max_rel_error, Lcg};
    use crate::potentials::vector::norm;
    use std::f64::consts::PI;

    #[test]
    fn the_sign_is_iupac_and_cis_is_zero() {
        // Looking along j → k (+z), l turned by φ counter-clockwise as seen
        // from +z, which is clockwise for the viewer at j.
        let (j, k) = ([0.0, 0.0, 0.0], [0.0, 0.0, 1.5]);
        let i = [1.0, 0.0, -0.3];
        for phi in [0.0, 0.3, 1.0, 2.0, 3.0, -0.3, -2.5, PI] {
            let l = [2.0 * f64::cos(phi), 2.0 * f64::sin(phi), 2.0];
            let got = dihedral(i, j, k, l);
            assert!((got - phi).abs() < 1e-14, "{phi}: {got}");
        }
        // Trans is π exactly, never −π.
        assert_eq!(dihedral(i, j, k, [-1.0, 0.0, 1.8]), PI);
        assert_eq!(wrap(-PI), PI);
        assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-15);
    }

    #[test]
    fn forces_sum_to_zero_exert_no_torque_and_hold_near_straight_bond_angles() {
        let mut g = Lcg(29);
        let pot = Dihedral::Harmonic(Harmonic { k: 1.0, phi0: 0.4 });
        for _ in 0..100 {
            let x: Vec<V3> = (0..4).map(|_| [g.next(), g.next(), g.next()]).collect();
            let (_, f) = evaluate(&pot, x[0], x[1], x[2], x[3]);
            let scale = f.iter().map(|f| norm(*f)).fold(0.0, f64::max);
            for c in 0..3 {
                assert!((f[0][c] + f[1][c] + f[2][c] + f[3][c]).abs() < 1e-12 * scale);
            }
            let torque: V3 = (0..4).fold([0.0; 3], |t, p| {
                let r = cross(x[p], f[p]);
                [t[0] + r[0], t[1] + r[1], t[2] + r[2]]
            });
            assert!(norm(torque) < 1e-12 * scale);
        }
        // The bond angle at j within 1e-6 rad of straight: φ and the forces
        // stay exact (the force grows as 1/sin of that angle, physically).
        for eps in [1e-3f64, 1e-6] {
            let i = [-1e-6, 1e-6 * eps, 0.0];
            let (j, k) = ([0.0, 0.0, 0.0], [1e-6, 0.0, 0.0]);
            let l = [1.5e-6, 0.3e-6, 0.5e-6];
            let x = [i, j, k, l];
            let (_, f) = evaluate(&pot, i, j, k, l);
            let energy = |x: &[V3]| evaluate(&pot, x[0], x[1], x[2], x[3]).0;
            let err = max_rel_error(&energy, &f, &x, 1e-6 * eps * 1e-6);
            assert!(err < 1e-5, "bent by {eps:e} from straight: {err:e}");
        }
        // Exactly straight: undefined, no force and no NaN.
        let (e, f) = evaluate(
            &pot,
            [-1.0, 0.0, 0.0],
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
        );
        assert!(e.is_finite() && f.iter().flatten().all(|&x| x == 0.0));
    }
}
