//! One-body fixes: a force on each particle of a `fix` statement from that
//! particle alone (its displacement from where it started, its velocity,
//! its mass), summed with the interactions' forces every evaluation.
//!
//! The fixes that are not forces but phases of the step (`freeze`, a state
//! flag; `langevin`, the thermostat's half steps; `hold`, a property reset
//! after each step) are read by the model and run by their own engine
//! modules; every other `fix` keyword comes from the registry here.

use super::vector::V3;
use super::{family, Potential};

/// A one-body force.
pub trait OneBody: Potential {
    /// Energy (J) and force (N) on a particle displaced by `offset` (m,
    /// the minimum image of x − x0, x0 its start or [`Self::anchor`]) moving at `velocity`
    /// (m/s), of mass `mass` (kg).
    fn force(&self, offset: V3, velocity: V3, mass: f64) -> (f64, V3);
    /// Whether [`Self::force`] reads `offset` (the engine computes it only
    /// then).
    fn anchored(&self) -> bool {
        false
    }
    /// For an anchored fix: the point `offset` is measured from (m), the
    /// same for every particle; `None`: each particle's start x0.
    fn anchor(&self) -> Option<V3> {
        None
    }
    /// For a linear drag F = −γ (v − u): γ (kg/s) and u (m/s). The
    /// overdamped integrator moves particles at v = F/γ + u instead of
    /// adding this force.
    fn drag(&self) -> Option<(f64, V3)> {
        None
    }
    /// Whether its force is recorded per particle for the sensors'
    /// `tether_force`.
    fn recorded(&self) -> bool {
        false
    }
}

family! {
    /// The registry of one-body force fixes: `fix NAME` in a scene.
    pub enum Fix: OneBody {
        Tether(tether::Tether),
        Drag(drag::Drag),
        Stokes(stokes::Stokes),
        Force(force::Force),
        Accel(accel::Accel),
    }
    forward {
        fn force(&self, offset: V3, velocity: V3, mass: f64) -> (f64, V3);
        fn anchored(&self) -> bool;
        fn anchor(&self) -> Option<V3>;
        fn drag(&self) -> Option<(f64, V3)>;
        fn recorded(&self) -> bool;
    }
}
