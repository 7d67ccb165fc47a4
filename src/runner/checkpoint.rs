//! The checkpoint file of `dmp run --checkpoint-every` (`OUT/checkpoint.json`)
//! and what `--restart FILE` checks before it continues from one.
//!
//! A checkpoint is written atomically (a temporary name, then renamed), so
//! the file in place is always a whole one, of the last checkpoint step.
//! It holds what made the run (the provenance: dmp version, scene hash,
//! seed, `--set` overrides; the run index and population), the engine's
//! [`Snapshot`], where the trajectory files were, and the initial energies
//! the summary reports. JSON with every float that could be non-finite as
//! its bit pattern; the others are written so that they read back exactly.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::engine::checkpoint::Snapshot;
use crate::engine::Energies;
use crate::io::atomic;
use crate::io::trajectory::TrajectoryMark;
use crate::model::Model;
use crate::provenance::Provenance;

/// The file name, in the output folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

/// The layout of the file; a checkpoint of another layout is refused.
pub const CHECKPOINT_FORMAT: u32 = 1;

/// A run between two steps, as written to [`CHECKPOINT_FILE`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`CHECKPOINT_FORMAT`] when written.
    pub format: u32,
    /// What made the run.
    pub provenance: Provenance,
    /// `--run-index`, if given.
    pub run_index: Option<u64>,
    /// `--population`, if given.
    pub population: Option<String>,
    /// The energies at step 0, J (the summary's `energy_initial`).
    pub energy_initial: Energies,
    /// The trajectory files' position (`None`: the run wrote none).
    pub trajectory: Option<TrajectoryMark>,
    /// The engine's state.
    pub engine: Snapshot,
}

/// A checkpoint that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// It cannot be read, or is not a checkpoint.
    #[error("cannot read the checkpoint {path}: {why}")]
    Unreadable {
        /// The file.
        path: String,
        /// The OS or JSON error.
        why: String,
    },
    /// It was made by another run.
    #[error("the checkpoint {path} is of another run: {why}")]
    OtherRun {
        /// The file.
        path: String,
        /// What differs.
        why: String,
    },
}

impl Checkpoint {
    /// Read a checkpoint file.
    pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
        let unreadable = |why: String| CheckpointError::Unreadable {
            path: path.display().to_string(),
            why,
        };
        let bytes = std::fs::read(path).map_err(|e| unreadable(e.to_string()))?;
        let c: Checkpoint =
            serde_json::from_slice(&bytes).map_err(|e| unreadable(e.to_string()))?;
        if c.format != CHECKPOINT_FORMAT {
            return Err(unreadable(format!(
                "its format is {} (this dmp reads {CHECKPOINT_FORMAT})",
                c.format
            )));
        }
        Ok(c)
    }

    /// Write it into `out` atomically.
    pub fn write(&self, out: &Path) -> std::io::Result<()> {
        let json = serde_json::to_vec(self).map_err(std::io::Error::other)?;
        atomic::write(&out.join(CHECKPOINT_FILE), &json)
    }

    /// Refuse a checkpoint of another run than the one `provenance` and
    /// `model` (its realization) describe: another scene text, other
    /// overrides, seed, run index or population, or another dmp.
    pub fn check(
        &self,
        path: &Path,
        provenance: &Provenance,
        model: &Model,
    ) -> Result<(), CheckpointError> {
        let other = |why: String| CheckpointError::OtherRun {
            path: path.display().to_string(),
            why,
        };
        if let Some(why) = provenance.difference(&self.provenance) {
            return Err(other(why));
        }
        let r = &model.realization;
        if self.run_index != r.run_index {
            return Err(other(format!(
                "it was made with run index {:?} (now {:?})",
                self.run_index, r.run_index
            )));
        }
        if self.population != r.population {
            return Err(other(format!(
                "it was made with population {:?} (now {:?})",
                self.population, r.population
            )));
        }
        Ok(())
    }
}
