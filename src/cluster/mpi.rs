//! The [`Link`] of an MPI job (feature `mpi`): `MPI_COMM_WORLD`, messages of
//! bytes, read by probing.

use std::sync::{Arc, Mutex};

use mpi::point_to_point::{Destination, MatchedReceiveVec, Source};
use mpi::topology::{Communicator, SimpleCommunicator};
use mpi::Threading;

use super::Link;

/// MPI, initialised for this process; finalised when dropped (keep it
/// alive until every rank is done).
pub struct Universe {
    _universe: mpi::environment::Universe,
    link: Arc<MpiLink>,
}

/// `MPI_COMM_WORLD` as a [`Link`]. Calls into MPI are made one at a time
/// (the library is initialised for `MPI_THREAD_SERIALIZED`), whichever
/// thread makes them.
#[derive(Debug)]
pub struct MpiLink {
    rank: usize,
    size: usize,
    serial: Mutex<()>,
}

/// Why MPI cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum MpiError {
    /// `MPI_Init_thread` was already called, or failed.
    #[error("MPI could not be initialised")]
    Init,
    /// The library cannot be called from more than one thread.
    #[error("the MPI library gives thread support {0:?}; dmp needs at least `Serialized` (calls from any thread, one at a time)")]
    Threads(Threading),
}

impl Universe {
    /// Initialise MPI.
    pub fn init() -> Result<Universe, MpiError> {
        let (universe, threading) =
            mpi::initialize_with_threading(Threading::Serialized).ok_or(MpiError::Init)?;
        if threading < Threading::Serialized {
            return Err(MpiError::Threads(threading));
        }
        let world = universe.world();
        let link = Arc::new(MpiLink {
            rank: world.rank() as usize,
            size: world.size() as usize,
            serial: Mutex::new(()),
        });
        Ok(Universe {
            _universe: universe,
            link,
        })
    }

    /// The job's link.
    pub fn link(&self) -> Arc<MpiLink> {
        self.link.clone()
    }
}

impl Link for MpiLink {
    fn rank(&self) -> usize {
        self.rank
    }

    fn size(&self) -> usize {
        self.size
    }

    fn send(&self, to: usize, bytes: &[u8]) {
        let _one = self.serial.lock().unwrap_or_else(|p| p.into_inner());
        SimpleCommunicator::world()
            .process_at_rank(to as i32)
            .send(bytes);
    }

    fn try_recv(&self) -> Option<(usize, Vec<u8>)> {
        let _one = self.serial.lock().unwrap_or_else(|p| p.into_inner());
        let (msg, status) = SimpleCommunicator::world()
            .any_process()
            .immediate_matched_probe()?;
        let from = status.source_rank() as usize;
        let (bytes, _) = (msg, status).matched_receive_vec::<u8>();
        Some((from, bytes))
    }
}
