//! Lennard-Jones, truncated and shifted so that the energy is zero at the
//! cutoff: E(r) = 4ε((σ/r)¹² − (σ/r)⁶) − E_lj(r_c) for r < r_c (LAMMPS
//! `pair_style lj/cut` with `pair_modify shift yes`).

use serde::{Deserialize, Serialize};

use super::CentralPair;
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// Truncated and shifted Lennard-Jones.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LennardJones {
    /// Well depth ε, J (> 0).
    pub epsilon: f64,
    /// Length scale σ, m (> 0).
    pub sigma: f64,
    /// Cutoff, m (> 0).
    pub rc: f64,
    /// The unshifted energy at the cutoff, J.
    #[serde(skip)]
    shift: f64,
}

impl LennardJones {
    /// The potential with well depth `epsilon` (J), length `sigma` (m) and
    /// cutoff `rc` (m).
    pub fn new(epsilon: f64, sigma: f64, rc: f64) -> LennardJones {
        let s6 = (sigma / rc).powi(6);
        LennardJones {
            epsilon,
            sigma,
            rc,
            shift: 4.0 * epsilon * (s6 * s6 - s6),
        }
    }
}

impl Potential for LennardJones {
    const NAME: &'static str = "lj";
    const FORMULA: &'static str = "E = 4ε((σ/r)¹² − (σ/r)⁶), shifted to 0 at rc";
    const PARAMS: &'static [Param] = &[
        Param::required("epsilon", Dimension::ENERGY, Range::Positive, "1e-21 J", "well depth ε"),
        Param::required("sigma", Dimension::LENGTH, Range::Positive, "1 um", "length scale σ"),
        Param::optional(
            "rc",
            Dimension::LENGTH,
            Default::Computed("2.5 σ"),
            Range::Positive,
            "2.5 um",
            "cutoff",
        ),
    ];

    fn build(v: &Values) -> Result<LennardJones, String> {
        let sigma = v.value("sigma");
        let rc = v.get("rc").unwrap_or(2.5 * sigma);
        Ok(LennardJones::new(v.value("epsilon"), sigma, rc))
    }

    fn values(&self) -> Vec<f64> {
        vec![self.epsilon, self.sigma, self.rc]
    }

    fn examples() -> Vec<LennardJones> {
        vec![
            LennardJones::new(1e-20, 1e-6, 2.5e-6),
            LennardJones::new(1.65e-21, 3.4e-10, 8.5e-10),
        ]
    }
}

impl CentralPair for LennardJones {
    fn cutoff(&self) -> f64 {
        self.rc
    }

    #[inline(always)]
    fn eval(&self, r2: f64) -> (f64, f64) {
        if r2 >= self.rc * self.rc {
            return (0.0, 0.0);
        }
        let (e, f) = twelve_six(self.epsilon, self.sigma, r2);
        (e - self.shift, f)
    }
}

/// The unshifted 12-6 energy 4ε((σ/r)¹² − (σ/r)⁶) (J) and its force factor
/// (N/m) at squared distance `r2`: shared by `lj`, `wca` and the WCA core of
/// `bond fene`.
#[inline(always)]
pub(crate) fn twelve_six(epsilon: f64, sigma: f64, r2: f64) -> (f64, f64) {
    let s2 = sigma * sigma / r2;
    let s6 = s2 * s2 * s2;
    (
        4.0 * epsilon * (s6 * s6 - s6),
        24.0 * epsilon * (2.0 * s6 * s6 - s6) / r2,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_at_two_to_the_sixth_sigma() {
        let (eps, sigma) = (1e-20, 1e-6);
        let p = LennardJones::new(eps, sigma, 3.0 * sigma);
        let r = 2f64.powf(1.0 / 6.0) * sigma;
        let (e, f) = p.eval(r * r);
        assert!(f.abs() < 1e-9 * eps / (sigma * sigma));
        // Shifted by E(3σ) = 4ε(3⁻¹² − 3⁻⁶).
        let s6 = 3f64.powi(-6);
        assert!((e + eps + 4.0 * eps * (s6 * s6 - s6)).abs() < 1e-12 * eps);
    }
}
