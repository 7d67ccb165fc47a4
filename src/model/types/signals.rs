//! Sensors: what they read and how they record it.

use serde::{Deserialize, Serialize};

use super::*;
pub use crate::potentials::quantities::collective::{Collective, Operands};
pub use crate::potentials::quantities::Quantity;

/// What a sensor reads.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorQuantity {
    /// A declared per-particle property, in the unit of its declaration.
    Property(String),
    /// A declared field (`field c = …`), read at each particle's position.
    Field(String),
    /// A registered quantity ([`Quantity::REGISTRY`]), SI.
    #[serde(untagged)]
    Builtin(Quantity),
    /// A registered quantity of many particles at once
    /// ([`Collective::REGISTRY`]), SI.
    #[serde(untagged)]
    Collective(Collective),
}

impl SensorQuantity {
    /// The keyword after `record`: the quantity's or the property's name.
    pub fn name(&self) -> &str {
        match self {
            SensorQuantity::Builtin(q) => q.name(),
            SensorQuantity::Collective(q) => q.name(),
            SensorQuantity::Property(p) | SensorQuantity::Field(p) => p,
        }
    }

    /// Whether it is a vector (a sensor's `component` applies); a property
    /// is a scalar.
    pub fn vector(&self) -> bool {
        match self {
            SensorQuantity::Builtin(q) => q.vector(),
            SensorQuantity::Collective(q) => q.vector(),
            SensorQuantity::Property(_) | SensorQuantity::Field(_) => false,
        }
    }

    /// The collective quantity, if it is one.
    pub fn collective(&self) -> Option<Collective> {
        match self {
            SensorQuantity::Collective(q) => Some(*q),
            _ => None,
        }
    }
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
    /// Particles read, in channel order (for a collective quantity, the
    /// selection `of` when it reads one, else empty).
    pub of: Vec<u32>,
    /// For a collective quantity of two selections (`distance`): the
    /// particles of `from` and of `to`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub from: Vec<u32>,
    /// See `from`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub to: Vec<u32>,
    /// For a quantity of interactions (`potential_energy`): the model
    /// interactions read, in channel order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub interactions: Vec<u32>,
    /// For a quantity of the box in 2-D (`pressure`): the thickness of the
    /// slab its volume is the area times, m (`None`: per area).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness: Option<f64>,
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

    /// Whether a frame is one value or one vector, not one per particle or
    /// interaction: reduced, of one particle, or a collective quantity
    /// other than one per interaction.
    pub fn one_point(&self) -> bool {
        match self.quantity.collective() {
            Some(q) if q.operands() == Operands::Interactions => {
                self.reduce != Reduce::None || self.interactions.len() == 1
            }
            Some(_) => true,
            None => self.reduce != Reduce::None || self.of.len() == 1,
        }
    }

    /// What it reads, for summaries: `12 particles`, `3 interactions`,
    /// `the box`, `2 and 1 particles` (`from` and `to`).
    pub fn reads(&self) -> String {
        let many = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
        match self.quantity.collective().map(Collective::operands) {
            None | Some(Operands::Of) => many(self.of.len(), "particle"),
            Some(Operands::FromTo) => format!(
                "{} and {}",
                self.from.len(),
                many(self.to.len(), "particle")
            ),
            Some(Operands::Interactions) => many(self.interactions.len(), "interaction"),
            Some(Operands::Box) => "the box".into(),
            Some(Operands::System) => "the system".into(),
        }
    }
}

/// A scalar field over the scene's coordinates and the time
/// (`field c = c0 * exp(-(x^2 + y^2) / L^2)`): what a sensor `record c`
/// reads at each of its particles' positions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Field {
    /// Its name, which `record` names.
    pub name: String,
    /// Its dimension.
    pub dimension: Dimension,
    /// Its value, SI, of the coordinates (m, as the particles' positions
    /// are stored) and the time `t` (s).
    pub value: LiveExpr,
}
