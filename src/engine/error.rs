//! Why a run stopped early.

use thiserror::Error;

/// Why a model cannot be run as it stands, found when the run is set up
/// (or when a switch changes what acts). Each has a code like the model's
/// diagnostics and says what to change.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum SetupError {
    /// More pair kernels than a neighbour entry has bits for.
    #[error("the scene has {kernels} pair kernels; the engine handles at most {max}")]
    TooManyKernels {
        /// Pair kernels in the scene.
        kernels: usize,
        /// [`crate::limit::MAX_PAIR_KERNELS`].
        max: usize,
    },
    /// A periodic axis shorter than the minimum image needs.
    #[error("the periodic {axis} axis is {length:e} m long, shorter than twice the interaction range plus skin ({needed:e} m)")]
    PeriodicBoxTooShort {
        /// `x`, `y` or `z`.
        axis: &'static str,
        /// Its length, m.
        length: f64,
        /// Twice the largest cutoff plus the skin, m.
        needed: f64,
    },
    /// A mobile particle without drag under the overdamped integrator.
    #[error(
        "the overdamped integrator moves particles at v = F/γ, but particle {particle} has no drag"
    )]
    NoDrag {
        /// The particle.
        particle: usize,
    },
    /// A switch took the last drag off a mobile particle (overdamped).
    #[error("at step {step}, a switch left particle {particle} without drag, which the overdamped integrator needs")]
    SwitchedOffDrag {
        /// The step of the switch.
        step: u64,
        /// The particle.
        particle: usize,
    },
    /// A trained network whose weights do not fit its own layer sizes.
    #[error("the trained network is malformed: {why}")]
    NetworkMalformed {
        /// What does not fit.
        why: String,
    },
    /// A trained network for a network the scene does not declare.
    #[error("the scene has no network `{name}` for the trained network to drive")]
    NetworkUnknown {
        /// The trained network's name.
        name: String,
    },
    /// A trained network of another shape than the scene's.
    #[error("the trained network is {trained} but the scene's `{name}` is {scene}")]
    NetworkShape {
        /// The network's name.
        name: String,
        /// The trained shape (`165-3-1`).
        trained: String,
        /// The scene's shape.
        scene: String,
    },
    /// A network whose input layer reads no sensor.
    #[error("the network `{name}` reads no sensor")]
    NetworkWithoutSensor {
        /// The network's name.
        name: String,
    },
    /// A drive the engine cannot apply to what it names.
    #[error("`drive {drive}` cannot be applied: {why}")]
    Drive {
        /// The drive's target as written.
        drive: String,
        /// Why not.
        why: String,
    },
}

impl SetupError {
    /// The namespaced code, as the model's diagnostics have.
    pub fn code(&self) -> &'static str {
        match self {
            SetupError::TooManyKernels { .. } => "dmp::engine::kernels",
            SetupError::PeriodicBoxTooShort { .. } => "dmp::engine::periodic_box",
            SetupError::NoDrag { .. } | SetupError::SwitchedOffDrag { .. } => "dmp::engine::drag",
            SetupError::NetworkMalformed { .. }
            | SetupError::NetworkUnknown { .. }
            | SetupError::NetworkShape { .. }
            | SetupError::NetworkWithoutSensor { .. } => "dmp::engine::network",
            SetupError::Drive { .. } => "dmp::engine::drive",
        }
    }

    /// What to change.
    pub fn hint(&self) -> &'static str {
        match self {
            SetupError::TooManyKernels { .. } => "merge pair kernels that share a style into one",
            SetupError::PeriodicBoxTooShort { .. } => {
                "make the periodic axis longer, or the cutoffs or the scene's `skin` shorter"
            }
            SetupError::NoDrag { .. } => {
                "give every mobile particle a `fix drag`, `fix stokes` or `fix langevin`"
            }
            SetupError::SwitchedOffDrag { .. } => {
                "keep a drag on every mobile particle while the others are switched off"
            }
            SetupError::NetworkMalformed { .. } => {
                "retrain it with `dmp ensemble`; the file was edited or cut short"
            }
            SetupError::NetworkUnknown { .. } | SetupError::NetworkShape { .. } => {
                "use the network file trained on this scene (`dmp ensemble` writes network.json)"
            }
            SetupError::NetworkWithoutSensor { .. } => {
                "give the network's input layer `from SENSOR`"
            }
            SetupError::Drive { .. } => {
                "drive a parameter that leaves the neighbour list and the integrator as they are"
            }
        }
    }
}

/// A run that cannot go on. Each names the step, the particles and the
/// interaction involved, and says what to try.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum EngineError {
    /// The model cannot be run as it stands.
    #[error("cannot run this scene: {0}")]
    Setup(#[from] SetupError),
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
    /// A drive gave a parameter a value it cannot take.
    #[error("step {step}: `drive {drive}` sets `{key}` to {value:e}, which must be {must}")]
    DriveRange {
        /// Step.
        step: u64,
        /// The drive's target as written.
        drive: String,
        /// The parameter.
        key: String,
        /// The value given, SI.
        value: f64,
        /// What it must be (`positive`, …).
        must: String,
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
            EngineError::Setup(e) => e.hint(),
            EngineError::NonFinite { .. } | EngineError::Stretch { .. } | EngineError::Jump { .. } => {
                "the run blew up: try a smaller `timestep`, softer springs, or larger masses"
            }
            EngineError::Constraint { .. } => {
                "the constraint moved too far in one step: try a smaller `timestep` or weaker forces on the chain"
            }
            EngineError::SensorFull { .. } => {
                "record less: a longer `every`, a `frames` count, or fewer particles in `of`"
            }
            EngineError::DriveRange { .. } => {
                "map the drive's value into the parameter's range, e.g. with `max`, `exp` or a constant offset"
            }
        }
    }

    /// The namespaced code: a set-up error's own, or the class of a run
    /// that stopped.
    pub fn code(&self) -> &'static str {
        match self {
            EngineError::Setup(e) => e.code(),
            EngineError::NonFinite { .. }
            | EngineError::Stretch { .. }
            | EngineError::Jump { .. } => "dmp::run::blowup",
            EngineError::Constraint { .. } => "dmp::run::constraint",
            EngineError::SensorFull { .. } => "dmp::run::sensor_full",
            EngineError::DriveRange { .. } => "dmp::run::drive",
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
            | EngineError::SensorFull { step, .. }
            | EngineError::DriveRange { step, .. } => Some(*step),
        }
    }
}
