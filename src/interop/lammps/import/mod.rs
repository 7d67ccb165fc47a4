//! `dmp import lammps`: a LAMMPS data file and input script as a scene.
//!
//! The script's commands are run in order against a LAMMPS-like state (the
//! data file is read at `read_data`); each `run` takes a snapshot, and the
//! scene is the setup of the last one (with the data file's atoms, moved by
//! any `displace_atoms`). Numbers are converted to SI with the script's
//! `units` ([`super::units`]) and written with the shortest text that reads
//! back to the same `f64`, so an `si` model comes in bit for bit.
//!
//! | LAMMPS | dmp |
//! |---|---|
//! | `pair_style soft` / `lj/cut` / `morse` / `yukawa` / `gauss` and their `pair_coeff`s (wildcards, mixing of unset pairs) | `pair soft` / `lj` / `morse` / `yukawa` / `gauss`, one kernel per set of type pairs with equal coefficients |
//! | `neigh_modify exclude type I J` | `exclude types (I, J)` on a kernel over a set of types that holds the pair, else the pair left out of every kernel |
//! | `special_bonds lj 0 · ·` / `· 0 ·` | `exclude bonded` / `exclude angles` |
//! | `bond_style harmonic` (K = k/2) / `fene` | `bond harmonic` / `bond fene`, `along` chains |
//! | `angle_style harmonic` / `cosine` / `charmm` without Urey–Bradley | `angle harmonic` with `sin_floor 1e-3` (LAMMPS's convention) / `angle cosine` θ0 = 180° |
//! | `dihedral_style charmm` / `harmonic` | `dihedral cosine` |
//! | atoms in no integrating fix, `fix setforce 0 0 0` on atoms at rest, `fix freeze` | `frozen` types, or `fix freeze` |
//! | `fix spring/self` / `spring tether K x y z 0` of one atom / `viscous` / `addforce` / `gravity … vector` / `langevin` / `wall/reflect` | `fix tether` / `fix tether { anchor … }` / `drag` / `force` / `accel` / `langevin` / `reflect` axes |
//! | `units`, `dimension`, `boundary`, `timestep`, `neighbor`, `run`, `mass`, `velocity … set`, `displace_atoms … move`, `group` (type, id, molecule, union, subtract, intersect) | the scene block, types, velocities, positions, groups |
//!
//! Everything else that has an effect on the trajectory is listed, with
//! its file and line, as not mapped; outputs and performance settings as
//! ignored. Both lists head the scene as comments.
//!
//! Here the options, the [`Imported`] scene, the tables of command and fix
//! styles, the state the commands build and [`import`]. The commands are
//! run in `commands.rs` and `atoms.rs`; the scene is written by the stages
//! of `scene.rs`'s `SceneWriter`, in `types.rs` (which atoms move, the
//! types), `pairs.rs` (pair styles and kernels), `topology.rs` (exclusions,
//! bond, angle and dihedral styles, `along` chains), `fixes.rs` and
//! `scene.rs` itself (the scene block, types, particles, groups). The unit
//! tests are in `tests.rs`.

mod atoms;
mod commands;
mod fixes;
mod pairs;
mod scene;
#[cfg(test)]
mod tests;
mod topology;
mod types;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;
use std::path::PathBuf;

use super::data::{AtomStyle, DataFile};
use super::input::{Command, Script};
use super::units::{LjScale, Units};
use super::LammpsError;

/// What to import.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// The data file.
    pub data: PathBuf,
    /// The input script, if any.
    pub input: Option<PathBuf>,
    /// `-var NAME VALUE…` for the script.
    pub vars: Vec<(String, Vec<String>)>,
    /// The unit style when the script sets none (LAMMPS's default is `lj`).
    pub units: Option<String>,
    /// The scales of `units lj`.
    pub lj: Option<LjScale>,
    /// Write the angles with dmp's exact gradient instead of LAMMPS's
    /// `sin θ` floor.
    pub exact_angles: bool,
    /// The scene's name (default: the data file's, made a name).
    pub name: Option<String>,
}

/// A line the scene does not follow, with why.
#[derive(Debug, Clone, PartialEq)]
pub struct Unmapped {
    /// `file:line`.
    pub at: String,
    /// The command.
    pub text: String,
    /// Why it is not mapped.
    pub why: String,
}

/// An imported scene.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The scene's text.
    pub scene: String,
    /// Commands and data that change the trajectory and are not in the scene.
    pub unmapped: Vec<Unmapped>,
    /// Output and performance commands, which do not.
    pub ignored: Vec<Unmapped>,
    /// Atoms, bonds, angles, dihedrals imported.
    pub counts: [usize; 4],
    /// The unit style converted from.
    pub units: &'static str,
}

/// Commands that write outputs or tune performance: no effect on the
/// trajectory.
const OUTPUT: &[&str] = &[
    "thermo",
    "thermo_style",
    "thermo_modify",
    "dump",
    "dump_modify",
    "undump",
    "compute",
    "compute_modify",
    "uncompute",
    "print",
    "log",
    "echo",
    "write_data",
    "write_dump",
    "write_restart",
    "write_coeff",
    "restart",
    "shell",
    "timer",
    "processors",
    "comm_modify",
    "comm_style",
    "atom_modify",
    "newton",
    "package",
    "suffix",
    "partition",
    "balance",
    "info",
    "label",
    "reset_timestep",
    "region",
    "plugin",
    "clear",
];

/// Fix styles that only record.
const OUTPUT_FIXES: &[&str] = &[
    "ave/time",
    "ave/atom",
    "ave/chunk",
    "ave/correlate",
    "ave/histo",
    "ave/histo/weight",
    "store/state",
    "print",
    "vector",
    "halt",
    "store/force",
    "balance",
];

/// Fix styles that move atoms (velocity Verlet and its relatives).
const INTEGRATORS: &[&str] = &[
    "nve",
    "nvt",
    "npt",
    "nph",
    "nve/limit",
    "nve/noforce",
    "nve/sphere",
    "nvt/sphere",
    "rigid",
    "rigid/nve",
    "rigid/small",
    "rigid/nvt",
    "nve/asphere",
];

#[derive(Debug, Clone)]
struct Fix {
    id: String,
    group: String,
    cmd: Command,
}

#[derive(Debug, Clone)]
struct Style {
    cmd: Command,
    name: String,
    args: Vec<String>,
}

#[derive(Debug, Clone)]
struct Coeff {
    at: String,
    types: Vec<(usize, usize)>,
    args: Vec<String>,
}

#[derive(Debug, Clone, Default)]
struct State {
    units: Option<Units>,
    dimension: usize,
    boundary: [String; 3],
    atom_style: Option<AtomStyle>,
    data: Option<DataFile>,
    pair: Option<Style>,
    pair_coeffs: Vec<Coeff>,
    pair_shift: bool,
    mix: String,
    bond: Option<Style>,
    bond_coeffs: Vec<Coeff>,
    angle: Option<Style>,
    angle_coeffs: Vec<Coeff>,
    dihedral: Option<Style>,
    dihedral_coeffs: Vec<Coeff>,
    special: [f64; 3],
    special_angle: bool,
    special_cmd: Option<Command>,
    skin: Option<f64>,
    excluded: BTreeSet<(usize, usize)>,
    groups: BTreeMap<String, BTreeSet<u64>>,
    /// Groups defined as exactly one type, in order.
    type_groups: Vec<(String, usize)>,
    fixes: Vec<Fix>,
    timestep: Option<f64>,
    /// Velocities set by `velocity … set`, by atom ID (the data file's units).
    velocity: HashMap<u64, [f64; 3]>,
    run: Option<(Command, u64)>,
}

struct Importer {
    state: State,
    unmapped: Vec<Unmapped>,
    ignored: Vec<Unmapped>,
    opts: Options,
    data_path: PathBuf,
}

fn note(list: &mut Vec<Unmapped>, c: &Command, why: impl Into<String>) {
    list.push(Unmapped {
        at: c.at(),
        text: c.text(),
        why: why.into(),
    });
}

/// Whether `n` is the name of an imported atom's particle (`a123`).
fn atom_name(n: &str) -> bool {
    n.strip_prefix('a')
        .is_some_and(|d| d.parse::<u64>().is_ok())
}

/// A valid dmp name made of `s`, or `None`.
fn dmp_name(s: &str) -> Option<String> {
    const KEYWORDS: &[&str] = &[
        "along",
        "between",
        "on",
        "as",
        "at",
        "rotate",
        "mirror",
        "translate",
        "about",
        "in",
        "when",
        "true",
        "false",
        "all",
        "pi",
        "k_B",
    ];
    let n: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let n = n.trim_matches('_').to_string();
    if n.is_empty() || KEYWORDS.contains(&n.as_str()) {
        return None;
    }
    Some(if n.starts_with(|c: char| c.is_ascii_digit()) {
        format!("t{n}")
    } else {
        n
    })
}

/// A selection of particles by atom IDs, wrapped.
fn atom_list(ids: &[u64]) -> String {
    let mut s = String::new();
    for (k, id) in ids.iter().enumerate() {
        if k > 0 {
            s.push_str(if k % 12 == 0 { ", \\\n    " } else { ", " });
        }
        let _ = write!(s, "a{id}");
    }
    s
}

/// Import a data file and input script.
pub fn import(opts: &Options) -> Result<Imported, LammpsError> {
    let script = match &opts.input {
        Some(p) => Script::read(p, &opts.vars)?,
        None => Script::default(),
    };
    let mut im = Importer {
        state: State {
            dimension: 3,
            boundary: ["p".into(), "p".into(), "p".into()],
            special: [0.0; 3],
            mix: "geometric".into(),
            ..State::default()
        },
        unmapped: Vec::new(),
        ignored: Vec::new(),
        opts: opts.clone(),
        data_path: opts.data.clone(),
    };
    let mut read = false;
    // Without a `units` command, every number is in the default style.
    if !script.commands.iter().any(|c| c.words[0] == "units") {
        let name = opts.units.clone().unwrap_or_else(|| "lj".into());
        let at = Command {
            file: opts
                .input
                .as_ref()
                .unwrap_or(&opts.data)
                .display()
                .to_string(),
            line: 1,
            words: vec!["units".into(), name.clone()],
        };
        im.set_units(&at, &name)?;
    }
    for c in &script.commands {
        if c.words[0] == "read_data" {
            read = true;
        }
        im.command(c)?;
    }
    if !read {
        let c = Command {
            file: opts.data.display().to_string(),
            line: 1,
            words: vec!["read_data".into(), opts.data.display().to_string()],
        };
        im.read_data(&c)?;
    }
    im.scene()
}
