//! How `dmp ensemble` joins an MPI job (`mpirun`, `srun`): rank 0 runs the
//! experiment and the other ranks serve it ([`crate::experiment::ranks`]).
//! Without the `mpi` feature, a launch on several ranks is refused, since
//! every rank would run the whole experiment into the same folder.

use std::sync::Arc;

use crate::cluster::Link;

/// The ranks the launcher started, as its environment says (OpenMPI's
/// `OMPI_COMM_WORLD_SIZE`, the PMI of MPICH and Slurm's `srun`); `None`
/// when not launched on several. `DMP_MPI=1` forces a start of MPI,
/// `DMP_MPI=0` ignores the launcher.
pub fn launched_ranks() -> Option<usize> {
    match std::env::var("DMP_MPI").ok().as_deref() {
        Some("0") => return None,
        Some("1") => return Some(0),
        _ => {}
    }
    ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"]
        .iter()
        .filter_map(|v| std::env::var(v).ok()?.parse::<usize>().ok())
        .find(|&n| n > 1)
}

/// This process in a job: alone, or one rank of several.
pub enum Job {
    /// No other rank.
    Alone,
    /// Rank `link.rank()` of an MPI job; MPI ends when this is dropped.
    #[cfg(feature = "mpi")]
    Mpi {
        /// The job's link.
        link: Arc<crate::cluster::mpi::MpiLink>,
        /// Keeps MPI initialised.
        _universe: crate::cluster::mpi::Universe,
    },
}

impl Job {
    /// Join the job the launcher started, if any; an error says why it
    /// cannot be joined.
    pub fn join() -> Result<Job, String> {
        let Some(_ranks) = launched_ranks() else {
            return Ok(Job::Alone);
        };
        #[cfg(feature = "mpi")]
        {
            let universe = crate::cluster::mpi::Universe::init().map_err(|e| e.to_string())?;
            Ok(Job::Mpi {
                link: universe.link(),
                _universe: universe,
            })
        }
        #[cfg(not(feature = "mpi"))]
        Err(format!(
            "launched {}, but this dmp was built without MPI; build it with `cargo build --release --features mpi` (needs an MPI library and libclang), or run one process",
            if _ranks > 1 {
                format!("as one of {_ranks} ranks")
            } else {
                "with DMP_MPI=1".to_string()
            }
        ))
    }

    /// The link to the other ranks, if there are any.
    pub fn link(&self) -> Option<Arc<dyn Link>> {
        match self {
            Job::Alone => None,
            #[cfg(feature = "mpi")]
            Job::Mpi { link, .. } => (link.size() > 1).then(|| link.clone() as Arc<dyn Link>),
        }
    }
}

/// Rank 0's promise that the other ranks end: `Quit` is sent to them when
/// this is dropped, however rank 0's work ended.
pub struct Release(pub Option<Arc<dyn Link>>);

impl Drop for Release {
    fn drop(&mut self) {
        if let Some(l) = self.0.take() {
            crate::cluster::quit(l.as_ref());
        }
    }
}
