//! Morse potential, truncated and shifted so that the energy is zero at
//! the cutoff: E(r) = D0 [e^(−2α(r − r0)) − 2 e^(−α(r − r0))] − E_m(r_c)
//! for r < r_c (Morse 1929; LAMMPS `pair_style morse` with
//! `pair_modify shift yes`).
//!
//! A well of depth D0 at r0 whose width is 1/α; the force is
//! −E'(r) = 2 α D0 [e^(−2α(r − r0)) − e^(−α(r − r0))], repulsive below r0.

use serde::{Deserialize, Serialize};

use super::CentralPair;
use crate::potentials::{Param, Potential, Range, Values};
use crate::units::Dimension;

/// The Morse well.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Morse {
    /// Well depth D0, J (> 0).
    pub d0: f64,
    /// Inverse width α, 1/m (> 0).
    pub alpha: f64,
    /// Position of the minimum r0, m (> 0).
    pub r0: f64,
    /// Cutoff, m (> 0).
    pub rc: f64,
    /// The unshifted energy at the cutoff, J.
    #[serde(skip)]
    shift: f64,
}

impl Morse {
    /// The well of depth `d0` (J), inverse width `alpha` (1/m) and minimum
    /// at `r0` (m), cut at `rc` (m).
    pub fn new(d0: f64, alpha: f64, r0: f64, rc: f64) -> Morse {
        let e = (-alpha * (rc - r0)).exp();
        Morse {
            d0,
            alpha,
            r0,
            rc,
            shift: d0 * (e * e - 2.0 * e),
        }
    }
}

impl Potential for Morse {
    const NAME: &'static str = "morse";
    const FORMULA: &'static str =
        "E = D0 (e^(−2α(r − r0)) − 2 e^(−α(r − r0))), shifted to 0 at rc";
    const PARAMS: &'static [Param] = &[
        Param::required("D0", Dimension::ENERGY, Range::Positive, "1e-20 J", "well depth D0"),
        Param::required(
            "alpha",
            Dimension::INVERSE_LENGTH,
            Range::Positive,
            "2 um^-1",
            "inverse width α",
        ),
        Param::required("r0", Dimension::LENGTH, Range::Positive, "1 um", "position r0 of the minimum"),
        Param::required("rc", Dimension::LENGTH, Range::Positive, "3 um", "cutoff"),
    ];

    fn build(v: &Values) -> Result<Morse, String> {
        Ok(Morse::new(
            v.value("D0"),
            v.value("alpha"),
            v.value("r0"),
            v.value("rc"),
        ))
    }

    fn values(&self) -> Vec<f64> {
        vec![self.d0, self.alpha, self.r0, self.rc]
    }

    fn examples() -> Vec<Morse> {
        vec![
            Morse::new(1e-20, 2e6, 1e-6, 3e-6),
            // Diatomic hydrogen, roughly: 4.7 eV, 1.94 /Å, 0.74 Å.
            Morse::new(7.5e-19, 1.94e10, 0.74e-10, 3e-10),
        ]
    }
}

impl CentralPair for Morse {
    fn cutoff(&self) -> f64 {
        self.rc
    }

    #[inline(always)]
    fn eval(&self, r2: f64) -> (f64, f64) {
        if r2 >= self.rc * self.rc {
            return (0.0, 0.0);
        }
        let r = r2.sqrt();
        let e = (-self.alpha * (r - self.r0)).exp();
        let energy = self.d0 * (e * e - 2.0 * e) - self.shift;
        // −E'(r)/r.
        let f = 2.0 * self.alpha * self.d0 * (e * e - e) / r;
        (energy, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_minimum_is_d0_deep_at_r0() {
        let m = Morse::new(1e-20, 2e6, 1e-6, 1e-3);
        let (e, f) = m.eval(m.r0 * m.r0);
        assert!(f.abs() < 1e-30);
        // The shift at 1 mm is e^(−2000): nothing.
        assert!((e + m.d0).abs() < 1e-12 * m.d0);
    }
}
