//! Gaussian core, truncated and shifted so that the energy is zero at the
//! cutoff: E(r) = A e^(−r²/(2σ²)) − A e^(−r_c²/(2σ²)) for r < r_c
//! (Stillinger 1976's Gaussian-core model; the soft repulsion of polymer
//! coils' centres of mass, Louis et al. 2000).
//!
//! Convention: A > 0 repels, a soft core of height A and width σ that
//! particles can cross. This is LAMMPS `pair_style gauss`,
//! E = −A' e^(−B r²), with A' = −A and B = 1/(2σ²): there A' > 0 is an
//! attractive well, here A < 0 is. The force factor
//! −E'(r)/r = (A/σ²) e^(−r²/(2σ²)) (N/m) is finite at r = 0 and needs no
//! square root.

use serde::{Deserialize, Serialize};

use super::CentralPair;
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// The Gaussian core.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gauss {
    /// Height A, J (> 0 repels, < 0 attracts).
    pub a: f64,
    /// Width σ, m (> 0).
    pub sigma: f64,
    /// Cutoff, m (> 0).
    pub rc: f64,
    /// −1/(2σ²), 1/m².
    #[serde(skip)]
    c: f64,
    /// A/σ², J/m².
    #[serde(skip)]
    a_s2: f64,
    /// The unshifted energy at the cutoff, J.
    #[serde(skip)]
    shift: f64,
}

impl Gauss {
    /// The core of height `a` (J) and width `sigma` (m), cut at `rc` (m).
    pub fn new(a: f64, sigma: f64, rc: f64) -> Gauss {
        let c = -0.5 / (sigma * sigma);
        Gauss {
            a,
            sigma,
            rc,
            c,
            a_s2: a / (sigma * sigma),
            shift: a * (c * rc * rc).exp(),
        }
    }
}

impl Potential for Gauss {
    const NAME: &'static str = "gauss";
    const FORMULA: &'static str =
        "E = A e^(−r²/(2σ²)), shifted to 0 at rc (A > 0 a soft repulsive core; LAMMPS `pair_style gauss` with A → −A, B = 1/(2σ²))";
    const PARAMS: &'static [Param] = &[
        Param::required(
            "A",
            Dimension::ENERGY,
            Range::Any,
            "1e-20 J",
            "height A of the core (A > 0 repels, A < 0 attracts)",
        ),
        Param::required("sigma", Dimension::LENGTH, Range::Positive, "1 um", "width σ"),
        Param::optional(
            "rc",
            Dimension::LENGTH,
            Default::Computed("3 σ"),
            Range::Positive,
            "3 um",
            "cutoff",
        ),
    ];

    fn build(v: &Values) -> Result<Gauss, String> {
        let sigma = v.value("sigma");
        let rc = v.get("rc").unwrap_or(3.0 * sigma);
        Ok(Gauss::new(v.value("A"), sigma, rc))
    }

    fn values(&self) -> Vec<f64> {
        vec![self.a, self.sigma, self.rc]
    }

    fn examples() -> Vec<Gauss> {
        vec![
            Gauss::new(1e-20, 1e-6, 3e-6),
            // Polymer coils: about 2 k_B T over their radius of gyration.
            Gauss::new(8.2e-21, 2e-8, 1e-7),
            Gauss::new(-5e-21, 1e-6, 2.5e-6),
        ]
    }
}

impl CentralPair for Gauss {
    fn cutoff(&self) -> f64 {
        self.rc
    }

    #[inline(always)]
    fn eval(&self, r2: f64) -> (f64, f64) {
        if r2 >= self.rc * self.rc {
            return (0.0, 0.0);
        }
        let g = (self.c * r2).exp();
        (self.a * g - self.shift, self.a_s2 * g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_core_is_a_high_at_contact_and_its_force_peaks_at_sigma() {
        let (a, sigma) = (1e-20, 1e-6);
        let p = Gauss::new(a, sigma, 6.0 * sigma);
        // E(0) = A − A e^(−18).
        let (e, f) = p.eval(0.0);
        assert!((e - a * (1.0 - (-18f64).exp())).abs() < 1e-12 * a);
        assert!(f > 0.0, "A > 0 repels");
        // |F| = f r = (A r / σ²) e^(−r²/2σ²) is largest at r = σ: A/(σ √e).
        let force = |r: f64| p.eval(r * r).1 * r;
        let peak = a / (sigma * 0.5f64.exp());
        assert!((force(sigma) - peak).abs() < 1e-12 * peak);
        assert!(force(0.99 * sigma) < force(sigma) && force(1.01 * sigma) < force(sigma));
    }
}
