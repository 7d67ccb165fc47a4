//! What `summary.json` of a run says: how it ended, the final state of the
//! mobile particles, the switches that fired and the outcome.

use serde::Serialize;

use crate::engine::{Energies, Stats};
use crate::provenance::Provenance;

/// Statistics of the final state of the mobile particles.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FinalState {
    /// Mobile particles.
    pub mobile: usize,
    /// Mean position, m.
    pub centroid: [f64; 3],
    /// Root-mean-square speed, m/s.
    pub rms_speed: f64,
    /// Lower corner of their bounding box, m.
    pub min: [f64; 3],
    /// Upper corner, m.
    pub max: [f64; 3],
}

/// What `summary.json` holds.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// `ok`, `failed` or `interrupted`.
    pub status: &'static str,
    /// Why the run stopped early.
    pub error: Option<String>,
    /// What to try.
    pub hint: Option<String>,
    /// What the run was made from.
    pub provenance: Provenance,
    /// Scene name.
    pub scene: String,
    /// Hash of the scene's source.
    pub hash: String,
    /// Seed used.
    pub seed: u64,
    /// Run index, if sampled.
    pub run_index: Option<u64>,
    /// Population, if any.
    pub population: Option<String>,
    /// Particles.
    pub particles: usize,
    /// Steps asked for.
    pub steps_planned: u64,
    /// Steps done.
    pub steps_done: u64,
    /// The `stop when` condition that ended the run before its last step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_by: Option<String>,
    /// Time step, s.
    pub timestep: f64,
    /// Simulated time reached, s.
    pub time: f64,
    /// Wall-clock time of the time loop, s.
    pub wall_seconds: f64,
    /// Particle-steps per second of wall time.
    pub particle_steps_per_second: f64,
    /// Threads.
    pub threads: usize,
    /// Energies at the start, J.
    pub energy_initial: Energies,
    /// Energies at the end, J.
    pub energy_final: Energies,
    /// The final state.
    pub final_state: FinalState,
    /// Engine counters.
    pub stats: Stats,
    /// Signals written: name → frames.
    pub signals: Vec<(String, usize)>,
    /// Switches waiting for a network output (they do not fire without one).
    pub network_switches: usize,
    /// Each attached network: name, the step it fired at, its output layer.
    pub network_outputs: Vec<(String, Option<u64>, Vec<f64>)>,
    /// The switches the networks' outputs turned, in the order the
    /// networks fired (absent when none did).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub switches_fired: Vec<SwitchFired>,
    /// Where the run ended, when the scene's experiment declares an
    /// `outcome` (the sorter: the chamber the cell is in).
    pub outcome: Option<OutcomeSummary>,
}

/// A switch that a network's output turned: `switch TARGET on|off when
/// NET.LAYER[i] cmp x` whose condition held when the network fired.
#[derive(Debug, Clone, Serialize)]
pub struct SwitchFired {
    /// The network whose output decided.
    pub network: String,
    /// The step the network fired at; the switch acts from the next force
    /// evaluation on.
    pub step: u64,
    /// The condition as the model holds it, e.g. `classifier.output < 0.5`.
    pub condition: String,
    /// The interactions switched, by name.
    pub targets: Vec<String>,
    /// Switched on (`true`) or off.
    pub on: bool,
}

/// The experiment's outcome as one run reached it.
#[derive(Debug, Clone, Serialize)]
pub struct OutcomeSummary {
    /// The sensor read.
    pub sensor: String,
    /// Its last recorded frame.
    pub last_frame: Vec<f64>,
    /// The region that frame lies in; `None` for none (or no frame).
    pub region: Option<String>,
}
