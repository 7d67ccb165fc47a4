//! The typed model: one concrete realization of a scene.
//!
//! Every quantity is an `f64` in SI base units; every name is resolved into
//! an index; every component is instanced. A model is built for one
//! [`Realization`] (seed, run index, population): the random parameters are
//! sampled there and kept in [`Parameter`] with their distribution, so the
//! next run of the same scene is built from the same source with another run
//! index.

use serde::{Deserialize, Serialize};

use crate::syntax::ast::Compare;
use crate::units::Dimension;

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
    /// Every bond/angle/pair/fix statement instance; switches act on these.
    pub interactions: Vec<Interaction>,
    /// Two-body bonded interactions.
    pub bonds: Vec<Bond>,
    /// Three-body angle springs.
    pub angles: Vec<Angle>,
    /// Non-bonded pair kernels found by neighbour search.
    pub pairs: Vec<PairKernel>,
    /// One-body fixes.
    pub fixes: Vec<Fix>,
    /// Recorders of per-particle or per-group quantities.
    pub sensors: Vec<Sensor>,
    /// Neural networks.
    pub networks: Vec<Network>,
    /// Rules that switch interactions on or off.
    pub switches: Vec<SwitchRule>,
    /// Rules that change a particle's type when a property crosses a threshold.
    #[serde(default)]
    pub transitions: Vec<Transition>,
    /// Ensemble experiments.
    pub experiments: Vec<Experiment>,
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
    /// Trajectory frame interval in steps (`None`: no trajectory).
    pub trajectory_every: Option<u64>,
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

/// A particle type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParticleType {
    /// Name.
    pub name: String,
    /// Mass, kg (> 0).
    pub mass: f64,
    /// Radius, m (≥ 0; used for output and contact models).
    pub radius: f64,
    /// Frozen particles never move.
    pub frozen: bool,
    /// A pure neuron: carries an activation and no position.
    pub neuron: bool,
    /// Extra per-particle properties this type carries, with defaults.
    pub properties: Vec<PropertyDecl>,
}

/// A declared per-particle property.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PropertyDecl {
    /// Name (`temperature`, `activation`, …).
    pub name: String,
    /// Dimension.
    pub dimension: Dimension,
    /// Initial value in SI.
    pub default: f64,
}

/// All particles, structure of arrays. Index `i` is the same particle in
/// every column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Particles {
    /// Positions, m; z is 0 in 2-D.
    pub position: Vec<[f64; 3]>,
    /// Initial velocities, m/s.
    pub velocity: Vec<[f64; 3]>,
    /// Type index into `Model::types`.
    pub kind: Vec<u32>,
    /// Extra properties (one column per property name that any type carries).
    pub properties: Vec<PropertyColumn>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// One extra per-particle property.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PropertyColumn {
    /// Property name.
    pub name: String,
    /// Dimension.
    pub dimension: Dimension,
    /// Value per particle in SI; NaN where the particle's type does not carry it.
    pub values: Vec<f64>,
}

/// A named set of particles, in generation order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Group {
    /// Full path, e.g. `cilia.up[3].root`.
    pub path: String,
    /// Particle indices.
    pub members: Vec<u32>,
}

/// What kind of statement an interaction came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InteractionKind {
    /// `bond`.
    Bond,
    /// `angle`.
    Angle,
    /// `pair`.
    Pair,
    /// `fix`.
    Fix,
}

/// One instance of an interaction statement: the unit a switch turns on or off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Interaction {
    /// Full path of its name (`gates.upper.hinge`), or a generated one
    /// (`cilia.up[0].bond@12`) for an unnamed statement.
    pub name: String,
    /// Statement kind.
    pub kind: InteractionKind,
    /// Style (`rigid`, `harmonic`, `soft`, `tether`, …).
    pub style: String,
    /// Whether it acts from the start.
    pub active: bool,
}

/// A bond between particles `i` and `j`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bond {
    /// First particle.
    pub i: u32,
    /// Second particle.
    pub j: u32,
    /// Index into `Model::interactions`.
    pub interaction: u32,
    /// Potential or constraint.
    pub style: BondStyle,
}

/// Bond styles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "style", rename_all = "snake_case")]
pub enum BondStyle {
    /// A potential of the bond registry ([`crate::potentials::bond`]).
    Potential(crate::potentials::bond::Bond),
    /// A constraint |r| = r0, m (> 0).
    Rigid {
        /// Length, m.
        r0: f64,
    },
}

impl BondStyle {
    /// The keyword it was written with (`rigid`, `harmonic`, …).
    pub fn name(&self) -> &'static str {
        match self {
            BondStyle::Potential(p) => p.name(),
            BondStyle::Rigid { .. } => crate::potentials::bond::RIGID,
        }
    }
}

/// An angle potential at the middle particle `j` of `i–j–l`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Angle {
    /// First outer particle.
    pub i: u32,
    /// Vertex.
    pub j: u32,
    /// Second outer particle.
    pub l: u32,
    /// Index into `Model::interactions`.
    pub interaction: u32,
    /// The potential ([`crate::potentials::angle`]).
    pub potential: crate::potentials::angle::Angle,
}

/// A set of particles: everyone, or listed members.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// Every particle.
    All,
    /// These particles, in this order.
    Members(Vec<u32>),
}

impl Selection {
    /// Number of particles selected, out of `total`.
    pub fn len(&self, total: usize) -> usize {
        match self {
            Selection::All => total,
            Selection::Members(m) => m.len(),
        }
    }
}

/// A pair kernel between two selections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairKernel {
    /// Index into `Model::interactions`.
    pub interaction: u32,
    /// One side.
    pub a: Selection,
    /// Other side (pairs with one particle in each, in either order).
    pub b: Selection,
    /// The potential.
    pub style: PairStyle,
    /// Pairs skipped.
    pub exclude: Exclusion,
    /// When side `a` was written as types only (`type(water) + type(ice)`,
    /// `all`): those types. A particle that changes type then leaves or
    /// joins the side with its type.
    #[serde(default)]
    pub a_types: Option<Vec<u32>>,
    /// The same for side `b`.
    #[serde(default)]
    pub b_types: Option<Vec<u32>>,
}

/// Pair kernels: a central potential of the registry, or a particle
/// method that reads velocities and properties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "style", rename_all = "snake_case")]
pub enum PairStyle {
    /// A central potential E(r) ([`crate::potentials::pair`]).
    Central(crate::potentials::pair::Pair),
    /// Weakly compressible SPH (density by the continuity equation).
    Sph(Sph),
    /// A DEM contact between spheres (disks in 2-D) of the types' radii:
    /// a linear spring and dashpot along the line of centres,
    /// F_n = k_n δ − γ_n v_n with the overlap δ = R_i + R_j − r, and a
    /// tangential force −min(γ_n |v_t|, μ |F_n|) v̂_t. γ_n is set per pair
    /// from the restitution e and the reduced mass m*:
    /// γ_n = 2 √(m* k_n) (−ln e) / √(π² + ln² e).
    Dem {
        /// Normal stiffness, N/m (> 0).
        kn: f64,
        /// Normal coefficient of restitution, in (0, 1].
        restitution: f64,
        /// Coulomb friction coefficient, dimensionless (≥ 0).
        friction: f64,
        /// Rolling resistance μ_r, dimensionless (≥ 0): a torque
        /// μ_r R* |F_n| against the relative rotation, R* = R_i R_j/(R_i + R_j).
        #[serde(default)]
        rolling: f64,
        /// Largest contact distance R_i + R_j over the kernel's pairs, m.
        reach: f64,
    },
    /// Heat carried between particles closer than rc: particle i gains
    /// G (T_j − T_i) (W) from each, so dT_i/dt = Σ G (T_j − T_i) / (m_i c_i).
    Conduction {
        /// Conductance of one pair, W/K (> 0).
        conductance: f64,
        /// Range, m (> 0).
        rc: f64,
        /// Index of the `temperature` property column (K).
        temperature: u32,
        /// Index of the `specific_heat` property column (J/(kg·K)).
        specific_heat: u32,
    },
    /// Heat conduction in the SPH form of Cleary & Monaghan (1999):
    /// dT_i/dt = (2κ / ρ_i c_i) Σ_j (m_j/ρ_j) (T_i − T_j)
    /// (r_ij · ∇_i W_ij)/(r² + 0.01 h²), which tends to κ ∇²T / (ρ c) and
    /// conserves heat pair by pair.
    SphConduction {
        /// Thermal conductivity κ, W/(m·K) (> 0).
        conductivity: f64,
        /// Smoothing length, m (> 0).
        h: f64,
        /// Smoothing kernel.
        kernel: SmoothingKernel,
        /// Thickness of a 2-D slab, m (1 in 3-D, unused).
        thickness: f64,
        /// Index of the `temperature` property column (K).
        temperature: u32,
        /// Index of the `specific_heat` property column (J/(kg·K)).
        specific_heat: u32,
        /// Index of the `density` property column (kg/m³).
        density: u32,
    },
}

impl PairStyle {
    /// Interaction range, m.
    pub fn cutoff(&self) -> f64 {
        match *self {
            PairStyle::Central(p) => p.cutoff(),
            PairStyle::Dem { reach: rc, .. } | PairStyle::Conduction { rc, .. } => rc,
            PairStyle::Sph(s) => s.kernel.support(s.h),
            PairStyle::SphConduction { kernel, h, .. } => kernel.support(h),
        }
    }

    /// Whether the force is central and depends on the distance only; the
    /// others read velocities and properties.
    pub fn is_central(&self) -> bool {
        matches!(self, PairStyle::Central(_))
    }
}

/// Smoothing kernels of SPH. Both have compact support 2h.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingKernel {
    /// Wendland C2 (quintic).
    Wendland,
    /// Cubic B-spline (M4).
    Cubic,
}

impl SmoothingKernel {
    /// Support radius for smoothing length `h`, m.
    pub fn support(&self, h: f64) -> f64 {
        2.0 * h
    }
}

/// Weakly compressible SPH between the particles of one set. Mobile
/// particles are fluid; frozen ones are boundary particles whose density
/// evolves like the fluid's and whose pressure pushes it back (dynamic
/// boundary particles). Every particle carries a `density` property.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sph {
    /// Smoothing length, m (> 0).
    pub h: f64,
    /// Smoothing kernel.
    pub kernel: SmoothingKernel,
    /// Reference density, kg/m³ (> 0).
    pub rho0: f64,
    /// Speed of sound, m/s (> 0).
    pub c0: f64,
    /// Exponent γ of the Tait equation p = B((ρ/ρ0)^γ − 1) + p_b,
    /// B = ρ0 c0² / γ; 1 gives the linear equation p = c0² (ρ − ρ0) + p_b.
    pub exponent: f64,
    /// Background pressure p_b, Pa (≥ 0).
    pub background: f64,
    /// Dynamic viscosity of the laminar (Morris) term, Pa·s (≥ 0).
    pub mu: f64,
    /// Artificial (Monaghan) viscosity α, dimensionless (≥ 0).
    pub alpha: f64,
    /// δ of the density diffusion of Molteni & Colagrossi (δ-SPH),
    /// dimensionless (≥ 0; 0.1 is usual): a diffusivity δ h c0 on the
    /// continuity equation between fluid particles.
    #[serde(default)]
    pub delta: f64,
    /// Thickness of a 2-D slab, m: a particle's mass is spread over it,
    /// so that densities stay in kg/m³. 1 in 3-D (unused).
    pub thickness: f64,
    /// Index of the `density` property column.
    pub density: u32,
}

/// Which pairs a kernel skips.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Exclusion {
    /// Particles joined by a bond.
    pub bonded: bool,
    /// Outer particles of an angle (1–3 neighbours).
    pub angles: bool,
}

/// A one-body fix on a selection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fix {
    /// Index into `Model::interactions`.
    pub interaction: u32,
    /// Particles it acts on.
    pub on: Selection,
    /// What it does.
    pub style: FixStyle,
    /// When `on` was written as types only: those types (see
    /// [`PairKernel::a_types`]).
    #[serde(default)]
    pub on_types: Option<Vec<u32>>,
}

/// Fix styles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "style", rename_all = "snake_case")]
pub enum FixStyle {
    /// F = −k (r − r_initial) on each particle (eq. 4); k in N/m.
    Tether {
        /// Stiffness, N/m (> 0).
        k: f64,
    },
    /// F = −γ (v − u) on each particle; γ in kg/s, flow velocity u in m/s.
    Drag {
        /// Per-particle damping, kg/s (> 0).
        gamma: f64,
        /// Velocity of the surrounding liquid, m/s.
        flow: [f64; 3],
    },
    /// Constant force on each particle, N.
    Force {
        /// Force vector.
        force: [f64; 3],
    },
    /// Constant acceleration (F = m a) on each particle, m/s².
    Accel {
        /// Acceleration vector.
        accel: [f64; 3],
    },
    /// The particles never move.
    Freeze,
    /// Langevin thermostat at temperature T (K) with friction γ (kg/s):
    /// under velocity Verlet an exact Ornstein–Uhlenbeck update of the
    /// velocities for half a step before and after each step (OBABO);
    /// under the overdamped integrator a drag γ and the Brownian
    /// displacement that goes with it.
    Langevin {
        /// Temperature, K (> 0).
        temperature: f64,
        /// Friction per particle, kg/s (> 0).
        gamma: f64,
    },
    /// Holds a property of the particles at a value (a heat bath holding a
    /// temperature): property column `property` is reset to `value` (SI)
    /// after every step, and its rate ignored.
    Hold {
        /// Property column.
        property: u32,
        /// Value held, SI.
        value: f64,
    },
}

/// What a sensor reads.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorQuantity {
    /// Position, m.
    Position,
    /// Velocity, m/s.
    Velocity,
    /// Total force, N.
    Force,
    /// Force of the tether fixes acting on the particle, N.
    TetherForce,
    /// Kinetic energy, J.
    KineticEnergy,
    /// A declared per-particle property.
    Property(String),
}

/// Which part of a vector quantity is recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorComponent {
    /// x
    X,
    /// y
    Y,
    /// z
    Z,
    /// Euclidean norm.
    Magnitude,
    /// Every component (D channels per particle).
    All,
}

/// How a sensor combines its particles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reduce {
    /// One channel per particle.
    None,
    /// Sum over the particles.
    Sum,
    /// Mean over the particles (a centroid for positions).
    Mean,
    /// Largest value over the particles, channel by channel (a front).
    Max,
    /// Smallest value over the particles, channel by channel.
    Min,
}

/// What a sensor's frame holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sampling {
    /// The value at the frame's step.
    Instant,
    /// The mean over the `every` steps that end at the frame's step (fewer
    /// for a first frame closer than `every` to the run's start): what an
    /// integrating instrument reads, and free of the aliasing of a pulse
    /// shorter than a few frames.
    Mean,
}

/// A recorder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensor {
    /// Signal name.
    pub name: String,
    /// Quantity read.
    pub quantity: SensorQuantity,
    /// Component of vector quantities.
    pub component: SensorComponent,
    /// Combination over the particles.
    pub reduce: Reduce,
    /// Instantaneous frames, or means over each frame's interval.
    pub sample: Sampling,
    /// Particles read, in channel order.
    pub of: Vec<u32>,
    /// Time of the first frame, s.
    pub start: f64,
    /// Interval between frames, s (> 0).
    pub every: f64,
    /// Interval in steps (≥ 1).
    pub every_steps: u64,
    /// Number of frames; `None` records until the run ends.
    pub frames: Option<u64>,
    /// Values per frame.
    pub channels: usize,
    /// Dimension of the recorded values.
    pub dimension: Dimension,
}

impl Sensor {
    /// Total number of values (channels × frames), when the frames are bounded.
    pub fn size(&self) -> Option<usize> {
        self.frames.map(|f| f as usize * self.channels)
    }
}

/// Neuron activation functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Activation {
    /// 1 / (1 + e^−x)
    Logistic,
    /// tanh x
    Tanh,
    /// max(0, x)
    Relu,
    /// x
    Linear,
}

/// A layer of neurons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Layer {
    /// Layer name.
    pub name: String,
    /// Number of neurons (≥ 1).
    pub size: usize,
    /// Activation (ignored for an input layer).
    pub activation: Activation,
    /// For the input layer: index of the sensor whose frames feed it.
    pub from: Option<u32>,
}

/// Input or target normalisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Normalize {
    /// Raw values.
    None,
    /// (x − min) / (max − min) over the training set (eq. 5, eq. 6).
    MinMax,
}

/// A fully connected feed-forward network whose first layer reads a sensor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Network {
    /// Network name.
    pub name: String,
    /// Layers, input first.
    pub layers: Vec<Layer>,
    /// Input normalisation.
    pub normalize: Normalize,
}

impl Network {
    /// `165-3-1`.
    pub fn shape(&self) -> String {
        self.layers
            .iter()
            .map(|l| l.size.to_string())
            .collect::<Vec<_>>()
            .join("-")
    }
}

/// When a switch fires.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SwitchTrigger {
    /// At a time.
    At {
        /// Time, s.
        time: f64,
        /// The step at which it takes effect.
        step: u64,
    },
    /// When a network output crosses a threshold (evaluated when the network
    /// fires).
    When {
        /// Network index.
        network: u32,
        /// Layer index.
        layer: u32,
        /// Neuron index in the layer.
        neuron: u32,
        /// Comparison `output cmp threshold`.
        compare: Compare,
        /// Threshold.
        threshold: f64,
    },
}

/// Switch interactions on or off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwitchRule {
    /// Interactions affected.
    pub targets: Vec<u32>,
    /// `true` switches on.
    pub on: bool,
    /// When.
    pub trigger: SwitchTrigger,
}

/// Optimisers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Optimizer {
    /// Mini-batch gradient descent with momentum.
    Sgd {
        /// Momentum in [0, 1).
        momentum: f64,
    },
    /// Adam.
    Adam {
        /// First-moment decay.
        beta1: f64,
        /// Second-moment decay.
        beta2: f64,
    },
}

/// Loss functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Loss {
    /// Mean squared error.
    Mse,
    /// Binary cross-entropy.
    CrossEntropy,
}

/// Training settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Training {
    /// Mini-batch size (≥ 1).
    pub batch: usize,
    /// Epochs (≥ 1).
    pub epochs: usize,
    /// Optimiser.
    pub optimizer: Optimizer,
    /// Learning rate (> 0).
    pub learning_rate: f64,
    /// Loss.
    pub loss: Loss,
    /// Networks trained side by side from different initial weights (≥ 1);
    /// the one with the lowest final training loss is kept, so that one
    /// start stuck on a plateau (a constant output) does not decide.
    pub restarts: usize,
}

/// One population of an experiment: parameter definitions replaced for its runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Population {
    /// Name (the classification label).
    pub name: String,
    /// `(parameter, expression)` pairs as written.
    pub overrides: Vec<(String, String)>,
}

/// An ensemble experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Name.
    pub name: String,
    /// Total simulations.
    pub runs: usize,
    /// Runs used for training.
    pub train: usize,
    /// Runs used for validation.
    pub validate: usize,
    /// Populations; run `i` belongs to population `i mod len`.
    pub populations: Vec<Population>,
    /// Parameter the network learns.
    pub target: String,
    /// Target normalisation (eq. 6).
    pub target_normalize: Normalize,
    /// Network index.
    pub network: u32,
    /// Training settings.
    pub training: Training,
    /// How a run's physical result is read (`outcome { … }`), if declared.
    pub outcome: Option<Outcome>,
}

/// The physical outcome of a run: the labelled region of a sensor's value
/// space that the sensor's last frame lies in (the sorter: the chamber the
/// cell's centroid ends in).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Sensor read; its last recorded frame is the run's outcome.
    pub sensor: u32,
    /// Regions, each named after a population of the experiment; they do
    /// not overlap.
    pub regions: Vec<Region>,
}

/// One labelled region of an outcome: a box in the sensor's channels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Region {
    /// Name: a population of the experiment.
    pub name: String,
    /// Index of that population.
    pub population: usize,
    /// Half-open bounds `[lo, hi)` per channel of the sensor, in the
    /// sensor's SI unit; `None` leaves the channel unbounded.
    pub bounds: Vec<Option<(f64, f64)>>,
}

impl Region {
    /// Whether a frame (one value per channel) lies in the region.
    pub fn contains(&self, frame: &[f64]) -> bool {
        frame.len() == self.bounds.len()
            && self
                .bounds
                .iter()
                .zip(frame)
                .all(|(b, &v)| b.is_none_or(|(lo, hi)| lo <= v && v < hi))
    }
}

impl Outcome {
    /// The region a frame lies in, if any (regions do not overlap).
    pub fn classify(&self, frame: &[f64]) -> Option<&Region> {
        self.regions.iter().find(|r| r.contains(frame))
    }
}

/// A change of model: particles of type `from` whose property crosses the
/// threshold take type `to` (its mass, radius, frozen flag, and the kernels
/// and fixes written for its type), checked after every step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Transition {
    /// Name.
    pub name: String,
    /// Type left.
    pub from: u32,
    /// Type taken.
    pub to: u32,
    /// Property column read.
    pub property: u32,
    /// Comparison with the threshold.
    pub compare: crate::syntax::ast::Compare,
    /// Threshold, SI.
    pub threshold: f64,
    /// Bonds formed on switching, to particles of type `to` nearby.
    pub bond: Option<TransitionBond>,
}

/// Harmonic bonds a transition forms, at rest at the distance they are
/// formed at.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransitionBond {
    /// Model interaction the bonds belong to (`NAME.bond`).
    pub interaction: u32,
    /// Stiffness, N/m.
    pub k: f64,
    /// Partners closer than this are bonded, m.
    pub within: f64,
    /// Types a particle bonds to (by default the type it takes).
    pub with: Vec<u32>,
}
