//! FENE bond (finitely extensible nonlinear elastic), with the optional
//! WCA core of the Kremer–Grest bead–spring polymer (Kremer & Grest 1990;
//! LAMMPS `bond_style fene`):
//!
//!   E(r) = −½ K R0² ln(1 − (r/R0)²)
//!        + 4ε((σ/r)¹² − (σ/r)⁶) + ε   for r < 2^(1/6) σ (the WCA part).
//!
//! K (N/m) is the stiffness at small stretch (E ≈ ½ K r² there), R0 (m) the
//! largest length: the energy diverges as r → R0. With ε = 0 (the default)
//! there is no core and σ is not given. The force factor is
//! −E'(r)/r = −K / (1 − (r/R0)²) + 24ε(2(σ/r)¹² − (σ/r)⁶)/r² (N/m).
//!
//! At and beyond R0 the energy is +∞ and the force NaN, so that the
//! engine's guard on non-finite states stops the run there; the bond has
//! no rest length for the `max_stretch` guard. A bond whose particles
//! start at or beyond R0 is refused.

use serde::{Deserialize, Serialize};

use super::BondPotential;
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::{format_quantity, Dimension};

/// A FENE spring with an optional WCA core.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fene {
    /// Stiffness K, N/m (> 0).
    pub k: f64,
    /// Largest length R0, m (> 0).
    pub r0: f64,
    /// Energy scale ε of the WCA core, J (≥ 0; 0: no core).
    pub epsilon: f64,
    /// Size σ of the WCA core, m (0 when there is none).
    pub sigma: f64,
    /// 1/R0², 1/m².
    #[serde(skip)]
    inv_r02: f64,
    /// The square of the core's range, (2^(1/6) σ)², m² (0: no core).
    #[serde(skip)]
    rc2: f64,
}

impl Fene {
    /// The spring of stiffness `k` (N/m) and largest length `r0` (m), with a
    /// WCA core of energy `epsilon` (J) and size `sigma` (m) when
    /// `epsilon` > 0.
    pub fn new(k: f64, r0: f64, epsilon: f64, sigma: f64) -> Fene {
        let rc = if epsilon > 0.0 {
            2f64.powf(1.0 / 6.0) * sigma
        } else {
            0.0
        };
        Fene {
            k,
            r0,
            epsilon,
            sigma,
            inv_r02: 1.0 / (r0 * r0),
            rc2: rc * rc,
        }
    }
}

impl Potential for Fene {
    const NAME: &'static str = "fene";
    const FORMULA: &'static str = "E = −½ K R0² ln(1 − (r/R0)²) + 4ε((σ/r)¹² − (σ/r)⁶) + ε, the last terms for r < 2^(1/6) σ only (Kremer–Grest; LAMMPS `bond_style fene`)";
    const PARAMS: &'static [Param] = &[
        Param::required("K", Dimension::STIFFNESS, Range::Positive, "0.2 N/m", "stiffness K"),
        Param::required(
            "R0",
            Dimension::LENGTH,
            Range::Positive,
            "3 um",
            "largest length R0, beyond every pair's initial distance",
        ),
        Param::optional(
            "epsilon",
            Dimension::ENERGY,
            Default::Value(0.0),
            Range::NonNegative,
            "1e-20 J",
            "energy scale ε of the WCA core (0: no core)",
        ),
        Param::optional(
            "sigma",
            Dimension::LENGTH,
            Default::Computed("none; required when `epsilon` > 0"),
            Range::Positive,
            "1 um",
            "size σ of the WCA core",
        ),
    ];

    fn build(v: &Values) -> Result<Fene, String> {
        let (k, r0, epsilon) = (v.value("K"), v.value("R0"), v.value("epsilon"));
        let sigma = v.get("sigma").unwrap_or(0.0);
        if epsilon > 0.0 && sigma <= 0.0 {
            return Err("a WCA core of `epsilon` > 0 needs its size `sigma`".into());
        }
        if epsilon == 0.0 && sigma > 0.0 {
            return Err(
                "`sigma` sizes a WCA core, but `epsilon` is 0: give `epsilon` > 0 or leave `sigma` out"
                    .into(),
            );
        }
        let rest = v.rest();
        if rest >= r0 {
            return Err(format!(
                "a pair starts {} apart, at or beyond R0 = {}, where the FENE energy is infinite; \
                 make R0 longer than every initial length",
                format_quantity(rest, Dimension::LENGTH),
                format_quantity(r0, Dimension::LENGTH)
            ));
        }
        Ok(Fene::new(k, r0, epsilon, sigma))
    }

    fn values(&self) -> Vec<f64> {
        vec![self.k, self.r0, self.epsilon, self.sigma]
    }

    fn examples() -> Vec<Fene> {
        vec![
            Fene::new(0.2, 3e-6, 0.0, 0.0),
            // Kremer–Grest with σ = 1 um, ε = 10 zJ: K = 30 ε/σ², R0 = 1.5 σ.
            Fene::new(3e-7, 1.5e-6, 1e-20, 1e-6),
        ]
    }
}

impl BondPotential for Fene {
    #[inline(always)]
    fn eval(&self, r2: f64) -> (f64, f64) {
        let x = r2 * self.inv_r02;
        if !(x < 1.0) {
            return (f64::INFINITY, f64::NAN);
        }
        let mut e = -0.5 * self.k / self.inv_r02 * (-x).ln_1p();
        let mut f = -self.k / (1.0 - x);
        if r2 < self.rc2 {
            let (ec, fc) = crate::potentials::pair::lj::twelve_six(self.epsilon, self.sigma, r2);
            e += ec + self.epsilon;
            f += fc;
        }
        (e, f)
    }

    fn rest_length(&self) -> Option<f64> {
        None
    }

    /// 0.7 R0: the generic tests' ±20 % stays within 0.84 R0.
    fn typical_length(&self) -> f64 {
        0.7 * self.r0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_stretch_is_harmonic_and_r0_is_never_reached() {
        let (k, r0) = (0.2, 3e-6);
        let p = Fene::new(k, r0, 0.0, 0.0);
        // E = ½ K r² (1 + x/2 + …) with x = (r/R0)²; f = −K (1 + x + …).
        let r = 1e-3 * r0;
        let (e, f) = p.eval(r * r);
        assert!((e - 0.5 * k * r * r).abs() < 1e-5 * e);
        assert!((f + k).abs() < 1e-5 * k);
        // The energy grows without bound towards R0, and is infinite there.
        let near = |d: f64| p.eval((r0 * (1.0 - d)).powi(2)).0;
        assert!(near(1e-3) < near(1e-6) && near(1e-6) < near(1e-9));
        assert_eq!(p.eval(r0 * r0).0, f64::INFINITY);
        assert!(p.eval(4.0 * r0 * r0).1.is_nan());
    }

    #[test]
    fn it_refuses_what_it_cannot_hold() {
        let v = |eps: Option<f64>, sigma: Option<f64>, rest: f64| {
            let s = |x: Option<f64>| x.map(|x| [x, 0.0, 0.0]);
            Values::new(Fene::PARAMS, vec![s(Some(0.2)), s(Some(3e-6)), s(eps), s(sigma)])
                .at_rest(rest)
        };
        assert!(Fene::build(&v(None, None, 1e-6)).is_ok());
        assert!(Fene::build(&v(Some(1e-20), Some(1e-6), 1e-6)).is_ok());
        let no_sigma = Fene::build(&v(Some(1e-20), None, 1e-6)).unwrap_err();
        assert!(no_sigma.contains("needs its size `sigma`"), "{no_sigma}");
        let no_eps = Fene::build(&v(None, Some(1e-6), 1e-6)).unwrap_err();
        assert!(no_eps.contains("`epsilon` is 0"), "{no_eps}");
        let long = Fene::build(&v(None, None, 3e-6)).unwrap_err();
        assert!(long.contains("at or beyond R0"), "{long}");
    }
}
