//! LAMMPS: `dmp import lammps` (a data file and an input script → a scene)
//! and `dmp export lammps` (a scene → `data.lammps` and `in.lammps`).
//!
//! - [`data`]: the data file, read and written;
//! - [`input`]: the input script: commands, `variable`s, `include`, `if`;
//! - [`units`]: the unit styles and their factors to SI;
//! - [`import`]: what the data file and the commands say, as a scene;
//! - [`export`]: a model as LAMMPS input, refusing what LAMMPS cannot run
//!   as dmp does.
//!
//! A style mapping is one function in each direction: `import`'s
//! `pairs::pair_block` (and `topology::bond`, `angle` and `dihedral`; the
//! fixes in `fixes.rs`) read a LAMMPS style's coefficients into a dmp
//! block, and `export`'s `coeffs::pair_coeffs` (and its bond, angle and
//! dihedral siblings; the fixes in `fixes.rs`) write a registry entry's
//! parameters as a LAMMPS style's coefficients. See `ARCHITECTURE.md`.

pub mod data;
pub mod export;
pub mod import;
pub mod input;
pub mod units;

/// A problem with a LAMMPS input (or an output that cannot be written).
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum LammpsError {
    /// A file that cannot be read.
    #[error("cannot read {path}: {source}")]
    #[diagnostic(code(dmp::lammps::io))]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// A line of a data file or input script that cannot be read.
    #[error("{file}:{line}: {message}")]
    #[diagnostic(code(dmp::lammps::input))]
    Input {
        /// The file.
        file: String,
        /// Its line, from 1.
        line: usize,
        /// What is wrong.
        message: String,
        /// How to fix it.
        #[help]
        help: Option<String>,
    },
    /// Something the command needs that the inputs do not give (the scales
    /// of `units lj`, …).
    #[error("{message}")]
    #[diagnostic(code(dmp::lammps::usage))]
    Usage {
        /// What is missing.
        message: String,
        /// How to give it.
        #[help]
        help: Option<String>,
    },
}

/// A number as the shortest text that reads back to the same `f64` (what
/// LAMMPS's and dmp's parsers take: `1e-6`, `0.5`, `-3.0`).
pub fn num(x: f64) -> String {
    if x == 0.0 {
        // No `-0.0` in the files.
        return "0".into();
    }
    let s = format!("{x:?}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}
