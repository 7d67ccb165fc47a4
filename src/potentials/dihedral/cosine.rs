//! Periodic torsion, E = k (1 + cos(n φ − φ0)) (the proper dihedral of
//! CHARMM and AMBER; LAMMPS `dihedral_style charmm` without its 1–4 pair
//! terms, with K = k and d = φ0).
//!
//! k (J) is half the barrier height 2k, n the multiplicity (the number of
//! minima in a turn) and φ0 the phase. With the default φ0 = 0 the minima
//! are at n φ = 180°: trans (φ = 180°) for n = 1, the staggered ±60° and
//! 180° for n = 3. dE/dφ = −k n sin(n φ − φ0).

use serde::{Deserialize, Serialize};

use super::{wrap, DihedralPotential};
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// A periodic torsion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cosine {
    /// Energy constant k, J (> 0); the barrier is 2k.
    pub k: f64,
    /// Multiplicity n, a whole number ≥ 1 (held as f64).
    pub n: f64,
    /// Phase φ0, rad in (−π, π].
    pub phi0: f64,
}

impl Potential for Cosine {
    const NAME: &'static str = "cosine";
    const FORMULA: &'static str =
        "E = k (1 + cos(n φ − φ0)) (CHARMM; LAMMPS `dihedral_style charmm` without 1–4 terms)";
    const PARAMS: &'static [Param] = &[
        Param::required("k", Dimension::ENERGY, Range::Positive, "1e-20 J", "energy constant, half the barrier"),
        Param::optional(
            "n",
            Dimension::NONE,
            Default::Value(1.0),
            Range::Multiplicity,
            "3",
            "multiplicity n, minima per turn",
        ),
        Param::optional(
            "phi0",
            Dimension::NONE,
            Default::Value(0.0),
            Range::Phase,
            "0 deg",
            "phase φ0",
        ),
    ];

    fn build(v: &Values) -> Result<Cosine, String> {
        Ok(Cosine {
            k: v.value("k"),
            n: v.value("n"),
            phi0: wrap(v.value("phi0")),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.k, self.n, self.phi0]
    }

    fn examples() -> Vec<Cosine> {
        vec![
            Cosine {
                k: 1e-20,
                n: 1.0,
                phi0: 0.0,
            },
            // Butane-like threefold barrier of about 12 kJ/mol.
            Cosine {
                k: 1e-20,
                n: 3.0,
                phi0: 0.0,
            },
            Cosine {
                k: 2e-21,
                n: 2.0,
                phi0: std::f64::consts::FRAC_PI_2,
            },
        ]
    }
}

impl DihedralPotential for Cosine {
    #[inline(always)]
    fn eval(&self, phi: f64) -> (f64, f64) {
        let (sin, cos) = (self.n * phi - self.phi0).sin_cos();
        (self.k * (1.0 + cos), -self.k * self.n * sin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn threefold_minima_are_staggered_and_the_barrier_is_two_k() {
        let k = 1e-20;
        let p = Cosine {
            k,
            n: 3.0,
            phi0: 0.0,
        };
        for phi in [PI / 3.0, PI, -PI / 3.0] {
            let (e, g) = p.eval(phi);
            assert!(e.abs() < 1e-15 * k && g.abs() < 1e-14 * k, "{phi}");
        }
        for phi in [0.0, 2.0 * PI / 3.0, -2.0 * PI / 3.0] {
            assert!((p.eval(phi).0 - 2.0 * k).abs() < 1e-15 * k);
        }
        // Curvature at a minimum: k n², the torsion's spring constant.
        let h = 1e-4;
        let (em, e0, ep) = (p.eval(PI - h).0, p.eval(PI).0, p.eval(PI + h).0);
        let curvature = (em - 2.0 * e0 + ep) / (h * h);
        assert!((curvature - 9.0 * k).abs() < 1e-6 * 9.0 * k);
    }
}
