//! Weeks–Chandler–Andersen repulsion: Lennard-Jones cut at its minimum
//! r_c = 2^(1/6) σ and shifted up by ε, E(r) = 4ε((σ/r)¹² − (σ/r)⁶) + ε
//! for r < 2^(1/6) σ, 0 beyond (Weeks, Chandler & Andersen 1971; LAMMPS
//! `pair_style lj/cut` with cutoff 2^(1/6) σ and `pair_modify shift yes`).
//!
//! Purely repulsive: the energy and the force both vanish at the cutoff,
//! which is computed, not given. The force factor −E'(r)/r =
//! 24ε(2(σ/r)¹² − (σ/r)⁶)/r² (N/m) needs no square root.

use serde::{Deserialize, Serialize};

use super::CentralPair;
use crate::potentials::{Param, Potential, Range, Values};
use crate::units::Dimension;

/// The WCA repulsion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wca {
    /// Energy scale ε, J (> 0): the energy at contact r = σ.
    pub epsilon: f64,
    /// Length scale σ, m (> 0).
    pub sigma: f64,
    /// The cutoff 2^(1/6) σ, m.
    #[serde(skip)]
    rc: f64,
}

impl Wca {
    /// The repulsion of energy scale `epsilon` (J) and size `sigma` (m).
    pub fn new(epsilon: f64, sigma: f64) -> Wca {
        Wca {
            epsilon,
            sigma,
            rc: 2f64.powf(1.0 / 6.0) * sigma,
        }
    }
}

impl Potential for Wca {
    const NAME: &'static str = "wca";
    const FORMULA: &'static str =
        "E = 4ε((σ/r)¹² − (σ/r)⁶) + ε for r < 2^(1/6) σ (Lennard-Jones cut at its minimum, purely repulsive)";
    const PARAMS: &'static [Param] = &[
        Param::required("epsilon", Dimension::ENERGY, Range::Positive, "1e-21 J", "energy scale ε"),
        Param::required("sigma", Dimension::LENGTH, Range::Positive, "1 um", "length scale σ (the cutoff is 2^(1/6) σ)"),
    ];

    fn build(v: &Values) -> Result<Wca, String> {
        Ok(Wca::new(v.value("epsilon"), v.value("sigma")))
    }

    fn values(&self) -> Vec<f64> {
        vec![self.epsilon, self.sigma]
    }

    fn examples() -> Vec<Wca> {
        vec![Wca::new(1e-20, 1e-6), Wca::new(4.1e-21, 3.4e-10)]
    }
}

impl CentralPair for Wca {
    fn cutoff(&self) -> f64 {
        self.rc
    }

    #[inline(always)]
    fn eval(&self, r2: f64) -> (f64, f64) {
        if r2 >= self.rc * self.rc {
            return (0.0, 0.0);
        }
        let (e, f) = super::lj::twelve_six(self.epsilon, self.sigma, r2);
        (e + self.epsilon, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_costs_epsilon_and_the_cutoff_is_the_lj_minimum() {
        let (eps, sigma) = (1e-20, 1e-6);
        let p = Wca::new(eps, sigma);
        // At r = σ the LJ energy is 0, so WCA's is the shift ε.
        let (e, f) = p.eval(sigma * sigma);
        assert!((e - eps).abs() < 1e-12 * eps);
        // −E'(σ) = 24 ε / σ: f r = 24 ε / σ.
        assert!((f * sigma - 24.0 * eps / sigma).abs() < 1e-12 * 24.0 * eps / sigma);
        // Just inside the cutoff both energy and force nearly vanish.
        let r = p.cutoff() * (1.0 - 1e-9);
        let (e, f) = p.eval(r * r);
        assert!(e.abs() < 1e-12 * eps && (f * r).abs() < 1e-6 * eps / sigma);
        assert!(e >= 0.0 && f >= 0.0, "purely repulsive");
    }
}
