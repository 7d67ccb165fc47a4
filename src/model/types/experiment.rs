//! Experiments, their outcomes, and changes of model (transitions).

use serde::{Deserialize, Serialize};

use super::*;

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
    pub compare: super::Compare,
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
