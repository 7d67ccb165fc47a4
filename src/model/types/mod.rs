//! The typed model: one concrete realization of a scene.
//!
//! Every quantity is an `f64` in SI base units; every name is resolved into
//! an index; every component is instanced. A model is built for one
//! [`Realization`] (seed, run index, population): the random parameters are
//! sampled there and kept in [`Parameter`] with their distribution, so the
//! next run of the same scene is built from the same source with another run
//! index.

use serde::{Deserialize, Serialize};

use crate::units::Dimension;

mod particles;
pub use particles::*;
mod interactions;
pub use interactions::*;
mod signals;
pub use signals::*;
mod networks;
pub use networks::*;
mod experiment;
pub use experiment::*;
mod drives;
pub use drives::*;
mod learning;
pub use learning::*;

/// A scene built for one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// Scene-wide settings.
    pub scene: Scene,
    /// Which run this model is.
    pub realization: Realization,
    /// Every top-level parameter, in declaration order.
    pub parameters: Vec<Parameter>,
    /// Particle types, indexed by `Particles::kind`.
    pub types: Vec<ParticleType>,
    /// All particles, structure of arrays.
    pub particles: Particles,
    /// Named groups (generators, instances, `group` statements), by path.
    pub groups: Vec<Group>,
    /// Every bond/angle/dihedral/pair/fix statement instance; switches act
    /// on these.
    pub interactions: Vec<Interaction>,
    /// Two-body bonded interactions.
    pub bonds: Vec<Bond>,
    /// Three-body angle springs.
    pub angles: Vec<Angle>,
    /// Four-body torsion potentials (3-D scenes).
    #[serde(default)]
    pub dihedrals: Vec<Dihedral>,
    /// Non-bonded pair kernels found by neighbour search.
    pub pairs: Vec<PairKernel>,
    /// One-body fixes.
    pub fixes: Vec<Fix>,
    /// Recorders of per-particle or per-group quantities.
    pub sensors: Vec<Sensor>,
    /// Fields over position and time (`field c = …`), which sensors read
    /// at particles.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fields: Vec<Field>,
    /// Neural networks.
    pub networks: Vec<Network>,
    /// Rules that switch interactions on or off.
    pub switches: Vec<SwitchRule>,
    /// Parameters set during the run (`drive`).
    #[serde(default)]
    pub drives: Vec<Drive>,
    /// Conditions that end the run (`stop when`).
    #[serde(default)]
    pub stops: Vec<StopRule>,
    /// Rules that change a particle's type when a property crosses a threshold.
    #[serde(default)]
    pub transitions: Vec<Transition>,
    /// Ensemble experiments.
    pub experiments: Vec<Experiment>,
    /// Reinforcement-learning experiments.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub learning: Vec<Learning>,
}

/// Scene-wide settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Scene name.
    pub name: String,
    /// 2 or 3.
    pub dimension: usize,
    /// One per dimension: x, y[, z].
    pub axes: Vec<Axis>,
    /// Time step, s (> 0).
    pub timestep: f64,
    /// Number of steps to run.
    pub steps: u64,
    /// Integrator.
    pub integrator: Integrator,
    /// Where outputs go, relative to the working directory.
    pub output: String,
    /// Trajectory frame interval in steps (`None`: no trajectory, unless
    /// `trajectory_formats` asks for one: then the first and last frames).
    pub trajectory_every: Option<u64>,
    /// The trajectory formats the scene asks for (`trajectory_format`);
    /// empty when it names none (then `xyz`).
    #[serde(default)]
    pub trajectory_formats: Vec<TrajectoryFormat>,
    /// The signal formats the scene asks for (`signal_format`); empty when
    /// it names none (then `csv` and `npy`).
    #[serde(default)]
    pub signal_formats: Vec<SignalFormat>,
    /// Verlet skin for neighbour lists, m; 0 lets the engine choose
    /// (0.3 × the largest cutoff).
    pub skin: f64,
    /// A harmonic bond stretched by more than this fraction of its rest
    /// length stops the run (default 0.5).
    pub max_stretch: f64,
    /// Default seed of the scene.
    pub seed: u64,
    /// Hex FNV-1a hash of every source file's text, in load order.
    pub hash: String,
}

/// A trajectory file format (`trajectory_format`, `dmp run --format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrajectoryFormat {
    /// Extended XYZ, `trajectory.xyz` (ASE's units: Å, fs, eV, amu).
    Xyz,
    /// LAMMPS text dump, `trajectory.lammpstrj` (SI).
    Dump,
    /// VTK XML unstructured grids, one `vtu/` file per frame and the
    /// collection `trajectory.pvd` (SI).
    Vtu,
}

/// A signal file format (`signal_format`, `dmp run --format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SignalFormat {
    /// `signals/NAME.csv`: a `time` column, then one per channel (SI).
    Csv,
    /// `signals/NAME.npy`: the same table as a float64 array (SI).
    Npy,
}

/// One axis of the box.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Lower bound, m.
    pub lo: f64,
    /// Upper bound, m (> lo).
    pub hi: f64,
    /// What happens at the bounds.
    pub boundary: Boundary,
}

/// Boundary condition on one axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Boundary {
    /// Wraps around.
    Periodic,
    /// Particles reflect at the bounds.
    Reflect,
    /// Nothing happens; particles may leave (and the run stops if they do).
    Open,
}

/// Time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Velocity Verlet.
    Verlet,
    /// Inertia-free: v = F / γ.
    Overdamped,
}

/// Which run a model was built for.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Realization {
    /// Seed; `None` takes the scene's `seed`.
    pub seed: Option<u64>,
    /// Run index; `None` builds the nominal model (every distribution at its
    /// mean), which is what `dmp check` shows.
    pub run_index: Option<u64>,
    /// Population of an experiment whose overrides apply, if any.
    pub population: Option<String>,
}

/// A top-level parameter and its value in this realization.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// Name.
    pub name: String,
    /// Dimension of the value.
    pub dimension: Dimension,
    /// Value in SI (one entry for a scalar, 2 or 3 for a vector).
    pub value: Vec<f64>,
    /// The defining expression as written.
    pub source: String,
    /// The distribution, when the parameter is drawn directly from one.
    pub distribution: Option<Distribution>,
    /// Whether any distribution enters the value.
    pub random: bool,
    /// Set by `--set` or a population override.
    pub overridden: bool,
}

/// A distribution with its bounds evaluated in SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Distribution {
    /// Uniform on `[lo, hi]`.
    Uniform {
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// Normal with mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (≥ 0).
        sd: f64,
    },
}

/// A comparison operator, `output cmp threshold`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Compare {
    /// `<`
    Less,
    /// `<=`
    LessEq,
    /// `>`
    Greater,
    /// `>=`
    GreaterEq,
}

impl Compare {
    /// Whether `a op b` holds.
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Compare::Less => a < b,
            Compare::LessEq => a <= b,
            Compare::Greater => a > b,
            Compare::GreaterEq => a >= b,
        }
    }

    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            Compare::Less => "<",
            Compare::LessEq => "<=",
            Compare::Greater => ">",
            Compare::GreaterEq => ">=",
        }
    }
}
