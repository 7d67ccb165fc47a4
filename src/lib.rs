//! dmp: deep multiphysics.
//!
//! A declarative scene language in which particles and neurons are the same
//! kind of thing, and the tools that check and run its scenes.
//!
//! Data flows one way: `grammar/dmp.pest` → [`syntax`] (pest → AST with
//! spans) → [`model`] (typed, resolved, unit-checked) → the engine. Errors at
//! any stage are [`diagnostics::Diagnostic`]s that point at the source.

#![warn(missing_docs)]

pub mod cli;
pub mod diagnostics;
pub mod engine;
pub mod io;
pub mod model;
pub mod runner;
pub mod syntax;
pub mod units;
