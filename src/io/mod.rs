//! Outputs of a run: trajectories, signals and summaries, all written
//! atomically (to a temporary name, then renamed) so that an interrupted run
//! never leaves a truncated file behind.

pub mod atomic;
pub mod csv;
pub mod lock;
pub mod network;
pub mod xyz;
