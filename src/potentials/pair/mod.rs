//! Central pair potentials: an energy E(r) of the distance alone, found by
//! neighbour search, summed over the pairs of a `pair` kernel.
//!
//! The force on particle i from j is `f (x_i − x_j)` with the factor
//! f = −E'(r)/r (N/m) that [`CentralPair::eval`] returns beside E, so the
//! pair loop never takes a square root it does not need.

use super::{family, Potential};

/// A central pair potential.
pub trait CentralPair: Potential {
    /// Range, m: E and the force are 0 at and beyond it.
    fn cutoff(&self) -> f64;
    /// Energy (J) and force factor f (N/m) at squared distance `r2` (m²).
    fn eval(&self, r2: f64) -> (f64, f64);
    /// The force factor alone, bit for bit that of [`Self::eval`]
    /// (evaluating energies must not change a trajectory); a potential
    /// whose energy costs more than its force overrides it.
    #[inline(always)]
    fn force(&self, r2: f64) -> f64 {
        self.eval(r2).1
    }
}

family! {
    /// The registry of central pair potentials: `pair NAME` in a scene.
    pub enum Pair: CentralPair {
        Soft(soft::Soft),
        Lj(lj::LennardJones),
        Morse(morse::Morse),
        Wca(wca::Wca),
        Yukawa(yukawa::Yukawa),
        Gauss(gauss::Gauss),
    }
    forward {
        fn cutoff(&self) -> f64;
        fn eval(&self, r2: f64) -> (f64, f64);
        fn force(&self, r2: f64) -> f64;
    }
}
