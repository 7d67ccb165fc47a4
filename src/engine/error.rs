//! Why a run stopped early.

use thiserror::Error;

/// A run that cannot go on. Each names the step, the particles and the
/// interaction involved, and says what to try.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum EngineError {
    /// The model cannot be run as it stands.
    #[error("cannot run this scene: {0}")]
    Setup(String),
    /// A position or velocity became infinite or NaN.
    #[error("step {step}: the {what} of particle {particle} ({path}) is not finite")]
    NonFinite {
        /// Step at which it was found.
        step: u64,
        /// Particle index.
        particle: usize,
        /// The particle's innermost group.
        path: String,
        /// `position` or `velocity`.
        what: &'static str,
    },
    /// SHAKE or RATTLE did not converge.
    #[error("step {step}: the rigid bond {i}–{j} of `{interaction}` cannot be held (relative error {error:e})")]
    Constraint {
        /// Step.
        step: u64,
        /// First end.
        i: usize,
        /// Second end.
        j: usize,
        /// Interaction name.
        interaction: String,
        /// Relative length error at the last iteration.
        error: f64,
    },
    /// A harmonic bond stretched past the scene's limit.
    #[error("step {step}: the bond {i}–{j} of `{interaction}` is stretched by {stretch:.0}% (the limit is {limit:.0}%)")]
    Stretch {
        /// Step.
        step: u64,
        /// First end.
        i: usize,
        /// Second end.
        j: usize,
        /// Interaction name.
        interaction: String,
        /// Relative stretch, %.
        stretch: f64,
        /// Limit, %.
        limit: f64,
    },
    /// A particle moved too far in one step (the guard that works in
    /// periodic boxes too, [`super::guard`]).
    #[error("step {step}: particle {particle} ({path}) moved {moved:.3e} m in one step, more than half the interaction range ({limit:.3e} m)")]
    Jump {
        /// Step.
        step: u64,
        /// Particle index.
        particle: usize,
        /// The particle's innermost group.
        path: String,
        /// How far it moved, m.
        moved: f64,
        /// The largest move allowed, m.
        limit: f64,
    },
    /// A sensor's recording cannot grow.
    #[error("step {step}: sensor `{sensor}` cannot record more than the {frames} frames it holds ({why})")]
    SensorFull {
        /// Step.
        step: u64,
        /// Sensor name.
        sensor: String,
        /// Frames recorded.
        frames: usize,
        /// Why not (the allocator's error or the limit).
        why: String,
    },
}

impl EngineError {
    /// What to try.
    pub fn hint(&self) -> &'static str {
        match self {
            EngineError::Setup(_) => "change the scene as the message says",
            EngineError::NonFinite { .. } | EngineError::Stretch { .. } | EngineError::Jump { .. } => {
                "the run blew up: try a smaller `timestep`, softer springs, or larger masses"
            }
            EngineError::Constraint { .. } => {
                "the constraint moved too far in one step: try a smaller `timestep` or weaker forces on the chain"
            }
            EngineError::SensorFull { .. } => {
                "record less: a longer `every`, a `frames` count, or fewer particles in `of`"
            }
        }
    }

    /// The step at which the run stopped, if it started.
    pub fn step(&self) -> Option<u64> {
        match self {
            EngineError::Setup(_) => None,
            EngineError::NonFinite { step, .. }
            | EngineError::Constraint { step, .. }
            | EngineError::Stretch { step, .. }
            | EngineError::Jump { step, .. }
            | EngineError::SensorFull { step, .. } => Some(*step),
        }
    }
}
