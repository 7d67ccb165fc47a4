//! Bond potentials: an energy E(r) of the distance between two particles
//! listed by a `bond` statement (no neighbour search).
//!
//! `bond rigid` is not a potential but a constraint |r| = r0 held by
//! SHAKE/RATTLE; its one key is declared here too ([`RIGID`]), so that
//! every `bond` keyword comes from this file.

use super::{family, Default, Param, Potential, Range};
use crate::units::Dimension;

/// A bond potential.
pub trait BondPotential: Potential {
    /// Energy (J) and force factor f (N/m) at squared length `r2` (m²): the
    /// force on the first particle is `f (x_i − x_j)`.
    fn eval(&self, r2: f64) -> (f64, f64);
    /// The length a stretch is measured from, m, for the scene's
    /// `max_stretch` guard; `None` for a potential that guards itself (FENE
    /// diverges at its maximum length).
    fn rest_length(&self) -> Option<f64>;
    /// A length at which the potential is typically stretched, m (the
    /// generic tests sample ±20 % around it).
    fn typical_length(&self) -> f64;
}

/// The keyword of the rigid bond, a constraint.
pub const RIGID: &str = "rigid";

/// The keys of `bond rigid`.
pub const RIGID_PARAMS: &[Param] = &[Param::optional(
    "length",
    Dimension::LENGTH,
    Default::Rest,
    Range::Positive,
    "2 um",
    "the constrained length r0",
)];

/// The formula of `bond rigid`.
pub const RIGID_FORMULA: &str = "constraint |r| = r0 (SHAKE/RATTLE)";

family! {
    /// The registry of bond potentials: `bond NAME` in a scene.
    pub enum Bond: BondPotential {
        Harmonic(harmonic::Harmonic),
        Fene(fene::Fene),
    }
    forward {
        fn eval(&self, r2: f64) -> (f64, f64);
        fn rest_length(&self) -> Option<f64>;
        fn typical_length(&self) -> f64;
    }
}
