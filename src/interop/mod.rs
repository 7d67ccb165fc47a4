//! Interoperability with other simulation tools: scenes read from their
//! inputs and written as their inputs.
//!
//! Above the model (it builds and reads models) and below the command line;
//! nothing in the engine depends on it.

pub mod lammps;
