//! `stop when`: after every step's sensors and networks, each condition is
//! read; one that has held for its number of steps in a row ends the run.

use crate::model::{Model, StopCondition, StopRule};

use super::network::WiredNetwork;
use super::sensors::Recorder;

/// Why a run ended before its last step.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stopped {
    /// The condition, as written.
    pub text: String,
    /// The step at which it had held long enough.
    pub step: u64,
}

/// What a checkpoint keeps of the stop conditions: how long each has held,
/// and whether one ended the run.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Saved {
    held: Vec<u64>,
    stopped: Option<Stopped>,
}

/// The scene's stop conditions and how long each has held.
#[derive(Debug, Clone, Default)]
pub struct Stops {
    rules: Vec<StopRule>,
    /// Steps in a row each has held.
    held: Vec<u64>,
    stack: Vec<f64>,
    /// The latest frame of a `decided` condition's sensor.
    frame: Vec<f64>,
    /// Set once a condition ends the run.
    pub stopped: Option<Stopped>,
}

impl Stops {
    /// The counters, for a checkpoint.
    pub fn save(&self) -> Saved {
        Saved {
            held: self.held.clone(),
            stopped: self.stopped.clone(),
        }
    }

    /// Put back saved counters.
    pub fn restore(&mut self, s: Saved) -> Result<(), super::checkpoint::CheckpointError> {
        if s.held.len() != self.held.len() {
            return Err(super::checkpoint::CheckpointError::Shape {
                what: "stop conditions",
                saved: s.held.len(),
                now: self.held.len(),
            });
        }
        self.held = s.held;
        self.stopped = s.stopped;
        Ok(())
    }

    /// The model's conditions.
    pub fn new(model: &Model) -> Stops {
        let depth = model
            .stops
            .iter()
            .map(|s| s.condition.depth())
            .max()
            .unwrap_or(0);
        let channels = model
            .stops
            .iter()
            .filter_map(|s| match &s.condition {
                StopCondition::Decided { sensor, .. } => {
                    Some(model.sensors[*sensor as usize].channels)
                }
                StopCondition::Compare { .. } => None,
            })
            .max()
            .unwrap_or(0);
        Stops {
            rules: model.stops.clone(),
            held: vec![0; model.stops.len()],
            stack: Vec::with_capacity(depth),
            frame: Vec::with_capacity(channels),
            stopped: None,
        }
    }

    /// Read every condition at `step` (time `time`); a condition whose
    /// sides cannot be read yet (a sensor without frames, a network that
    /// has not fired) does not hold. Allocates nothing.
    pub fn check(
        &mut self,
        time: f64,
        step: u64,
        networks: &[WiredNetwork],
        recorders: &[Recorder],
    ) {
        if self.rules.is_empty() || self.stopped.is_some() {
            return;
        }
        let neuron = |net: u32, layer: u32, k: u32| {
            networks
                .iter()
                .find(|w| w.index == net as usize)
                .and_then(|w| w.neuron(layer as usize, k as usize))
        };
        let sensor = |s: u32, c: u32| recorders[s as usize].latest(c as usize);
        for (k, r) in self.rules.iter().enumerate() {
            let holds = match &r.condition {
                StopCondition::Compare { lhs, compare, rhs } => {
                    let l = lhs.eval(time, neuron, sensor, &mut self.stack);
                    let rhs = rhs.eval(time, neuron, sensor, &mut self.stack);
                    matches!((l, rhs), (Some(a), Some(b)) if compare.holds(a, b))
                }
                StopCondition::Decided {
                    sensor: s, regions, ..
                } => {
                    let rec = &recorders[*s as usize];
                    self.frame.clear();
                    let mut c = 0;
                    while let Some(v) = rec.latest(c) {
                        if self.frame.len() == self.frame.capacity() {
                            break;
                        }
                        self.frame.push(v);
                        c += 1;
                    }
                    regions.iter().any(|g| g.contains(&self.frame))
                }
            };
            if !holds {
                self.held[k] = 0;
                continue;
            }
            if self.held[k] >= r.hold_steps {
                self.stopped = Some(Stopped {
                    text: r.text.clone(),
                    step,
                });
                return;
            }
            self.held[k] += 1;
        }
    }
}
