//! Soft cosine repulsion, eq. 3 of Alexiadis (2019):
//! E(r) = A (1 + cos(π r / r_c)) for r < r_c, 0 beyond.
//!
//! The force on the first particle is (A π / r_c) sin(π r / r_c) r̂:
//! repulsive, largest (A π / r_c) at r = r_c / 2, and zero at 0 and at r_c.

use serde::{Deserialize, Serialize};

use super::CentralPair;
use crate::potentials::vector::{sin_cos_upper, sin_upper};
use crate::potentials::{Param, Potential, Range, Values};
use crate::units::Dimension;

/// The soft repulsion of eq. 3.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Soft {
    /// Energy constant A, J (> 0).
    pub a: f64,
    /// Cutoff r_c, m (> 0).
    pub rc: f64,
    /// r_c², m².
    #[serde(skip)]
    rc2: f64,
    /// π / r_c, 1/m (the force loop should not divide).
    #[serde(skip)]
    k: f64,
    /// A π / r_c, N.
    #[serde(skip)]
    ak: f64,
}

impl Soft {
    /// The potential with constant `a` (J) and cutoff `rc` (m).
    pub fn new(a: f64, rc: f64) -> Soft {
        let k = std::f64::consts::PI / rc;
        Soft {
            a,
            rc,
            rc2: rc * rc,
            k,
            ak: a * k,
        }
    }

    /// f = (A π / r_c) sin(π r / r_c) / r, which tends to A (π / r_c)² at 0.
    #[inline(always)]
    fn factor(&self, r: f64, sin: f64) -> f64 {
        if r > 1e-12 * self.rc {
            self.ak * (sin / r)
        } else {
            self.ak * self.k
        }
    }
}

impl Potential for Soft {
    const NAME: &'static str = "soft";
    const FORMULA: &'static str = "E = A (1 + cos(π r / rc)) for r < rc (eq. 3)";
    const PARAMS: &'static [Param] = &[
        Param::required("A", Dimension::ENERGY, Range::Positive, "5e-15 J", "energy constant"),
        Param::required("rc", Dimension::LENGTH, Range::Positive, "2 um", "cutoff"),
    ];

    fn build(v: &Values) -> Result<Soft, String> {
        Ok(Soft::new(v.value("A"), v.value("rc")))
    }

    fn values(&self) -> Vec<f64> {
        vec![self.a, self.rc]
    }

    fn examples() -> Vec<Soft> {
        vec![Soft::new(5e-15, 2e-6), Soft::new(1e-20, 3.5e-6)]
    }
}

impl CentralPair for Soft {
    fn cutoff(&self) -> f64 {
        self.rc
    }

    #[inline(always)]
    fn eval(&self, r2: f64) -> (f64, f64) {
        if r2 >= self.rc2 {
            return (0.0, 0.0);
        }
        let r = r2.sqrt();
        let (sin, cos) = sin_cos_upper(self.k * r);
        (self.a * (1.0 + cos), self.factor(r, sin))
    }

    /// The energy costs a cosine the force does not need.
    #[inline(always)]
    fn force(&self, r2: f64) -> f64 {
        if r2 >= self.rc2 {
            return 0.0;
        }
        let r = r2.sqrt();
        self.factor(r, sin_upper(self.k * r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_force_is_a_pi_over_rc() {
        let p = Soft::new(5e-15, 2e-6);
        let r = p.rc / 2.0;
        let (_, f) = p.eval(r * r);
        let peak = f * r;
        assert!((peak - p.a * std::f64::consts::PI / p.rc).abs() < 1e-12 * peak);
        assert_eq!(p.eval(p.rc * p.rc), (0.0, 0.0));
    }
}
