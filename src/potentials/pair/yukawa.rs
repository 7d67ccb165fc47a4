//! Screened Coulomb (Yukawa, Debye–Hückel) interaction, truncated and
//! shifted so that the energy is zero at the cutoff:
//! E(r) = A e^(−κ r) / r − A e^(−κ r_c) / r_c for r < r_c (LAMMPS
//! `pair_style yukawa`, whose energy is shifted at the cutoff by default).
//!
//! A (J·m) is the strength, e.g. Z² k_B T l_B for two colloids of charge
//! Z e in a solvent of Bjerrum length l_B; A > 0 repels. κ (1/m) is the
//! inverse Debye screening length. The force factor is
//! −E'(r)/r = A e^(−κ r) (1 + κ r) / r³ (N/m).

use serde::{Deserialize, Serialize};

use super::CentralPair;
use crate::potentials::{Param, Potential, Range, Values};
use crate::units::Dimension;

/// The screened Coulomb interaction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Yukawa {
    /// Strength A, J·m (A > 0 repels).
    pub a: f64,
    /// Inverse screening length κ, 1/m (> 0).
    pub kappa: f64,
    /// Cutoff, m (> 0).
    pub rc: f64,
    /// The unshifted energy at the cutoff, J.
    #[serde(skip)]
    shift: f64,
}

impl Yukawa {
    /// The interaction of strength `a` (J·m) and inverse screening length
    /// `kappa` (1/m), cut at `rc` (m).
    pub fn new(a: f64, kappa: f64, rc: f64) -> Yukawa {
        Yukawa {
            a,
            kappa,
            rc,
            shift: a * (-kappa * rc).exp() / rc,
        }
    }
}

impl Potential for Yukawa {
    const NAME: &'static str = "yukawa";
    const FORMULA: &'static str = "E = A e^(−κ r) / r, shifted to 0 at rc";
    const PARAMS: &'static [Param] = &[
        Param::required(
            "A",
            Dimension::ENERGY_LENGTH,
            Range::Any,
            "1e-27 J*m",
            "strength A, energy × length (A > 0 repels)",
        ),
        Param::required(
            "kappa",
            Dimension::INVERSE_LENGTH,
            Range::Positive,
            "0.1 nm^-1",
            "inverse screening length κ",
        ),
        Param::required("rc", Dimension::LENGTH, Range::Positive, "50 nm", "cutoff"),
    ];

    fn build(v: &Values) -> Result<Yukawa, String> {
        Ok(Yukawa::new(v.value("A"), v.value("kappa"), v.value("rc")))
    }

    fn values(&self) -> Vec<f64> {
        vec![self.a, self.kappa, self.rc]
    }

    fn examples() -> Vec<Yukawa> {
        vec![
            // Colloids of charge 10 e in water (l_B = 0.7 nm, k_B T =
            // 4.1e-21 J) screened over 10 nm.
            Yukawa::new(2.9e-28, 1e8, 5e-8),
            // Attractive, micrometre scale.
            Yukawa::new(-1e-26, 1e6, 5e-6),
        ]
    }
}

impl CentralPair for Yukawa {
    fn cutoff(&self) -> f64 {
        self.rc
    }

    #[inline(always)]
    fn eval(&self, r2: f64) -> (f64, f64) {
        if r2 >= self.rc * self.rc {
            return (0.0, 0.0);
        }
        let r = r2.sqrt();
        let kr = self.kappa * r;
        let ae = self.a * (-kr).exp() / r;
        (ae - self.shift, ae * (1.0 + kr) / r2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_below_the_screening_length_it_is_coulomb() {
        // κ r = 1e-6: E ≈ A/r − A κ (the first terms of e^(−κr)/r) − shift.
        let (a, kappa, rc) = (2.9e-28, 1e2, 1e-3);
        let p = Yukawa::new(a, kappa, rc);
        let r = 1e-8;
        let (e, f) = p.eval(r * r);
        let shift = a * (-kappa * rc).exp() / rc;
        let expected = a / r - a * kappa - shift;
        assert!((e - expected).abs() < 1e-9 * a / r, "{e} vs {expected}");
        // The force is A/r² to the same order: f r = A / r².
        assert!((f * r - a / (r * r)).abs() < 1e-9 * a / (r * r));
        // Zero at the cutoff, from both sides.
        let below = rc * (1.0 - 1e-12);
        assert!(p.eval(below * below).0.abs() < 1e-9 * shift);
    }
}
