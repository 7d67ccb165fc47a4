//! Sensors: what they read and how they record it.

use serde::{Deserialize, Serialize};

use super::*;
pub use crate::potentials::quantities::Quantity;

/// What a sensor reads.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorQuantity {
    /// A declared per-particle property, in the unit of its declaration.
    Property(String),
    /// A registered quantity ([`Quantity::REGISTRY`]), SI.
    #[serde(untagged)]
    Builtin(Quantity),
}

impl SensorQuantity {
    /// The keyword after `record`: the quantity's or the property's name.
    pub fn name(&self) -> &str {
        match self {
            SensorQuantity::Builtin(q) => q.name(),
            SensorQuantity::Property(p) => p,
        }
    }

    /// Whether it is a vector (a sensor's `component` applies); a property
    /// is a scalar.
    pub fn vector(&self) -> bool {
        matches!(self, SensorQuantity::Builtin(q) if q.vector())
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
