//! dmp: deep multiphysics.
//!
//! A declarative scene language in which particles and neurons are the same
//! kind of thing, and the tools that check and run its scenes.
//!
//! Data flows one way: `grammar/dmp.pest` → [`syntax`] (pest → AST with
//! spans) → [`model`] (typed, resolved, unit-checked) → the engine. Errors at
//! any stage are [`diagnostics::Diagnostic`]s that point at the source.

#![warn(missing_docs)]
// Numeric code: `!(x <= y)` is how a comparison also refuses NaN, and index
// loops over x/y/z components read as the formulas they implement.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod cli;
pub mod cluster;
pub mod diagnostics;
pub mod engine;
pub mod experiment;
pub mod figures;
pub mod interop;
pub mod interrupt;
pub mod io;
pub mod limit;
pub mod model;
pub mod neural;
pub mod potentials;
pub mod provenance;
pub mod runner;
pub mod source;
pub mod syntax;
pub mod units;
