//! Outputs of a run: trajectories (extended XYZ, LAMMPS dump, VTK), signals
//! (CSV, NumPy), networks and the folder lock. Every file is written
//! atomically (to a temporary name, then renamed) so that an interrupted
//! run never leaves a truncated file behind.

pub mod atomic;
pub mod csv;
pub mod dump;
pub mod frame;
pub mod images;
pub mod lock;
pub mod names;
pub mod network;
pub mod npy;
pub mod safetensors;
pub mod text;
pub mod trajectory;
pub mod vtu;
pub mod writer;
pub mod xyz;
