//! Work across the ranks of a job: rank 0 hands out task indices as a
//! dynamic queue and receives each finished task's bytes; the other ranks
//! compute what they are handed, with threads of their own.
//!
//! The transport is a [`Link`] between ranks (MPI's, with the `mpi`
//! feature, in [`mpi`]; [`Mesh`], ranks as threads of one process, for the
//! tests and for checking the protocol without MPI). What a task is and
//! what its bytes mean belongs to the caller (`experiment`): a phase starts
//! with its context (the network or policy the tasks need), sent once to
//! every rank, then tasks are handed out by index.
//!
//! The protocol, per phase: rank 0 sends `Phase(context)` to every worker
//! rank; a worker asks for a task each time one of its threads is free,
//! and its ask carries the task it has just finished; rank 0 answers every
//! ask at once, with a task or with `Done` when nothing is left (or a task
//! failed, or a signal came). A worker told `Done` hands in what it still
//! computes without asking again. Rank 0 ends the phase when every worker
//! has had its `Done` and every task handed out has come back, so no
//! message of one phase can be read in the next. `Quit` ends a worker.
//!
//! Every wait polls with a short sleep rather than blocking in the MPI
//! library, whose blocking calls spin a core: on a node where every core
//! simulates, a waiting rank must not take one.

mod mesh;
mod message;
#[cfg(feature = "mpi")]
pub mod mpi;
mod root;
mod worker;

use std::time::Duration;

pub use mesh::Mesh;
pub use message::{Finished, ToRoot, ToWorker};
pub use root::serve;
pub use worker::{work, Task};

/// Messages between the ranks of a job, as bytes. Sends to one rank arrive
/// in the order they were made; a send may wait until the receiver takes
/// the message.
pub trait Link: Send + Sync + std::fmt::Debug {
    /// This process's rank, 0 … size − 1.
    fn rank(&self) -> usize;
    /// Ranks in the job.
    fn size(&self) -> usize;
    /// Send `bytes` to rank `to`.
    fn send(&self, to: usize, bytes: &[u8]);
    /// A message from any rank, if one is waiting: (its sender, its bytes).
    fn try_recv(&self) -> Option<(usize, Vec<u8>)>;
}

/// How long a waiting rank sleeps between two looks at its messages: short
/// against a run (about a second), long enough for the core to be free.
const POLL: Duration = Duration::from_micros(200);

/// Wait for the next message (see [`POLL`]).
pub fn recv(link: &dyn Link) -> (usize, Vec<u8>) {
    loop {
        if let Some(m) = link.try_recv() {
            return m;
        }
        std::thread::sleep(POLL);
    }
}

/// Tell every worker rank to end (rank 0, once the job is over, however it
/// ended).
pub fn quit(link: &dyn Link) {
    for r in 1..link.size() {
        link.send(r, &ToWorker::Quit.encode());
    }
}
