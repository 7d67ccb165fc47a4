//! Harmonic torsion spring, E = ½ k Δ² with Δ = φ − φ0 reduced into
//! (−π, π] (LAMMPS `dihedral_style quadratic` with K = k/2; the harmonic
//! improper of CHARMM and GROMOS written on the proper torsion).
//!
//! k (J per rad²) is the stiffness. The torsion is periodic, so the energy
//! rises to ½ k π² opposite φ0 (Δ = ±π), where the two sides meet at a
//! ridge: the slope dE/dφ = k Δ jumps there from k π to −k π.

use serde::{Deserialize, Serialize};

use super::{wrap, DihedralPotential};
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// A harmonic spring on a torsion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Stiffness, J per rad² (> 0).
    pub k: f64,
    /// Rest torsion, rad in (−π, π].
    pub phi0: f64,
}

impl Potential for Harmonic {
    const NAME: &'static str = "harmonic";
    const FORMULA: &'static str = "E = ½ k (φ − φ0)², φ − φ0 taken in (−180, 180] deg";
    const PARAMS: &'static [Param] = &[
        Param::required("k", Dimension::ENERGY, Range::Positive, "1e-19 J", "stiffness, J per rad²"),
        Param::optional(
            "phi0",
            Dimension::NONE,
            Default::Rest,
            Range::Phase,
            "180 deg",
            "rest torsion φ0",
        ),
    ];

    fn build(v: &Values) -> Result<Harmonic, String> {
        Ok(Harmonic {
            k: v.value("k"),
            phi0: wrap(v.or_rest("phi0")),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.k, self.phi0]
    }

    fn examples() -> Vec<Harmonic> {
        vec![
            Harmonic { k: 1e-19, phi0: 0.5 },
            Harmonic {
                k: 2.5e-14,
                phi0: std::f64::consts::PI,
            },
            Harmonic {
                k: 3e-20,
                phi0: -2.0,
            },
        ]
    }
}

impl DihedralPotential for Harmonic {
    #[inline(always)]
    fn eval(&self, phi: f64) -> (f64, f64) {
        let d = wrap(phi - self.phi0);
        (0.5 * self.k * d * d, self.k * d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_spring_is_periodic_and_takes_the_short_way_round() {
        let p = Harmonic { k: 2.0, phi0: 3.0 };
        // φ = −3.0 is 2π − 6 ≈ 0.283 rad past φ0 = 3.0, across ±π.
        let d = 2.0 * PI - 6.0;
        let (e, g) = p.eval(-3.0);
        assert!((e - d * d).abs() < 1e-14 && (g - 2.0 * d).abs() < 1e-14);
        for phi in [-3.0, -1.0, 0.0, 2.0, PI] {
            assert_eq!(p.eval(phi).0, p.eval(phi - 2.0 * PI).0);
        }
    }
}
