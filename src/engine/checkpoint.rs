//! A run's state between two steps, to continue it later bit for bit
//! (`dmp run --checkpoint-every`, `--restart`).
//!
//! A [`Snapshot`] holds only what the time loop changes; everything the
//! engine compiles from the model (forces, topology, schedules, the
//! recorders' sensors, the networks' weights) is made again by
//! [`Simulation::new`] and [`Simulation::attach`], and [`Simulation::restore`]
//! then writes the snapshot over it. Field by field of [`Simulation`]:
//!
//! - saved: the particle state (every array, forces and tether forces
//!   included: the next step's first half kicks with them), the positions
//!   at the start of the step (`old`, read by property rates), the step,
//!   the acting interactions and the next scheduled switch, the energies
//!   and whether they are fresh, the counters, the pending neighbour-list
//!   rebuild, the neighbour list itself and its reference positions (so it
//!   is rebuilt at the same steps and the pair sums keep their order), the
//!   SHAKE multipliers of the last three steps (its warm start), the
//!   recorders' frames and running means, the networks' activations,
//!   fires and held switches and an acting policy's draws, episode and
//!   track, the drives' values (written into their terms again), the stop
//!   conditions' counters and the blow-up guard's worst move;
//! - made again: the box (fixed), the compiled forces and pair topology
//!   (fixed but for drives, rewritten from their saved values, and for
//!   transitions, whose edits are saved as their results: `retyped.rs`),
//!   the switch schedule, the integrator's mobilities (a function of the
//!   acting interactions and the baths, recomputed), the Langevin baths
//!   (their noise is a pure function of the step, `noise.rs`; their
//!   members follow transitions and are saved), holds (the same),
//!   interaction names and particle paths;
//! - scratch, not saved: the cell lists, the force tallies, the SHAKE
//!   factor (rebuilt from `old`, which is what the cached one is), the
//!   networks' input buffers, the evaluation stacks.
//!
//! Floats that may be NaN or infinite (property columns, sensor values,
//! drive values before their first) are kept as their bit patterns
//! ([`bits`]): JSON has neither, and a restart must give back every bit.

use serde::{Deserialize, Serialize};

use super::{drives, neighbors, network, rigid, sensors, state::State, stops, Energies, Stats};
use super::{Simulation, V3};

mod retyped;

/// Why a snapshot cannot be taken or restored.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// The snapshot was made of another system.
    #[error("the checkpoint holds {saved} {what}, this run has {now}")]
    Shape {
        /// What is counted.
        what: &'static str,
        /// In the checkpoint.
        saved: usize,
        /// In the run.
        now: usize,
    },
    /// A drive's saved value is refused by its potential.
    #[error("the checkpoint's drive values cannot be applied: {0}")]
    Drive(#[from] super::EngineError),
}

/// Everything the time loop changes, between two steps.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Snapshot {
    /// Steps done.
    pub step: u64,
    state: State,
    old: Vec<V3>,
    active: Vec<bool>,
    next_switch: usize,
    rebuild: bool,
    potential: Energies,
    energy_fresh: bool,
    stats: Stats,
    neighbors: neighbors::Saved,
    rigid: rigid::Saved,
    recorders: Vec<sensors::Saved>,
    networks: Vec<network::Saved>,
    drives: drives::Saved,
    stops: stops::Saved,
    /// The guard's worst move, bits.
    guard_worst: Option<u64>,
    /// What transitions changed in the compiled interactions.
    retyped: retyped::Retyped,
}

/// That a saved list has the length the run's has.
pub(super) fn same(what: &'static str, saved: usize, now: usize) -> Result<(), CheckpointError> {
    if saved == now {
        Ok(())
    } else {
        Err(CheckpointError::Shape { what, saved, now })
    }
}

impl Simulation {
    /// The state between this step and the next.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            step: self.step,
            state: self.state.clone(),
            old: self.old.clone(),
            active: self.active.clone(),
            next_switch: self.next_switch,
            rebuild: self.rebuild,
            potential: self.potential,
            energy_fresh: self.energy_fresh,
            stats: self.stats,
            neighbors: self.nl.save(),
            rigid: self.rigid.save(),
            recorders: self.recorders.iter().map(sensors::Recorder::save).collect(),
            networks: self
                .networks
                .iter()
                .map(network::WiredNetwork::save)
                .collect(),
            drives: self.drives.save(),
            stops: self.stops.save(),
            guard_worst: self.step_guard.as_ref().map(|g| g.worst.to_bits()),
            retyped: self.save_retyped(),
        }
    }

    /// Continue from `s`, a snapshot of a run of the same model with the
    /// same networks attached: afterwards the run is where the snapshot's
    /// was, and steps as it would have.
    pub fn restore(&mut self, s: Snapshot) -> Result<(), CheckpointError> {
        let n = self.state.len();
        same("particles", s.state.len(), n)?;
        same("old positions", s.old.len(), n)?;
        same("interactions", s.active.len(), self.active.len())?;
        same("sensors", s.recorders.len(), self.recorders.len())?;
        same("attached networks", s.networks.len(), self.networks.len())?;
        same("neighbour-list rows", s.neighbors.rows(), n)?;
        self.step = s.step;
        self.state = s.state;
        self.old = s.old;
        self.active = s.active;
        self.next_switch = s.next_switch.min(self.schedule.len());
        self.rebuild = s.rebuild;
        self.potential = s.potential;
        self.energy_fresh = s.energy_fresh;
        self.stats = s.stats;
        // Before the mobilities, which read the baths' and fixes' members.
        self.restore_retyped(s.retyped)?;
        // The mobilities follow the acting interactions, as after a switch.
        self.integrator.switched(
            &self.state,
            &self.forces,
            &self.baths,
            &self.active,
            self.step,
        )?;
        self.integrator.retyped(&self.state);
        self.nl.restore(s.neighbors);
        self.rigid.restore(s.rigid)?;
        for (r, saved) in self.recorders.iter_mut().zip(s.recorders) {
            r.restore(saved)?;
        }
        for (w, saved) in self.networks.iter_mut().zip(s.networks) {
            w.restore(saved)?;
        }
        self.drives.restore(s.drives, self.step, &mut self.forces)?;
        self.stops.restore(s.stops)?;
        if let (Some(g), Some(w)) = (self.step_guard.as_mut(), s.guard_worst) {
            g.worst = f64::from_bits(w);
        }
        Ok(())
    }
}

/// Floats as their bit patterns, for serde (`#[serde(with = "bits")]` on a
/// `Vec<f64>`, [`bits::columns`] on a `Vec<Vec<f64>>`).
pub mod bits {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Bit patterns of `x`.
    pub fn of(x: &[f64]) -> Vec<u64> {
        x.iter().map(|v| v.to_bits()).collect()
    }

    /// The floats of bit patterns `b`.
    pub fn back(b: &[u64]) -> Vec<f64> {
        b.iter().map(|&v| f64::from_bits(v)).collect()
    }

    /// Serialize a `Vec<f64>` as bit patterns.
    pub fn serialize<S: Serializer>(x: &[f64], s: S) -> Result<S::Ok, S::Error> {
        of(x).serialize(s)
    }

    /// Deserialize a `Vec<f64>` from bit patterns.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Ok(back(&Vec::<u64>::deserialize(d)?))
    }

    /// The same for columns, `Vec<Vec<f64>>`.
    pub mod columns {
        use super::*;

        /// Serialize columns as bit patterns.
        pub fn serialize<S: Serializer>(x: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
            x.iter().map(|c| of(c)).collect::<Vec<_>>().serialize(s)
        }

        /// Deserialize columns from bit patterns.
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<f64>>, D::Error> {
            Ok(Vec::<Vec<u64>>::deserialize(d)?
                .iter()
                .map(|c| back(c))
                .collect())
        }
    }
}
