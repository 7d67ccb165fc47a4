//! Sensors: what they read and how they record it.

use serde::{Deserialize, Serialize};

use super::*;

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
