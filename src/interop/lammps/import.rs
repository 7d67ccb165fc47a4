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
//! | `neigh_modify exclude type I J` | the pair left out of every kernel |
//! | `special_bonds lj 0 · ·` / `· 0 ·` | `exclude bonded` / `exclude angles` |
//! | `bond_style harmonic` (K = k/2) / `fene` | `bond harmonic` / `bond fene`, `along` chains |
//! | `angle_style harmonic` / `cosine` / `charmm` without Urey–Bradley | `angle harmonic` with `sin_floor 1e-3` (LAMMPS's convention) / `angle cosine` θ0 = 180° |
//! | `dihedral_style charmm` / `harmonic` | `dihedral cosine` |
//! | atoms in no integrating fix, `fix setforce 0 0 0` on atoms at rest, `fix freeze` | `frozen` types, or `fix freeze` |
//! | `fix spring/self` / `viscous` / `addforce` / `gravity … vector` / `langevin` / `wall/reflect` | `fix tether` / `drag` / `force` / `accel` / `langevin` / `reflect` axes |
//! | `units`, `dimension`, `boundary`, `timestep`, `neighbor`, `run`, `mass`, `velocity … set`, `displace_atoms … move`, `group` (type, id, molecule, union, subtract, intersect) | the scene block, types, velocities, positions, groups |
//!
//! Everything else that has an effect on the trajectory is listed, with
//! its file and line, as not mapped; outputs and performance settings as
//! ignored. Both lists head the scene as comments.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::data::{self, AtomStyle, DataFile};
use super::input::{Command, Script};
use super::units::{LjScale, Units};
use super::{num, LammpsError};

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

/// `*`, `n`, `n*`, `*n`, `m*n` of 1..=max.
fn type_range(w: &str, max: usize) -> Option<(usize, usize)> {
    let parse = |s: &str, d: usize| {
        if s.is_empty() {
            Some(d)
        } else {
            s.parse::<usize>().ok()
        }
    };
    let (lo, hi) = match w.split_once('*') {
        Some((a, b)) => (parse(a, 1)?, parse(b, max)?),
        None => {
            let v = w.parse::<usize>().ok()?;
            (v, v)
        }
    };
    (lo >= 1 && hi <= max && lo <= hi).then_some((lo, hi))
}

impl Importer {
    fn units(&self) -> Units {
        self.state
            .units
            .unwrap_or_else(|| Units::of("si", None).expect("si"))
    }

    fn number(&self, c: &Command, w: &str, what: &str) -> Result<f64, LammpsError> {
        w.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| c.error(format!("{what}: `{w}` is not a number")))
    }

    fn data(&self, c: &Command) -> Result<&DataFile, LammpsError> {
        self.state
            .data
            .as_ref()
            .ok_or_else(|| c.error("a command that needs the atoms before `read_data`"))
    }

    fn set_units(&mut self, c: &Command, name: &str) -> Result<(), LammpsError> {
        let u = Units::of(name, self.opts.lj).ok_or_else(|| {
            if name == "lj" {
                LammpsError::Usage {
                    message: format!(
                        "{}: `units lj` is reduced units: dmp needs the length, energy and mass they stand for",
                        c.at()
                    ),
                    help: Some(
                        "give --lj-sigma, --lj-epsilon and --lj-mass (e.g. --lj-sigma 3.4e-10m --lj-epsilon 1.65e-21J --lj-mass 6.6e-26kg)".into(),
                    ),
                }
            } else {
                c.error(format!(
                    "`units {name}`: dmp converts from si, cgs, real, metal, electron, micro, nano and lj"
                ))
            }
        })?;
        self.state.units = Some(u);
        Ok(())
    }

    fn read_data(&mut self, c: &Command) -> Result<(), LammpsError> {
        if self.state.data.is_some() {
            note(
                &mut self.unmapped,
                c,
                "a second read_data: dmp reads one data file",
            );
            return Ok(());
        }
        if let Some(f) = c.words.get(1) {
            let named = Path::new(f).file_name();
            if named != self.data_path.file_name() {
                note(
                    &mut self.ignored,
                    c,
                    format!(
                        "the script reads `{f}`; dmp reads {} as given",
                        self.data_path.display()
                    ),
                );
            }
        }
        if c.words.len() > 2 {
            note(
                &mut self.unmapped,
                c,
                "read_data keywords (add, offset, shift, extra …) are not read",
            );
        }
        let text = std::fs::read_to_string(&self.data_path).map_err(|source| LammpsError::Io {
            path: self.data_path.display().to_string(),
            source,
        })?;
        let d = data::read(
            &self.data_path.display().to_string(),
            &text,
            self.state.atom_style,
        )?;
        if let Some(l) = d.tilt_line {
            if d.tilt != [0.0; 3] {
                return Err(LammpsError::Input {
                    file: self.data_path.display().to_string(),
                    line: l,
                    message: "a triclinic box (xy xz yz not zero): dmp's boxes are orthogonal"
                        .into(),
                    help: Some("write the data file with an orthogonal box".into()),
                });
            }
        }
        for (l, what) in &d.skipped {
            self.unmapped.push(Unmapped {
                at: format!("{}:{l}", self.data_path.display()),
                text: what.clone(),
                why: "not read (dmp reads Masses, Atoms, Velocities, Bonds, Angles, Dihedrals and the coefficients)".into(),
            });
        }
        let file = self.data_path.display().to_string();
        let coeffs = |section: &str, list: &mut Vec<Coeff>| {
            for s in d.coeffs.iter().filter(|s| s.section == section) {
                for (l, t, args) in &s.rows {
                    list.push(Coeff {
                        at: format!("{file}:{l}"),
                        types: t.iter().map(|&t| (t, t)).collect(),
                        args: args.clone(),
                    });
                }
            }
        };
        let mut pc = Vec::new();
        coeffs("Pair Coeffs", &mut pc);
        for p in &mut pc {
            p.types = vec![p.types[0], p.types[0]];
        }
        coeffs("PairIJ Coeffs", &mut pc);
        self.state.pair_coeffs.extend(pc);
        coeffs("Bond Coeffs", &mut self.state.bond_coeffs);
        coeffs("Angle Coeffs", &mut self.state.angle_coeffs);
        coeffs("Dihedral Coeffs", &mut self.state.dihedral_coeffs);
        if !d.impropers.is_empty() {
            self.unmapped.push(Unmapped {
                at: format!("{file}:1"),
                text: format!("{} impropers", d.impropers.len()),
                why: "dmp has no improper potentials".into(),
            });
        }
        if d.atoms.iter().any(|a| a.charge != 0.0) {
            self.unmapped.push(Unmapped {
                at: format!("{file}:1"),
                text: "charges".into(),
                why: "dmp has no electrostatics: the charges are dropped".into(),
            });
        }
        let all: BTreeSet<u64> = d.atoms.iter().map(|a| a.id).collect();
        self.state.groups.insert("all".into(), all);
        self.state.data = Some(d);
        Ok(())
    }

    fn group(&mut self, c: &Command) -> Result<(), LammpsError> {
        let w = &c.words;
        let (Some(name), Some(how)) = (w.get(1), w.get(2)) else {
            return Err(c.error("`group ID STYLE …`"));
        };
        let d = self.data(c)?;
        let types = d.atom_types;
        let mut set: BTreeSet<u64> = BTreeSet::new();
        let args = &w[3..];
        let ranges = |args: &[String], max: u64| -> Option<Vec<(u64, u64)>> {
            args.iter()
                .map(|a| match a.split_once(':') {
                    Some((x, y)) => {
                        let (x, y) = (x.parse().ok()?, y.parse().ok()?);
                        (x <= y).then_some((x, y))
                    }
                    None => {
                        let v = a.parse().ok()?;
                        (v <= max).then_some((v, v))
                    }
                })
                .collect()
        };
        match how.as_str() {
            "type" | "id" | "molecule" => {
                let cmp = args
                    .first()
                    .map(String::as_str)
                    .filter(|a| ["<", "<=", ">", ">=", "==", "!=", "<>"].contains(a));
                let r = match cmp {
                    Some(op) => {
                        let v = |k: usize| -> Result<u64, LammpsError> {
                            args.get(k).and_then(|x| x.parse().ok()).ok_or_else(|| {
                                c.error(format!(
                                    "`group {name} {how} {op}`: expected a whole number"
                                ))
                            })
                        };
                        let a = v(1)?;
                        match op {
                            "<" if a == 0 => vec![],
                            "<" => vec![(0, a - 1)],
                            "<=" => vec![(0, a)],
                            ">" => vec![(a + 1, u64::MAX)],
                            ">=" => vec![(a, u64::MAX)],
                            "==" => vec![(a, a)],
                            "!=" => vec![(0, a.saturating_sub(1)), (a + 1, u64::MAX)],
                            _ => vec![(a, v(2)?)],
                        }
                    }
                    None => ranges(args, u64::MAX).ok_or_else(|| {
                        c.error(format!(
                            "`group {name} {how}`: expected numbers and ranges A:B"
                        ))
                    })?,
                };
                let hit = |v: u64| r.iter().any(|&(a, b)| a <= v && v <= b);
                for a in &d.atoms {
                    let v = match how.as_str() {
                        "type" => a.kind as u64,
                        "id" => a.id,
                        _ => a.molecule,
                    };
                    if hit(v) {
                        set.insert(a.id);
                    }
                }
                if how == "type" && r.len() == 1 && r[0].0 == r[0].1 && (r[0].0 as usize) <= types {
                    self.state.type_groups.push((name.clone(), r[0].0 as usize));
                }
            }
            "union" | "subtract" | "intersect" => {
                let mut sets = Vec::new();
                for g in args {
                    sets.push(
                        self.state
                            .groups
                            .get(g)
                            .cloned()
                            .ok_or_else(|| c.error(format!("group `{g}` is not defined")))?,
                    );
                }
                let mut it = sets.into_iter();
                set = it.next().unwrap_or_default();
                for s in it {
                    set = match how.as_str() {
                        "union" => &set | &s,
                        "subtract" => &set - &s,
                        _ => &set & &s,
                    };
                }
            }
            "empty" => {}
            "delete" => {
                self.state.groups.remove(name);
                return Ok(());
            }
            "clear" => {}
            _ => {
                note(
                    &mut self.unmapped,
                    c,
                    format!("a group by `{how}`: not read"),
                );
                return Ok(());
            }
        }
        // A group command adds to an existing group.
        self.state
            .groups
            .entry(name.clone())
            .or_default()
            .extend(set);
        Ok(())
    }

    fn fix(&mut self, c: &Command) -> Result<(), LammpsError> {
        let w = &c.words;
        let (Some(id), Some(group), Some(style)) = (w.get(1), w.get(2), w.get(3)) else {
            return Err(c.error("`fix ID group-ID style …`"));
        };
        if OUTPUT_FIXES.contains(&style.as_str()) {
            note(&mut self.ignored, c, "records only");
            return Ok(());
        }
        if !self.state.groups.contains_key(group) {
            return Err(c.error(format!("group `{group}` is not defined")));
        }
        // A fix of an existing ID replaces it.
        self.state.fixes.retain(|f| &f.id != id);
        self.state.fixes.push(Fix {
            id: id.clone(),
            group: group.clone(),
            cmd: c.clone(),
        });
        Ok(())
    }

    fn special(&mut self, c: &Command) -> Result<(), LammpsError> {
        self.state.special_cmd = Some(c.clone());
        let w = &c.words[1..];
        let mut k = 0;
        while k < w.len() {
            match w[k].as_str() {
                "lj/coul" | "lj" => {
                    let v: Vec<f64> = w
                        .get(k + 1..k + 4)
                        .ok_or_else(|| c.error("`special_bonds lj W12 W13 W14`"))?
                        .iter()
                        .map(|x| self.number(c, x, "a special-bond weight"))
                        .collect::<Result<_, _>>()?;
                    self.state.special = [v[0], v[1], v[2]];
                    k += 4;
                }
                "coul" => k += 4,
                "fene" => {
                    self.state.special = [0.0, 1.0, 1.0];
                    k += 1;
                }
                "charmm" | "amber" | "dreiding" => {
                    self.state.special = match w[k].as_str() {
                        "charmm" => [0.0, 0.0, 0.0],
                        "amber" => [0.0, 0.0, 0.5],
                        _ => [0.0, 0.0, 1.0],
                    };
                    k += 1;
                }
                "angle" => {
                    self.state.special_angle = w.get(k + 1).is_some_and(|x| x == "yes");
                    k += 2;
                }
                "dihedral" | "extra" => {
                    note(&mut self.unmapped, c, format!("`{}`: not read", w[k]));
                    k += 2;
                }
                other => {
                    return Err(c.error(format!(
                        "`special_bonds {other}`: not a keyword of special_bonds"
                    )))
                }
            }
        }
        Ok(())
    }

    fn neigh_modify(&mut self, c: &Command) -> Result<(), LammpsError> {
        let w = &c.words[1..];
        let mut k = 0;
        while k < w.len() {
            match w[k].as_str() {
                "exclude" => match w.get(k + 1).map(String::as_str) {
                    Some("type") => {
                        let (Some(a), Some(b)) = (w.get(k + 2), w.get(k + 3)) else {
                            return Err(c.error("`exclude type I J`"));
                        };
                        let a: usize = a
                            .parse()
                            .map_err(|_| c.error(format!("`{a}` is not a type")))?;
                        let b: usize = b
                            .parse()
                            .map_err(|_| c.error(format!("`{b}` is not a type")))?;
                        self.state.excluded.insert((a.min(b), a.max(b)));
                        k += 4;
                    }
                    Some("group") => {
                        let (Some(g1), Some(g2)) = (w.get(k + 2), w.get(k + 3)) else {
                            return Err(c.error("`exclude group G1 G2`"));
                        };
                        // Exact as type pairs when both groups are whole types.
                        match (self.types_of(g1), self.types_of(g2)) {
                            (Some(t1), Some(t2)) => {
                                for &a in &t1 {
                                    for &b in &t2 {
                                        self.state.excluded.insert((a.min(b), a.max(b)));
                                    }
                                }
                            }
                            _ => note(
                                &mut self.unmapped,
                                c,
                                format!(
                                    "`exclude group {g1} {g2}`: the groups are not whole types"
                                ),
                            ),
                        }
                        k += 4;
                    }
                    Some("none") => {
                        self.state.excluded.clear();
                        k += 2;
                    }
                    _ => {
                        note(
                            &mut self.unmapped,
                            c,
                            "`exclude molecule/…`: dmp excludes by type, bond and angle",
                        );
                        k += 3;
                    }
                },
                "every" | "delay" | "check" | "one" | "page" | "binsize" | "cluster"
                | "include" => k += 2,
                _ => k += 1,
            }
        }
        Ok(())
    }

    /// The types a group is exactly made of, if it is made of whole types.
    fn types_of(&self, g: &str) -> Option<Vec<usize>> {
        let set = self.state.groups.get(g)?;
        let d = self.state.data.as_ref()?;
        let mut whole = vec![true; d.atom_types + 1];
        let mut any = vec![false; d.atom_types + 1];
        for a in &d.atoms {
            if set.contains(&a.id) {
                any[a.kind] = true;
            } else {
                whole[a.kind] = false;
            }
        }
        (1..=d.atom_types)
            .filter(|&t| any[t])
            .map(|t| whole[t].then_some(t))
            .collect()
    }

    fn command(&mut self, c: &Command) -> Result<(), LammpsError> {
        let w = &c.words;
        let name = w[0].as_str();
        let arg = |k: usize| w.get(k).cloned().unwrap_or_default();
        match name {
            "units" => self.set_units(c, &arg(1))?,
            "dimension" => {
                self.state.dimension = match arg(1).as_str() {
                    "2" => 2,
                    "3" => 3,
                    x => return Err(c.error(format!("`dimension {x}`: 2 or 3"))),
                }
            }
            "boundary" => {
                for k in 0..3 {
                    self.state.boundary[k] = arg(k + 1);
                }
            }
            "atom_style" => {
                let s = arg(1);
                self.state.atom_style = Some(AtomStyle::from_name(&s).ok_or_else(|| {
                    c.error(format!(
                        "`atom_style {s}`: dmp reads atomic, charge, bond, angle, molecular and full"
                    ))
                })?);
            }
            "read_data" => self.read_data(c)?,
            "mass" => {
                let max = self.data(c)?.atom_types;
                let r = type_range(&arg(1), max).ok_or_else(|| {
                    c.error(format!("`{}`: not a type or range of 1..{max}", arg(1)))
                })?;
                let m = self.number(c, &arg(2), "mass")?;
                if let Some(d) = self.state.data.as_mut() {
                    for t in r.0..=r.1 {
                        d.masses[t - 1] = Some(m);
                    }
                }
            }
            "pair_style" => {
                let same = self.state.pair.as_ref().is_some_and(|p| p.name == arg(1));
                if !same {
                    self.state.pair_coeffs.clear();
                }
                self.state.pair = Some(Style {
                    cmd: c.clone(),
                    name: arg(1),
                    args: w[2.min(w.len())..].to_vec(),
                });
            }
            "pair_coeff" | "bond_coeff" | "angle_coeff" | "dihedral_coeff" => {
                let d = self.data(c)?;
                let (max, n) = match name {
                    "pair_coeff" => (d.atom_types, 2),
                    "bond_coeff" => (d.bond_types, 1),
                    "angle_coeff" => (d.angle_types, 1),
                    _ => (d.dihedral_types, 1),
                };
                let mut types = Vec::new();
                for k in 1..=n {
                    types.push(type_range(&arg(k), max).ok_or_else(|| {
                        c.error(format!("`{}`: not a type or range of 1..{max}", arg(k)))
                    })?);
                }
                let coeff = Coeff {
                    at: c.at(),
                    types,
                    args: w[(n + 1).min(w.len())..].to_vec(),
                };
                match name {
                    "pair_coeff" => self.state.pair_coeffs.push(coeff),
                    "bond_coeff" => self.state.bond_coeffs.push(coeff),
                    "angle_coeff" => self.state.angle_coeffs.push(coeff),
                    _ => self.state.dihedral_coeffs.push(coeff),
                }
            }
            "pair_modify" => {
                let mut k = 1;
                while k < w.len() {
                    match w[k].as_str() {
                        "shift" => self.state.pair_shift = arg(k + 1) == "yes",
                        "mix" => self.state.mix = arg(k + 1),
                        "tail" if arg(k + 1) == "yes" => {
                            note(&mut self.unmapped, c, "tail corrections: dmp has none")
                        }
                        "tail" | "table" | "table/disp" | "tabinner" | "tabinner/disp" => {}
                        x => note(
                            &mut self.unmapped,
                            c,
                            format!("`pair_modify {x}`: not read"),
                        ),
                    }
                    k += 2;
                }
            }
            "bond_style" | "angle_style" | "dihedral_style" => {
                let s = Some(Style {
                    cmd: c.clone(),
                    name: arg(1),
                    args: w[2.min(w.len())..].to_vec(),
                });
                match name {
                    "bond_style" => self.state.bond = s,
                    "angle_style" => self.state.angle = s,
                    _ => self.state.dihedral = s,
                }
            }
            "improper_style" | "improper_coeff" => {
                if self
                    .state
                    .data
                    .as_ref()
                    .is_some_and(|d| !d.impropers.is_empty())
                {
                    note(&mut self.unmapped, c, "dmp has no improper potentials");
                }
            }
            "special_bonds" => self.special(c)?,
            "neighbor" => {
                self.state.skin = Some(self.units().len(self.number(c, &arg(1), "skin")?));
            }
            "neigh_modify" => self.neigh_modify(c)?,
            "group" => self.group(c)?,
            "fix" => self.fix(c)?,
            "unfix" => {
                let id = arg(1);
                let before = self.state.fixes.len();
                self.state.fixes.retain(|f| f.id != id);
                if before == self.state.fixes.len()
                    && !self
                        .ignored
                        .iter()
                        .any(|u| u.text.split(' ').nth(1) == Some(&id))
                {
                    return Err(c.error(format!("`unfix {id}`: no fix has that ID")));
                }
            }
            "timestep" => self.state.timestep = Some(self.number(c, &arg(1), "timestep")?),
            "run" => {
                let n = arg(1)
                    .parse::<u64>()
                    .map_err(|_| c.error(format!("`run {}`: a number of steps", arg(1))))?;
                if n == 0 {
                    note(
                        &mut self.ignored,
                        c,
                        "a run of 0 steps: forces and outputs only",
                    );
                    return Ok(());
                }
                if let Some((prev, _)) = &self.state.run {
                    self.unmapped.push(Unmapped {
                        at: prev.at(),
                        text: prev.text(),
                        why: "an earlier run: the scene is the setup of the last run, from the data file's state".into(),
                    });
                }
                if w.len() > 2 {
                    note(
                        &mut self.unmapped,
                        c,
                        "run keywords (upto, start, stop, every, pre, post): not read",
                    );
                }
                self.state.run = Some((c.clone(), n));
            }
            "velocity" => self.velocity(c)?,
            "displace_atoms" => self.displace(c)?,
            "kspace_style" | "kspace_modify" => note(
                &mut self.unmapped,
                c,
                "long-range electrostatics: dmp has none",
            ),
            "minimize" | "min_style" | "min_modify" => note(
                &mut self.unmapped,
                c,
                "an energy minimisation: the scene starts from the data file's positions",
            ),
            "run_style" if arg(1) == "verlet" => {}
            "variable" | "include" | "if" => {}
            x if OUTPUT.contains(&x) => note(&mut self.ignored, c, "output or performance only"),
            _ => note(&mut self.unmapped, c, "not a command dmp maps"),
        }
        Ok(())
    }

    fn velocity(&mut self, c: &Command) -> Result<(), LammpsError> {
        let w = &c.words;
        let g = w.get(1).cloned().unwrap_or_default();
        let Some(set) = self.state.groups.get(&g).cloned() else {
            return Err(c.error(format!("group `{g}` is not defined")));
        };
        match w.get(2).map(String::as_str) {
            Some("set") => {
                let mut v = [None; 3];
                for k in 0..3 {
                    let x = w.get(3 + k).cloned().unwrap_or_default();
                    if x != "NULL" {
                        v[k] = Some(self.number(c, &x, "velocity")?);
                    }
                }
                let rest: Vec<&str> = w[6.min(w.len())..].iter().map(String::as_str).collect();
                if rest.chunks(2).any(|kv| kv[0] == "sum" && kv.get(1) == Some(&"yes")) {
                    note(&mut self.unmapped, c, "`sum yes`: not read");
                    return Ok(());
                }
                let d = self.data(c)?;
                let base: HashMap<u64, [f64; 3]> = d.velocities.iter().copied().collect();
                for id in set {
                    let e = self
                        .state
                        .velocity
                        .get(&id)
                        .copied()
                        .or_else(|| base.get(&id).copied())
                        .unwrap_or([0.0; 3]);
                    let mut e2 = e;
                    for k in 0..3 {
                        if let Some(x) = v[k] {
                            e2[k] = x;
                        }
                    }
                    self.state.velocity.insert(id, e2);
                }
            }
            _ => note(
                &mut self.unmapped,
                c,
                "random or rescaled velocities (create, scale, ramp, zero): dmp starts from the data file's velocities",
            ),
        }
        Ok(())
    }

    fn displace(&mut self, c: &Command) -> Result<(), LammpsError> {
        let w = &c.words;
        let g = w.get(1).cloned().unwrap_or_default();
        let Some(set) = self.state.groups.get(&g).cloned() else {
            return Err(c.error(format!("group `{g}` is not defined")));
        };
        if w.get(2).map(String::as_str) != Some("move") {
            note(
                &mut self.unmapped,
                c,
                "only `displace_atoms … move` is read",
            );
            return Ok(());
        }
        let mut dx = [0.0; 3];
        for k in 0..3 {
            dx[k] = self.number(
                c,
                &w.get(3 + k).cloned().unwrap_or_default(),
                "displacement",
            )?;
        }
        if let Some(d) = self.state.data.as_mut() {
            for a in &mut d.atoms {
                if set.contains(&a.id) {
                    for k in 0..3 {
                        a.x[k] += dx[k];
                    }
                }
            }
        }
        Ok(())
    }
}

/// Whether `n` is the name of an imported atom's particle (`a123`).
fn atom_name(n: &str) -> bool {
    n.strip_prefix('a')
        .is_some_and(|d| d.parse::<u64>().is_ok())
}

/// Pair blocks and the type pairs that carry each.
type Blocks = BTreeMap<String, (&'static str, BTreeSet<(usize, usize)>)>;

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

/// Chains of tuples that overlap by N − 1 (a tuple may be read reversed):
/// each chain as the sequence of its atoms.
fn chains<const N: usize>(tuples: &[[u64; N]]) -> Vec<Vec<u64>> {
    let key = |s: &[u64]| s.to_vec();
    // Tuples by their first N − 1 atoms, read either way.
    let mut starts: HashMap<Vec<u64>, Vec<(usize, bool)>> = HashMap::new();
    for (k, t) in tuples.iter().enumerate() {
        starts.entry(key(&t[..N - 1])).or_default().push((k, false));
        let mut r = *t;
        r.reverse();
        starts.entry(key(&r[..N - 1])).or_default().push((k, true));
    }
    let mut used = vec![false; tuples.len()];
    let oriented = |k: usize, rev: bool| {
        let mut t = tuples[k];
        if rev {
            t.reverse();
        }
        t
    };
    let mut out = Vec::new();
    for k in 0..tuples.len() {
        if used[k] {
            continue;
        }
        used[k] = true;
        let mut seq: Vec<u64> = tuples[k].to_vec();
        // Forward, then backward (the reversed sequence, forward).
        for pass in 0..2 {
            loop {
                let tail = key(&seq[seq.len() - (N - 1)..]);
                let next = starts
                    .get(&tail)
                    .and_then(|v| v.iter().find(|(j, _)| !used[*j]).copied());
                match next {
                    Some((j, rev)) => {
                        used[j] = true;
                        seq.push(oriented(j, rev)[N - 1]);
                    }
                    None => break,
                }
            }
            if pass == 0 {
                seq.reverse();
            }
        }
        out.push(seq);
    }
    out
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

/// One pair potential's dmp block (the body of `pair STYLE … { … }`).
type PairBlock = (&'static str, String, f64);

impl Importer {
    /// The pair block of type pair (i, j) from its LAMMPS coefficients,
    /// and its cutoff (SI); `None` when the pair has no force.
    fn pair_block(
        &self,
        style: &Style,
        args: &[String],
        at: &str,
    ) -> Result<Option<PairBlock>, String> {
        let u = self.units();
        let f = |k: usize, what: &str| -> Result<f64, String> {
            args.get(k)
                .ok_or(format!("{at}: `pair_coeff` lacks {what}"))?
                .parse::<f64>()
                .map_err(|_| format!("{at}: {what} `{}` is not a number", args[k]))
        };
        let g = |k: usize| -> Result<f64, String> {
            style
                .args
                .get(k)
                .ok_or(format!(
                    "{}: the pair style lacks its global cutoff",
                    style.cmd.at()
                ))?
                .parse::<f64>()
                .map_err(|_| format!("{}: `{}` is not a number", style.cmd.at(), style.args[k]))
        };
        let cut = |k: usize, global: usize| -> Result<f64, String> {
            match args.get(k) {
                Some(_) => f(k, "the cutoff"),
                None => g(global),
            }
        };
        Ok(match style.name.as_str() {
            "soft" => {
                let (a, rc) = (f(0, "A")? * u.energy, u.len(cut(1, 0)?));
                (a > 0.0).then(|| ("soft", format!("A {} J; rc {} m", num(a), num(rc)), rc))
            }
            "lj/cut" => {
                let (e, s, rc) = (
                    f(0, "epsilon")? * u.energy,
                    u.len(f(1, "sigma")?),
                    u.len(cut(2, 0)?),
                );
                (e > 0.0).then(|| {
                    (
                        "lj",
                        format!("epsilon {} J; sigma {} m; rc {} m", num(e), num(s), num(rc)),
                        rc,
                    )
                })
            }
            "morse" => {
                let (d0, al, r0, rc) = (
                    f(0, "D0")? * u.energy,
                    f(1, "alpha")? / u.length,
                    u.len(f(2, "r0")?),
                    u.len(cut(3, 0)?),
                );
                (d0 > 0.0).then(|| {
                    (
                        "morse",
                        format!(
                            "D0 {} J; alpha {} m^-1; r0 {} m; rc {} m",
                            num(d0),
                            num(al),
                            num(r0),
                            num(rc)
                        ),
                        rc,
                    )
                })
            }
            "yukawa" => {
                let kappa = g(0)? / u.length;
                let (a, rc) = (f(0, "A")? * u.energy * u.length, u.len(cut(1, 1)?));
                (a != 0.0).then(|| {
                    (
                        "yukawa",
                        format!(
                            "A {} J*m; kappa {} m^-1; rc {} m",
                            num(a),
                            num(kappa),
                            num(rc)
                        ),
                        rc,
                    )
                })
            }
            "gauss" => {
                let (a, b, rc) = (
                    f(0, "A")? * u.energy,
                    f(1, "B")? / (u.length * u.length),
                    u.len(cut(2, 0)?),
                );
                (a != 0.0 && b > 0.0).then(|| {
                    let sigma = (0.5 / b).sqrt();
                    (
                        "gauss",
                        format!("A {} J; sigma {} m; rc {} m", num(-a), num(sigma), num(rc)),
                        rc,
                    )
                })
            }
            _ => None,
        })
    }

    /// LAMMPS's mixing of an unset pair (i, j) from (i, i) and (j, j).
    fn mixed(
        &self,
        style: &str,
        a: &[String],
        b: &[String],
        global: &[String],
    ) -> Option<Vec<String>> {
        let mix = self.state.mix.as_str();
        let v = |s: &[String], k: usize| s.get(k).and_then(|x| x.parse::<f64>().ok());
        let distance = |x: f64, y: f64| match mix {
            "arithmetic" => 0.5 * (x + y),
            "sixthpower" => (0.5 * (x.powi(6) + y.powi(6))).powf(1.0 / 6.0),
            _ => (x * y).sqrt(),
        };
        let gcut = |k: usize| global.get(k).and_then(|x| x.parse::<f64>().ok());
        match style {
            "soft" => {
                let (ca, cb) = (v(a, 1).or(gcut(0))?, v(b, 1).or(gcut(0))?);
                Some(vec![
                    num((v(a, 0)? * v(b, 0)?).sqrt()),
                    num(distance(ca, cb)),
                ])
            }
            "yukawa" => {
                let (ca, cb) = (v(a, 1).or(gcut(1))?, v(b, 1).or(gcut(1))?);
                Some(vec![
                    num((v(a, 0)? * v(b, 0)?).sqrt()),
                    num(distance(ca, cb)),
                ])
            }
            "lj/cut" => {
                let (ea, sa, eb, sb) = (v(a, 0)?, v(a, 1)?, v(b, 0)?, v(b, 1)?);
                let (ca, cb) = (v(a, 2).or(gcut(0))?, v(b, 2).or(gcut(0))?);
                let e = if mix == "sixthpower" {
                    2.0 * (ea * eb).sqrt() * sa.powi(3) * sb.powi(3) / (sa.powi(6) + sb.powi(6))
                } else {
                    (ea * eb).sqrt()
                };
                Some(vec![num(e), num(distance(sa, sb)), num(distance(ca, cb))])
            }
            _ => None,
        }
    }

    fn scene(mut self) -> Result<Imported, LammpsError> {
        let u = self.units();
        let st = self.state.clone();
        let mut d = st.data.clone().ok_or_else(|| LammpsError::Usage {
            message: "no data file was read".into(),
            help: None,
        })?;
        let dim = st.dimension;
        let nt = d.atom_types;
        let file = self.data_path.display().to_string();
        unwrap(&mut d, &st.boundary, dim);

        // Which atoms move: the integrating fixes' groups.
        let mut integrated: BTreeSet<u64> = BTreeSet::new();
        let mut any_integrator = false;
        let vel0: HashMap<u64, [f64; 3]> = d.velocities.iter().copied().collect();
        let velocity = |id: u64| {
            st.velocity
                .get(&id)
                .copied()
                .or_else(|| vel0.get(&id).copied())
                .unwrap_or([0.0; 3])
        };
        let mut still: BTreeSet<u64> = BTreeSet::new();
        for f in &st.fixes {
            let style = f.cmd.words[3].as_str();
            let g = &st.groups[&f.group];
            if INTEGRATORS.contains(&style) {
                any_integrator = true;
                integrated.extend(g.iter().copied());
                if style != "nve" {
                    note(
                        &mut self.unmapped,
                        &f.cmd,
                        format!("`fix {style}`: integrated as velocity Verlet (`fix nve`); its thermostat, barostat or rigid bodies are not mapped"),
                    );
                }
            }
            if style == "freeze" {
                still.extend(g.iter().copied());
            }
            if style == "setforce" {
                let w = &f.cmd.words[4..];
                let zero = w.len() >= 3
                    && w[..3].iter().enumerate().all(|(k, x)| {
                        x == "0"
                            || x == "0.0"
                            || x.parse::<f64>() == Ok(0.0)
                            || (x == "NULL" && k == 2 && dim == 2)
                    });
                if zero && g.iter().all(|&id| velocity(id) == [0.0; 3]) && w.len() == 3 {
                    still.extend(g.iter().copied());
                } else {
                    note(
                        &mut self.unmapped,
                        &f.cmd,
                        "`fix setforce` other than 0 0 0 on atoms at rest: not mapped",
                    );
                }
            }
        }
        if !any_integrator {
            if let Some((c, _)) = &st.run {
                note(&mut self.unmapped, c, "no `fix nve` (or other integrator): LAMMPS would move no atom; the scene moves them all");
            }
            integrated = st.groups["all"].clone();
        }
        let frozen = |id: u64| !integrated.contains(&id) || still.contains(&id);
        // Types: named after a group that is exactly that type, else the
        // Masses comment, else t<N>.
        let mut per_type = vec![0usize; nt + 1];
        let mut frozen_count = vec![0usize; nt + 1];
        for a in &d.atoms {
            per_type[a.kind] += 1;
            if frozen(a.id) {
                frozen_count[a.kind] += 1;
            }
        }
        let mut names: Vec<String> = Vec::with_capacity(nt + 1);
        names.push(String::new());
        let mut taken: BTreeSet<String> = BTreeSet::new();
        for t in 1..=nt {
            let whole = |g: &str| {
                st.groups.get(g).is_some_and(|s| {
                    s.len() == per_type[t]
                        && d.atoms
                            .iter()
                            .filter(|a| a.kind == t)
                            .all(|a| s.contains(&a.id))
                })
            };
            let candidates = st
                .type_groups
                .iter()
                .filter(|(g, k)| *k == t && whole(g))
                .map(|(g, _)| g.clone())
                .chain(d.type_names[t - 1].iter().map(|c| {
                    // A name in backquotes (as `dmp export` writes them), else
                    // the comment's first word.
                    match c.split('`').nth(1) {
                        Some(n) if c.matches('`').count() >= 2 => n.to_string(),
                        _ => c.split_whitespace().next().unwrap_or("").to_string(),
                    }
                }));
            let mut name = format!("t{t}");
            for c in candidates {
                if let Some(n) = dmp_name(&c) {
                    if !taken.contains(&n) && !atom_name(&n) {
                        name = n;
                        break;
                    }
                }
            }
            while taken.contains(&name) {
                name.push('_');
            }
            taken.insert(name.clone());
            names.push(name);
        }
        let type_frozen: Vec<bool> = (0..=nt)
            .map(|t| t > 0 && per_type[t] > 0 && frozen_count[t] == per_type[t])
            .collect();

        // A selection of a LAMMPS group: all, whole types, or atoms.
        let selection = |ids: &BTreeSet<u64>| -> (String, Option<Vec<usize>>) {
            if ids.len() == d.atoms.len() {
                return ("all".into(), Some((1..=nt).collect()));
            }
            let mut ts: Vec<usize> = Vec::new();
            let mut whole = true;
            for t in 1..=nt {
                let n = d
                    .atoms
                    .iter()
                    .filter(|a| a.kind == t && ids.contains(&a.id))
                    .count();
                if n == per_type[t] && n > 0 {
                    ts.push(t);
                } else if n > 0 {
                    whole = false;
                }
            }
            if whole && !ts.is_empty() {
                let s = ts
                    .iter()
                    .map(|&t| format!("type({})", names[t]))
                    .collect::<Vec<_>>()
                    .join(" + ");
                return (s, Some(ts));
            }
            let v: Vec<u64> = ids.iter().copied().collect();
            (atom_list(&v), None)
        };

        let mut out = String::new();
        let mut body = String::new();
        let mut counts = [d.atoms.len(), 0, 0, 0];

        // Pairs.
        let mut kernels = Vec::new();
        let mut max_cut = 0f64;
        if let Some(style) = &st.pair {
            let known = ["soft", "lj/cut", "morse", "yukawa", "gauss"];
            if ["none", "zero"].contains(&style.name.as_str()) {
            } else if !known.contains(&style.name.as_str()) {
                note(
                    &mut self.unmapped,
                    &style.cmd,
                    format!(
                        "pair style `{}`: dmp maps soft, lj/cut, morse, yukawa and gauss",
                        style.name
                    ),
                );
            } else {
                // The coefficients of each pair, the last given winning.
                let mut coeff: BTreeMap<(usize, usize), (Vec<String>, String)> = BTreeMap::new();
                for c in &st.pair_coeffs {
                    let (ri, rj) = (c.types[0], c.types.get(1).copied().unwrap_or(c.types[0]));
                    for i in ri.0..=ri.1 {
                        for j in rj.0..=rj.1 {
                            coeff.insert((i.min(j), i.max(j)), (c.args.clone(), c.at.clone()));
                        }
                    }
                }
                let mut blocks: Blocks = BTreeMap::new();
                let mut unset = Vec::new();
                for i in 1..=nt {
                    for j in i..=nt {
                        if per_type[i] == 0 || per_type[j] == 0 || st.excluded.contains(&(i, j)) {
                            continue;
                        }
                        let args = match coeff.get(&(i, j)) {
                            Some((a, at)) => Some((a.clone(), at.clone())),
                            None => match (coeff.get(&(i, i)), coeff.get(&(j, j))) {
                                (Some(a), Some(b)) => self
                                    .mixed(&style.name, &a.0, &b.0, &style.args)
                                    .map(|m| (m, format!("{} (mixed, {})", a.1, self.state.mix))),
                                _ => None,
                            },
                        };
                        let Some((args, at)) = args else {
                            unset.push(format!("{i}-{j}"));
                            continue;
                        };
                        match self.pair_block(style, &args, &at) {
                            Ok(Some((s, b, rc))) => {
                                max_cut = max_cut.max(rc);
                                blocks
                                    .entry(b)
                                    .or_insert((s, BTreeSet::new()))
                                    .1
                                    .insert((i, j));
                            }
                            Ok(None) => {}
                            Err(m) => return Err(style.cmd.error(m)),
                        }
                    }
                }
                if !unset.is_empty() {
                    note(
                        &mut self.unmapped,
                        &style.cmd,
                        format!("type pairs {} have no coefficients (LAMMPS would stop: all pair coeffs are not set)", unset.join(", ")),
                    );
                }
                // Frozen–frozen pairs never interact in dmp: they may be
                // covered or not.
                let dc = |i: usize, j: usize| type_frozen[i] && type_frozen[j];
                for (block, (s, pairs)) in &blocks {
                    let mut left: BTreeSet<(usize, usize)> =
                        pairs.iter().copied().filter(|&(i, j)| !dc(i, j)).collect();
                    if left.is_empty() {
                        continue;
                    }
                    let has =
                        |i: usize, j: usize| pairs.contains(&(i.min(j), i.max(j))) || dc(i, j);
                    // The largest set of types all of whose pairs carry this
                    // block, greedily: one `between A` kernel.
                    let mut clique: Vec<usize> = Vec::new();
                    for t in 1..=nt {
                        if per_type[t] > 0 && has(t, t) && clique.iter().all(|&c| has(c, t)) {
                            clique.push(t);
                        }
                    }
                    if clique.len() >= 2
                        || (clique.len() == 1 && left.contains(&(clique[0], clique[0])))
                    {
                        let sel = clique
                            .iter()
                            .map(|&t| format!("type({})", names[t]))
                            .collect::<Vec<_>>()
                            .join(" + ");
                        kernels.push((*s, format!("between {sel}"), block.clone()));
                        for &a in &clique {
                            for &b in &clique {
                                left.remove(&(a.min(b), a.max(b)));
                            }
                        }
                    }
                    // The rest row by row: `between type(i), partners`.
                    for i in 1..=nt {
                        let partners: Vec<usize> =
                            (i..=nt).filter(|&j| left.contains(&(i, j))).collect();
                        if partners.is_empty() {
                            continue;
                        }
                        for &j in &partners {
                            left.remove(&(i, j));
                        }
                        let sel = partners
                            .iter()
                            .map(|&t| format!("type({})", names[t]))
                            .collect::<Vec<_>>()
                            .join(" + ");
                        let between = if partners == [i] {
                            format!("between type({})", names[i])
                        } else {
                            format!("between type({}), {sel}", names[i])
                        };
                        kernels.push((*s, between, block.clone()));
                    }
                }
                if !st.pair_shift && blocks.values().any(|(s, _)| *s != "soft") {
                    note(
                        &mut self.unmapped,
                        &style.cmd,
                        "`pair_modify shift no`: dmp's lj, morse, yukawa and gauss are shifted to 0 at the cutoff; the forces are the same, the energies differ by a constant per pair in range",
                    );
                }
            }
        }

        // Exclusions from special_bonds.
        let w = st.special;
        let mut exclude = Vec::new();
        let mut bonded_pairs: BTreeSet<(u64, u64)> = BTreeSet::new();
        let mut nb: HashMap<u64, BTreeSet<u64>> = HashMap::new();
        for b in &d.bonds {
            let (x, y) = (b.atoms[0], b.atoms[1]);
            bonded_pairs.insert((x.min(y), x.max(y)));
            nb.entry(x).or_default().insert(y);
            nb.entry(y).or_default().insert(x);
        }
        let special_at = st.special_cmd.clone();
        let weight_note = |what: &str, unmapped: &mut Vec<Unmapped>| {
            unmapped.push(Unmapped {
                at: special_at
                    .as_ref()
                    .map_or(format!("{file} (LAMMPS's default special_bonds)"), |c| {
                        c.at()
                    }),
                text: format!("special_bonds lj {} {} {}", w[0], w[1], w[2]),
                why: what.to_string(),
            });
        };
        if !kernels.is_empty() && !d.bonds.is_empty() {
            if w[0] == 0.0 {
                exclude.push("bonded");
            } else if w[0] != 1.0 {
                weight_note("a 1–2 weight other than 0 or 1: dmp's kernels take bonded pairs fully or not at all (taken fully)", &mut self.unmapped);
            }
            let mut one_three: BTreeSet<(u64, u64)> = BTreeSet::new();
            if st.special_angle {
                for a in &d.angles {
                    let (x, y) = (a.atoms[0], a.atoms[2]);
                    one_three.insert((x.min(y), x.max(y)));
                }
            } else {
                for set in nb.values() {
                    for &x in set {
                        for &y in set {
                            if x < y {
                                one_three.insert((x, y));
                            }
                        }
                    }
                }
            }
            one_three.retain(|p| !bonded_pairs.contains(p));
            let from_angles: BTreeSet<(u64, u64)> = d
                .angles
                .iter()
                .map(|a| (a.atoms[0].min(a.atoms[2]), a.atoms[0].max(a.atoms[2])))
                .filter(|p| !bonded_pairs.contains(p))
                .collect();
            if w[1] == 0.0 && !one_three.is_empty() {
                if one_three.is_subset(&from_angles) {
                    exclude.push("angles");
                    if !from_angles.is_subset(&one_three) {
                        weight_note("dmp's `exclude angles` also leaves out the outer pairs of angles that are not 1–3 neighbours by bonds", &mut self.unmapped);
                    }
                } else {
                    weight_note("LAMMPS leaves out the 1–3 pairs of the bonds; dmp can leave out the outer pairs of angles only, and some 1–3 pairs carry no angle: they interact in the scene", &mut self.unmapped);
                }
            } else if w[1] != 0.0 && w[1] != 1.0 {
                weight_note(
                    "a 1–3 weight other than 0 or 1: taken fully",
                    &mut self.unmapped,
                );
            }
            if w[2] != 1.0 {
                // Any 1–4 pairs?
                let any = d.bonds.iter().any(|b| {
                    let (x, y) = (b.atoms[0], b.atoms[1]);
                    nb[&x]
                        .iter()
                        .any(|&p| p != y && nb.get(&p).is_some_and(|s| s.len() > 1))
                        && nb[&y].len() > 1
                });
                if any {
                    weight_note("LAMMPS weights the 1–4 pairs (three bonds apart); dmp has no 1–4 exclusion: they interact fully", &mut self.unmapped);
                }
            }
        }

        // Bonds, angles, dihedrals.
        let topo_style = |style: &Option<Style>, what: &str| -> Option<Style> {
            style.clone().or_else(|| {
                let _ = what;
                None
            })
        };
        let bond_style = topo_style(&st.bond, "bond");
        let mut bond_blocks: BTreeMap<usize, (String, String)> = BTreeMap::new();
        let coeffs_of = |list: &[Coeff], t: usize| {
            list.iter()
                .rev()
                .find(|c| c.types[0].0 <= t && t <= c.types[0].1)
                .cloned()
        };
        for t in 1..=d.bond_types {
            let Some(s) = &bond_style else { break };
            let Some(c) = coeffs_of(&st.bond_coeffs, t) else {
                note(
                    &mut self.unmapped,
                    &s.cmd,
                    format!("bond type {t} has no coefficients"),
                );
                continue;
            };
            let (style, args) = if s.name == "hybrid" {
                (
                    c.args.first().cloned().unwrap_or_default(),
                    c.args[1.min(c.args.len())..].to_vec(),
                )
            } else {
                (s.name.clone(), c.args.clone())
            };
            let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
            if style == "harmonic" && v(0) == Some(0.0) {
                self.ignored.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("bond type {t}: {style} {}", args.join(" ")),
                    why: "no force (K = 0)".into(),
                });
                continue;
            }
            let block = match (style.as_str(), v(0), v(1), v(2), v(3)) {
                ("harmonic", Some(k), Some(r0), _, _) => Some((
                    "harmonic",
                    format!(
                        "k {} N/m; length {} m",
                        num(2.0 * k * u.stiffness()),
                        num(u.len(r0))
                    ),
                )),
                ("fene", Some(k), Some(r0), Some(e), Some(s)) => Some((
                    "fene",
                    if e > 0.0 {
                        format!(
                            "K {} N/m; R0 {} m; epsilon {} J; sigma {} m",
                            num(k * u.stiffness()),
                            num(u.len(r0)),
                            num(e * u.energy),
                            num(u.len(s))
                        )
                    } else {
                        format!("K {} N/m; R0 {} m", num(k * u.stiffness()), num(u.len(r0)))
                    },
                )),
                _ => None,
            };
            match block {
                Some((s, b)) => {
                    bond_blocks.insert(t, (s.to_string(), b));
                }
                None => self.unmapped.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("bond type {t}: {style} {}", args.join(" ")),
                    why: "dmp maps bond styles harmonic and fene".into(),
                }),
            }
        }
        if bond_style.is_none() && !d.bonds.is_empty() {
            self.unmapped.push(Unmapped {
                at: file.clone(),
                text: format!("{} bonds", d.bonds.len()),
                why: "no bond_style: not mapped".into(),
            });
        }
        let mut angle_blocks: BTreeMap<usize, (String, String)> = BTreeMap::new();
        let floor = if self.opts.exact_angles {
            ""
        } else {
            "; sin_floor 1e-3"
        };
        for t in 1..=d.angle_types {
            let Some(s) = &st.angle else { break };
            let Some(c) = coeffs_of(&st.angle_coeffs, t) else {
                note(
                    &mut self.unmapped,
                    &s.cmd,
                    format!("angle type {t} has no coefficients"),
                );
                continue;
            };
            let (style, args) = if s.name == "hybrid" {
                (
                    c.args.first().cloned().unwrap_or_default(),
                    c.args[1.min(c.args.len())..].to_vec(),
                )
            } else {
                (s.name.clone(), c.args.clone())
            };
            let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
            // θ0 as LAMMPS converts it: degrees / 180 · π.
            let rad = |deg: f64| deg / 180.0 * std::f64::consts::PI;
            if v(0) == Some(0.0) {
                self.ignored.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("angle type {t}: {style} {}", args.join(" ")),
                    why: "no force (K = 0)".into(),
                });
                continue;
            }
            let block = match (style.as_str(), v(0), v(1)) {
                ("harmonic", Some(k), Some(th)) => Some((
                    "harmonic",
                    format!(
                        "k {} J; theta0 {} rad{floor}",
                        num(2.0 * k * u.energy),
                        num(rad(th))
                    ),
                )),
                ("charmm", Some(k), Some(th)) => {
                    if v(2).unwrap_or(0.0) != 0.0 {
                        self.unmapped.push(Unmapped {
                            at: c.at.clone(),
                            text: format!("angle type {t}: {style} {}", args.join(" ")),
                            why: "its Urey–Bradley term (a harmonic spring between the outer atoms): not mapped (the angle spring is)".into(),
                        });
                    }
                    Some((
                        "harmonic",
                        format!(
                            "k {} J; theta0 {} rad{floor}",
                            num(2.0 * k * u.energy),
                            num(rad(th))
                        ),
                    ))
                }
                ("cosine", Some(k), _) => Some((
                    "cosine",
                    format!("k {} J; theta0 180 deg", num(k * u.energy)),
                )),
                _ => None,
            };
            match block {
                Some((s, b)) => {
                    angle_blocks.insert(t, (s.to_string(), b));
                }
                None => self.unmapped.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("angle type {t}: {style} {}", args.join(" ")),
                    why: "dmp maps angle styles harmonic, cosine and charmm".into(),
                }),
            }
        }
        if st.angle.is_none() && !d.angles.is_empty() {
            self.unmapped.push(Unmapped {
                at: file.clone(),
                text: format!("{} angles", d.angles.len()),
                why: "no angle_style: not mapped".into(),
            });
        }
        let mut dihedral_blocks: BTreeMap<usize, (String, String)> = BTreeMap::new();
        for t in 1..=d.dihedral_types {
            let Some(s) = &st.dihedral else { break };
            if dim == 2 {
                note(
                    &mut self.unmapped,
                    &s.cmd,
                    "dihedrals in a 2-D model: dmp has none in 2-D",
                );
                break;
            }
            let Some(c) = coeffs_of(&st.dihedral_coeffs, t) else {
                note(
                    &mut self.unmapped,
                    &s.cmd,
                    format!("dihedral type {t} has no coefficients"),
                );
                continue;
            };
            let (style, args) = if s.name == "hybrid" {
                (
                    c.args.first().cloned().unwrap_or_default(),
                    c.args[1.min(c.args.len())..].to_vec(),
                )
            } else {
                (s.name.clone(), c.args.clone())
            };
            let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
            if v(0) == Some(0.0) {
                self.ignored.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("dihedral type {t}: {style} {}", args.join(" ")),
                    why: "no force (K = 0)".into(),
                });
                continue;
            }
            let block = match (style.as_str(), v(0), v(1), v(2)) {
                ("charmm" | "charmmfsw", Some(k), Some(n), Some(deg)) if n >= 1.0 => {
                    // K < 0 is |K| with the phase turned by 180° (and a
                    // constant −2|K|).
                    let (k, deg) = if k < 0.0 {
                        (-k, (deg + 180.0) % 360.0)
                    } else {
                        (k, deg)
                    };
                    if v(3).unwrap_or(0.0) != 0.0 {
                        self.unmapped.push(Unmapped { at: c.at.clone(), text: format!("dihedral type {t}: {style} {}", args.join(" ")), why: "its 1–4 pair weight: dmp has no 1–4 pair terms (the torsion is mapped)".into() });
                    }
                    if deg != 0.0 && deg != 180.0 {
                        self.unmapped.push(Unmapped { at: c.at.clone(), text: format!("dihedral type {t}: {style} {}", args.join(" ")), why: "a phase other than 0 or 180: LAMMPS's torsion sign may be the opposite of dmp's (IUPAC)".into() });
                    }
                    Some(format!(
                        "k {} J; n {}; phi0 {} deg",
                        num(k * u.energy),
                        n as i64,
                        num(deg)
                    ))
                }
                ("harmonic", Some(k), Some(sign), Some(n)) if sign.abs() == 1.0 && n >= 1.0 => {
                    Some(format!(
                        "k {} J; n {}; phi0 {} deg",
                        num(k * u.energy),
                        n as i64,
                        if sign > 0.0 { 0 } else { 180 }
                    ))
                }
                _ => None,
            };
            match block {
                Some(b) => {
                    dihedral_blocks.insert(t, ("cosine".into(), b));
                }
                None => self.unmapped.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("dihedral type {t}: {style} {}", args.join(" ")),
                    why: "dmp maps dihedral styles charmm and harmonic (as `dihedral cosine`)"
                        .into(),
                }),
            }
        }
        if st.dihedral.is_none() && !d.dihedrals.is_empty() {
            self.unmapped.push(Unmapped {
                at: file.clone(),
                text: format!("{} dihedrals", d.dihedrals.len()),
                why: "no dihedral_style: not mapped".into(),
            });
        }
        let ids: BTreeSet<u64> = d.atoms.iter().map(|a| a.id).collect();
        let check = |atoms: &[u64], line: usize| -> Result<(), LammpsError> {
            match atoms.iter().find(|a| !ids.contains(a)) {
                Some(a) => Err(LammpsError::Input {
                    file: file.clone(),
                    line,
                    message: format!("atom {a} is not in `Atoms`"),
                    help: None,
                }),
                None => Ok(()),
            }
        };
        let mut topo = String::new();
        for (t, (style, block)) in &bond_blocks {
            let tuples: Vec<[u64; 2]> = d
                .bonds
                .iter()
                .filter(|b| b.kind == *t)
                .map(|b| b.atoms)
                .collect();
            for b in d.bonds.iter().filter(|b| b.kind == *t) {
                check(&b.atoms, b.line)?;
            }
            counts[1] += tuples.len();
            let _ = writeln!(topo, "// bond type {t}: {} bonds", tuples.len());
            for ch in chains(&tuples) {
                let _ = writeln!(topo, "bond {style} along {} {{ {block} }}", atom_list(&ch));
            }
        }
        for (t, (style, block)) in &angle_blocks {
            let tuples: Vec<[u64; 3]> = d
                .angles
                .iter()
                .filter(|a| a.kind == *t)
                .map(|a| a.atoms)
                .collect();
            for a in d.angles.iter().filter(|a| a.kind == *t) {
                check(&a.atoms, a.line)?;
            }
            counts[2] += tuples.len();
            let _ = writeln!(topo, "// angle type {t}: {} angles", tuples.len());
            for ch in chains(&tuples) {
                let _ = writeln!(topo, "angle {style} along {} {{ {block} }}", atom_list(&ch));
            }
        }
        for (t, (style, block)) in &dihedral_blocks {
            let tuples: Vec<[u64; 4]> = d
                .dihedrals
                .iter()
                .filter(|a| a.kind == *t)
                .map(|a| a.atoms)
                .collect();
            for a in d.dihedrals.iter().filter(|a| a.kind == *t) {
                check(&a.atoms, a.line)?;
            }
            counts[3] += tuples.len();
            let _ = writeln!(topo, "// dihedral type {t}: {} dihedrals", tuples.len());
            for ch in chains(&tuples) {
                let _ = writeln!(
                    topo,
                    "dihedral {style} along {} {{ {block} }}",
                    atom_list(&ch)
                );
            }
        }

        // Fixes.
        let mut fixes = String::new();
        let mut groups_used: BTreeMap<String, BTreeSet<u64>> = BTreeMap::new();
        let mut reflect = [false; 3];
        let mut fix_names: BTreeSet<String> = BTreeSet::new();
        let on_of = |g: &str,
                     ids: &BTreeSet<u64>,
                     groups_used: &mut BTreeMap<String, BTreeSet<u64>>|
         -> String {
            let (sel, types) = selection(ids);
            if types.is_some() {
                return sel;
            }
            let mut name = dmp_name(g).unwrap_or_else(|| "group".into());
            if taken.contains(&name) || atom_name(&name) {
                name = format!("g_{name}");
            }
            groups_used.insert(name.clone(), ids.clone());
            name
        };
        for f in &st.fixes {
            let w = &f.cmd.words;
            let style = w[3].as_str();
            let ids = &st.groups[&f.group];
            let mobile: BTreeSet<u64> = ids.iter().copied().filter(|&i| !frozen(i)).collect();
            if INTEGRATORS.contains(&style) || ["setforce", "freeze", "enforce2d"].contains(&style)
            {
                continue;
            }
            let mut fname = dmp_name(&f.id)
                .map(|n| {
                    if f.id.starts_with(|c: char| c.is_ascii_digit()) {
                        format!("f{}", f.id)
                    } else {
                        n
                    }
                })
                .filter(|n| dmp_name(n).as_deref() == Some(n.as_str()))
                .unwrap_or_else(|| "fix".into());
            while fix_names.contains(&fname) || taken.contains(&fname) {
                fname.push('_');
            }
            fix_names.insert(fname.clone());
            let args = &w[4..];
            let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
            let on = on_of(&f.group, ids, &mut groups_used);
            let vec3 = |x: [f64; 3], unit: &str| -> String {
                let n = if dim == 2 { 2 } else { 3 };
                format!(
                    "({})",
                    x[..n]
                        .iter()
                        .map(|v| format!("{} {unit}", num(*v)))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            match style {
                "spring/self" => match (v(0), args.get(1).map_or("xyz", String::as_str)) {
                    (Some(k), axes) if axes == "xyz" || (dim == 2 && axes == "xy") => {
                        let _ = writeln!(
                            fixes,
                            "fix tether {fname} on {on} {{ k {} N/m }}",
                            num(k * u.stiffness())
                        );
                    }
                    _ => note(
                        &mut self.unmapped,
                        &f.cmd,
                        "a spring/self on some axes only: dmp's tether pulls on every axis",
                    ),
                },
                "viscous" => {
                    let Some(g) = v(0) else {
                        note(&mut self.unmapped, &f.cmd, "its damping is not a number");
                        continue;
                    };
                    let mut scale = vec![1.0; nt + 1];
                    let mut k = 1;
                    while k + 2 < args.len() + 1 && args.get(k).map(String::as_str) == Some("scale")
                    {
                        if let (Some(t), Some(r)) = (
                            args.get(k + 1).and_then(|x| x.parse::<usize>().ok()),
                            v(k + 2),
                        ) {
                            if t <= nt {
                                scale[t] = r;
                            }
                        }
                        k += 3;
                    }
                    if scale.iter().all(|&s| s == 1.0) {
                        let _ = writeln!(
                            fixes,
                            "fix drag {fname} on {on} {{ gamma {} kg/s }}",
                            num(g * u.damping())
                        );
                    } else {
                        for t in 1..=nt {
                            let sub: BTreeSet<u64> = d
                                .atoms
                                .iter()
                                .filter(|a| a.kind == t && ids.contains(&a.id))
                                .map(|a| a.id)
                                .collect();
                            if !sub.is_empty() {
                                let on = on_of(
                                    &format!("{}_{}", f.group, names[t]),
                                    &sub,
                                    &mut groups_used,
                                );
                                let _ = writeln!(
                                    fixes,
                                    "fix drag {fname}_{} on {on} {{ gamma {} kg/s }}",
                                    names[t],
                                    num(g * scale[t] * u.damping())
                                );
                            }
                        }
                    }
                }
                "addforce" => match (v(0), v(1), v(2)) {
                    (Some(x), Some(y), Some(z)) if args.len() == 3 => {
                        let _ = writeln!(
                            fixes,
                            "fix force {fname} on {on} {{ force {} }}",
                            vec3([x * u.force(), y * u.force(), z * u.force()], "N")
                        );
                    }
                    _ => note(
                        &mut self.unmapped,
                        &f.cmd,
                        "an addforce with variables or keywords: dmp's force is constant",
                    ),
                },
                "gravity" => match (v(0), args.get(1).map(String::as_str), v(2), v(3), v(4)) {
                    (Some(m), Some("vector"), Some(x), Some(y), Some(z))
                        if (x * x + y * y + z * z) > 0.0 =>
                    {
                        let n = (x * x + y * y + z * z).sqrt();
                        let a = m * u.force() / u.mass;
                        let _ = writeln!(
                            fixes,
                            "fix accel {fname} on {on} {{ accel {} }}",
                            vec3([a * x / n, a * y / n, a * z / n], "m/s^2")
                        );
                    }
                    _ => note(
                        &mut self.unmapped,
                        &f.cmd,
                        "gravity other than `vector`: not mapped",
                    ),
                },
                "langevin" => {
                    let (Some(t0), Some(t1), Some(damp)) = (v(0), v(1), v(2)) else {
                        note(
                            &mut self.unmapped,
                            &f.cmd,
                            "its temperature is not a number",
                        );
                        continue;
                    };
                    if t0 != t1 {
                        note(
                            &mut self.unmapped,
                            &f.cmd,
                            "a temperature ramp: dmp's bath holds Tstart",
                        );
                    }
                    let mut scale = vec![1.0; nt + 1];
                    let mut k = 4;
                    while k < args.len() {
                        match args[k].as_str() {
                            "scale" => {
                                if let (Some(t), Some(r)) = (
                                    args.get(k + 1).and_then(|x| x.parse::<usize>().ok()),
                                    v(k + 2),
                                ) {
                                    if t <= nt {
                                        scale[t] = r;
                                    }
                                }
                                k += 3;
                            }
                            "zero" | "tally" | "gjf" | "omega" | "angmom" => {
                                if args.get(k + 1).is_some_and(|x| x != "no") {
                                    note(
                                        &mut self.unmapped,
                                        &f.cmd,
                                        format!("`{}`: not mapped", args[k]),
                                    );
                                }
                                k += 2;
                            }
                            _ => k += 1,
                        }
                    }
                    note(&mut self.unmapped, &f.cmd, "mapped to dmp's Langevin bath (exact OBABO half steps, other random numbers): the same statistics, not the same trajectory");
                    for t in 1..=nt {
                        let sub: BTreeSet<u64> = d
                            .atoms
                            .iter()
                            .filter(|a| a.kind == t && mobile.contains(&a.id))
                            .map(|a| a.id)
                            .collect();
                        let Some(m) = d.masses[t - 1] else { continue };
                        if sub.is_empty() {
                            continue;
                        }
                        let on =
                            on_of(&format!("{}_{}", f.group, names[t]), &sub, &mut groups_used);
                        let gamma = m * u.mass / (damp * u.time * scale[t]);
                        let _ = writeln!(
                            fixes,
                            "fix langevin {fname}_{} on {on} {{ temperature {} K; gamma {} kg/s }}",
                            names[t],
                            num(t0 * u.temperature),
                            num(gamma)
                        );
                    }
                }
                "wall/reflect" => {
                    let mut ok = mobile.len()
                        == (0..d.atoms.len())
                            .filter(|&k| !frozen(d.atoms[k].id))
                            .count();
                    let mut sides = [[false; 2]; 3];
                    let mut k = 0;
                    while k + 1 < args.len() {
                        let face = args[k].as_str();
                        let axis = match face.as_bytes().first() {
                            Some(b'x') => 0,
                            Some(b'y') => 1,
                            Some(b'z') => 2,
                            _ => {
                                ok = false;
                                break;
                            }
                        };
                        let at = &args[k + 1];
                        let edge = if face.ends_with("lo") {
                            d.bounds[axis][0]
                        } else {
                            d.bounds[axis][1]
                        };
                        if at == "EDGE" || at.parse::<f64>() == Ok(edge) {
                            sides[axis][usize::from(face.ends_with("hi"))] = true;
                        } else {
                            ok = false;
                        }
                        k += 2;
                    }
                    if ok && sides.iter().all(|s| s[0] == s[1]) {
                        for a in 0..3 {
                            reflect[a] |= sides[a][0];
                        }
                    } else {
                        note(&mut self.unmapped, &f.cmd, "reflecting walls on one side, inside the box or on some particles only: dmp reflects at both bounds of an axis, for every particle");
                    }
                }
                _ => note(
                    &mut self.unmapped,
                    &f.cmd,
                    format!("fix style `{style}`: not mapped"),
                ),
            }
        }

        // The scene block.
        // `data.NAME` (LAMMPS's examples) or `NAME.data`.
        let stem = self.opts.name.clone().or_else(|| {
            let f = self.data_path.file_name()?.to_string_lossy().to_string();
            Some(match f.strip_prefix("data.") {
                Some(rest) if !rest.is_empty() => rest.to_string(),
                _ => self.data_path.file_stem()?.to_string_lossy().to_string(),
            })
        });
        let name = stem
            .as_deref()
            .and_then(dmp_name)
            .unwrap_or_else(|| "imported".into());
        let mut scene = String::new();
        let _ = writeln!(scene, "scene {name} {{\n  dimension {dim}");
        for k in 0..dim {
            let axis = ["x", "y", "z"][k];
            let b = st.boundary[k].as_str();
            let kind = if reflect[k] {
                "reflect"
            } else if b.starts_with('p') {
                "periodic"
            } else {
                "open"
            };
            if b.len() > 1 && !b.starts_with('p') && !reflect[k] {
                note_boundary(&mut self.ignored, &file, axis, b);
            }
            let (lo, hi) = (u.len(d.bounds[k][0]), u.len(d.bounds[k][1]));
            if kind == "periodic"
                && max_cut > 0.0
                && hi - lo < 2.0 * (max_cut + st.skin.unwrap_or(0.3 * max_cut))
            {
                self.unmapped.push(Unmapped {
                    at: file.clone(),
                    text: format!("{axis} {} {}", d.bounds[k][0], d.bounds[k][1]),
                    why: "a periodic axis shorter than twice the cutoff and skin: dmp's minimum image needs it longer (the run will refuse it)".into(),
                });
            }
            let _ = writeln!(scene, "  {axis} {} m .. {} m, {kind}", num(lo), num(hi));
        }
        let dt = u.dur(st.timestep.unwrap_or(u.default_timestep));
        let steps = st.run.as_ref().map_or(0, |r| r.1);
        let _ = writeln!(scene, "  timestep {} s\n  steps {steps}", num(dt));
        if let Some(s) = st.skin {
            if s > 0.0 {
                let _ = writeln!(scene, "  skin {} m", num(s));
            }
        }
        let _ = writeln!(scene, "  output \"out/{name}\"\n}}");

        // Types.
        let mut types = String::new();
        for t in 1..=nt {
            if per_type[t] == 0 {
                continue;
            }
            let m = d.masses[t - 1].ok_or_else(|| LammpsError::Input {
                file: file.clone(),
                line: 1,
                message: format!(
                    "atom type {t} has no mass (no `Masses` row and no `mass` command)"
                ),
                help: None,
            })?;
            let _ = writeln!(
                types,
                "type {} {{ mass {} kg{} }}   // LAMMPS type {t}",
                names[t],
                num(m * u.mass),
                if type_frozen[t] { "; frozen" } else { "" }
            );
        }
        // Particles, grouped by type.
        let mut parts = String::new();
        let mut freeze: Vec<u64> = Vec::new();
        for t in 1..=nt {
            if per_type[t] == 0 {
                continue;
            }
            let _ = writeln!(
                parts,
                "// {}: LAMMPS type {t}, {} atoms",
                names[t], per_type[t]
            );
            for a in d.atoms.iter().filter(|a| a.kind == t) {
                let n = if dim == 2 { 2 } else { 3 };
                let at = a.x[..n]
                    .iter()
                    .map(|x| format!("{} m", num(u.len(*x))))
                    .collect::<Vec<_>>()
                    .join(", ");
                let v = velocity(a.id);
                let vel = if v != [0.0; 3] && !frozen(a.id) {
                    format!(
                        "; velocity ({})",
                        v[..n]
                            .iter()
                            .map(|x| format!("{} m/s", num(x * u.velocity())))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                } else {
                    String::new()
                };
                let _ = writeln!(
                    parts,
                    "particle a{} {{ at ({at}); type {}{vel} }}",
                    a.id, names[t]
                );
                if frozen(a.id) && !type_frozen[t] {
                    freeze.push(a.id);
                }
            }
        }
        if dim == 2 && d.atoms.iter().any(|a| a.x[2] != d.atoms[0].x[2]) {
            self.unmapped.push(Unmapped {
                at: file.clone(),
                text: "z coordinates".into(),
                why: "a 2-D model whose atoms differ in z: dmp's 2-D scenes have no z".into(),
            });
        }
        if !freeze.is_empty() {
            let _ = writeln!(fixes, "fix freeze still on {}", atom_list(&freeze));
        }
        let mut groups = String::new();
        for (g, ids) in &groups_used {
            let v: Vec<u64> = ids.iter().copied().collect();
            let _ = writeln!(groups, "group {g} = {}", atom_list(&v).replace(", ", " + "));
        }
        // Other groups of the script, for the user (and sensors).
        for (g, ids) in &st.groups {
            if g == "all"
                || groups_used.contains_key(g)
                || ids.is_empty()
                || selection(ids).1.is_some()
            {
                continue;
            }
            if let Some(n) = dmp_name(g) {
                if !taken.contains(&n) && !groups_used.contains_key(&n) && !atom_name(&n) {
                    let v: Vec<u64> = ids.iter().copied().collect();
                    let _ = writeln!(
                        groups,
                        "group {n} = {}   // LAMMPS group {g}",
                        atom_list(&v).replace(", ", " + ")
                    );
                }
            }
        }
        let mut pairs = String::new();
        let excl = if exclude.is_empty() {
            String::new()
        } else {
            format!("; exclude {}", exclude.join(", "))
        };
        for (k, (s, between, block)) in kernels.iter().enumerate() {
            let _ = writeln!(
                pairs,
                "pair {s} {s}_{} {between} {{ {block}{excl} }}",
                k + 1
            );
        }

        // Assemble: header, unmapped, ignored.
        let _ = writeln!(
            out,
            "// Imported by `dmp import lammps` from {}{} ({}: {} atoms, {} bonds, {} angles, {} dihedrals); units {} converted to SI.",
            file,
            opts_input(&self.opts),
            d.title,
            counts[0],
            counts[1],
            counts[2],
            counts[3],
            u.name
        );
        if self.unmapped.is_empty() {
            let _ = writeln!(
                out,
                "// Every command that acts on the trajectory is mapped."
            );
        } else {
            let _ = writeln!(out, "// Not mapped: the scene does not do what these ask.");
            for x in &self.unmapped {
                let _ = writeln!(out, "//   {}: {} — {}", x.at, x.text, x.why);
            }
        }
        if !self.ignored.is_empty() {
            let _ = writeln!(
                out,
                "// Ignored (outputs and performance settings: no effect on the trajectory):"
            );
            for x in &self.ignored {
                let _ = writeln!(out, "//   {}: {}", x.at, x.text);
            }
        }
        let _ = writeln!(out, "\n{scene}\n{types}");
        if !pairs.is_empty() {
            let _ = writeln!(out, "{pairs}");
        }
        if !fixes.is_empty() {
            let _ = writeln!(out, "{fixes}");
        }
        if !groups.is_empty() {
            let _ = writeln!(out, "{groups}");
        }
        if !topo.is_empty() {
            let _ = writeln!(out, "{topo}");
        }
        let _ = writeln!(
            out,
            "// The atoms: the language has no table of positions, so one `particle` per atom."
        );
        body.push_str(&parts);
        out.push_str(&body);
        Ok(Imported {
            scene: out,
            unmapped: self.unmapped,
            ignored: self.ignored,
            counts,
            units: u.name,
        })
    }
}

/// Whole molecules: positions unwrapped by their image flags on periodic
/// axes, then each bond made its minimum image (walking the bonds), so that
/// the distances the scene's builder measures are the bonds' own. Atoms in
/// place (flags 0, bonds shorter than half the box) keep their coordinates
/// bit for bit.
fn unwrap(d: &mut DataFile, boundary: &[String; 3], dim: usize) {
    let periodic: Vec<bool> = (0..3)
        .map(|k| k < dim && boundary[k].starts_with('p'))
        .collect();
    let len: Vec<f64> = (0..3).map(|k| d.bounds[k][1] - d.bounds[k][0]).collect();
    for a in &mut d.atoms {
        for k in 0..3 {
            if periodic[k] && a.image[k] != 0 {
                a.x[k] += a.image[k] as f64 * len[k];
            }
        }
    }
    if d.bonds.is_empty() || !periodic.iter().any(|&p| p) {
        return;
    }
    let index: HashMap<u64, usize> = d.atoms.iter().enumerate().map(|(k, a)| (a.id, k)).collect();
    let mut nb: Vec<Vec<usize>> = vec![Vec::new(); d.atoms.len()];
    for b in &d.bonds {
        if let (Some(&i), Some(&j)) = (index.get(&b.atoms[0]), index.get(&b.atoms[1])) {
            nb[i].push(j);
            nb[j].push(i);
        }
    }
    let mut seen = vec![false; d.atoms.len()];
    for start in 0..d.atoms.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let mut stack = vec![start];
        while let Some(i) = stack.pop() {
            for &j in &nb[i] {
                if seen[j] {
                    continue;
                }
                seen[j] = true;
                for k in 0..3 {
                    if periodic[k] {
                        let m = ((d.atoms[j].x[k] - d.atoms[i].x[k]) / len[k]).round();
                        if m != 0.0 {
                            d.atoms[j].x[k] -= m * len[k];
                        }
                    }
                }
                stack.push(j);
            }
        }
    }
}

fn note_boundary(list: &mut Vec<Unmapped>, file: &str, axis: &str, b: &str) {
    list.push(Unmapped {
        at: file.to_string(),
        text: format!("boundary {b} on {axis}"),
        why: "a mixed boundary: taken as open".into(),
    });
}

fn opts_input(o: &Options) -> String {
    match &o.input {
        Some(p) => format!(" and {}", p.display()),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_follow_shared_atoms_either_way() {
        let bonds = [[1, 2], [3, 2], [3, 4], [7, 8]];
        let c = chains(&bonds);
        assert_eq!(c.len(), 2);
        assert!(
            c[0] == vec![1, 2, 3, 4] || c[0] == vec![4, 3, 2, 1],
            "{c:?}"
        );
        // A ring of angles closes on itself.
        let angles = [[4, 1, 2], [1, 2, 3], [2, 3, 4], [3, 4, 1]];
        let c = chains(&angles);
        assert_eq!(c.len(), 1, "{c:?}");
        assert_eq!(c[0].len(), 6, "{c:?}");
        let mut got: Vec<[u64; 3]> = c[0].windows(3).map(|w| [w[0], w[1], w[2]]).collect();
        got.iter_mut().for_each(|t| {
            if t[0] > t[2] {
                t.reverse()
            }
        });
        got.sort();
        let mut want: Vec<[u64; 3]> = angles.to_vec();
        want.iter_mut().for_each(|t| {
            if t[0] > t[2] {
                t.reverse()
            }
        });
        want.sort();
        assert_eq!(got, want);
    }

    /// Write `files` into a fresh folder and import its `d.data` with `in.x`.
    fn import_files(
        name: &str,
        files: &[(&str, &str)],
        lj: Option<LjScale>,
    ) -> Result<Imported, LammpsError> {
        let dir = std::env::temp_dir().join(format!("dmp-import-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp folder");
        for (f, text) in files {
            std::fs::write(dir.join(f), text).expect("write");
        }
        let r = import(&Options {
            data: dir.join("d.data"),
            input: files
                .iter()
                .any(|f| f.0 == "in.x")
                .then(|| dir.join("in.x")),
            lj,
            ..Options::default()
        });
        let _ = std::fs::remove_dir_all(&dir);
        r
    }

    const DATA: &str = "t\n\n4 atoms\n3 bonds\n2 angles\n\n3 atom types\n1 bond types\n1 angle types\n\n0 40 xlo xhi\n0 40 ylo yhi\n-1 1 zlo zhi\n\nMasses\n\n1 12.0 # carbon\n2 1.0\n3 1.0\n\nAtoms # molecular\n\n1 1 1 1 1 0\n2 1 1 2.5 1 0\n3 1 2 4 1 0\n4 1 3 39.5 1 0 -1 0 0\n\nBonds\n\n1 1 1 2\n2 1 2 3\n3 1 3 4\n\nAngles\n\n1 1 1 2 3\n2 1 2 3 4\n";

    #[test]
    fn units_styles_and_exclusions_come_in() {
        let input = "units real\ndimension 2\natom_style molecular\nread_data d.data\n\
            pair_style lj/cut 10.0\npair_coeff * * 0.1 3.0\npair_coeff 1 3 0.2 3.5 8.0\n\
            neigh_modify exclude type 2 2\nbond_style harmonic\nbond_coeff 1 100.0 1.5\n\
            angle_style harmonic\nangle_coeff 1 50.0 120.0\nspecial_bonds lj 0 0 1\n\
            group heavy type 1\nfix 1 all nve\nfix 2 heavy spring/self 5.0\ntimestep 2.0\nrun 100\n";
        let im =
            import_files("units", &[("d.data", DATA), ("in.x", input)], None).expect("imports");
        let s = &im.scene;
        // kcal/mol → J, Å → m: 0.1 kcal/mol = 6.947695e-22 J.
        let kcal = 4184.0 / 6.02214076e23;
        assert!(
            s.contains(&format!("epsilon {} J; sigma 3e-10 m", num(0.1 * kcal))),
            "{s}"
        );
        assert!(
            s.contains(&format!(
                "epsilon {} J; sigma 3.5e-10 m; rc 8e-10 m",
                num(0.2 * kcal)
            )),
            "{s}"
        );
        // K = k/2 for bonds and angles; the spring/self's K is k.
        let stiff = kcal / 1e-10 / 1e-10;
        assert!(
            s.contains(&format!(
                "k {} N/m; length 1.5e-10 m",
                num(2.0 * 100.0 * stiff)
            )),
            "{s}"
        );
        assert!(
            s.contains(&format!(
                "k {} J; theta0 {} rad; sin_floor 1e-3",
                num(100.0 * kcal),
                num(120.0 / 180.0 * std::f64::consts::PI)
            )),
            "{s}"
        );
        assert!(
            s.contains(&format!(
                "fix tether f2 on type(heavy) {{ k {} N/m }}",
                num(5.0 * stiff)
            )),
            "{s}"
        );
        assert!(s.contains("exclude bonded, angles"), "{s}");
        assert!(
            s.contains("timestep 2e-15 s") && s.contains("steps 100"),
            "{s}"
        );
        // 2-2 excluded; the pair 2-2 appears in no kernel.
        assert!(!s.contains("between type(t2), type(t2)"), "{s}");
        // Atom 4 is unwrapped by its image flag (x = 39.5 − 40 Å): its bond
        // to atom 3 is then 4.5 Å, not 35.5 Å.
        assert!(s.contains("particle a4 { at (-5e-11 m, 1e-10 m)"), "{s}");
        // Only LAMMPS's unshifted energies differ.
        assert_eq!(im.unmapped.len(), 1, "{:#?}", im.unmapped);
        assert!(im.unmapped[0].why.contains("shift no"));
        // The scene builds.
        let src = crate::model::load_str("i.dmp", s).expect("parses");
        let m = src.nominal().expect("builds");
        assert_eq!(
            (m.particles.len(), m.bonds.len(), m.angles.len()),
            (4, 3, 2)
        );
    }

    #[test]
    fn what_cannot_be_read_or_mapped_is_said_with_its_line() {
        // lj units without scales.
        let e = import_files(
            "lj",
            &[
                ("d.data", DATA),
                ("in.x", "atom_style molecular\nread_data d.data\n"),
            ],
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("`units lj` is reduced units"), "{e}");
        let scale = Some(LjScale {
            sigma: 1e-9,
            epsilon: 1e-21,
            mass: 1e-26,
        });
        // An unknown variable, at its line.
        let e = import_files(
            "var",
            &[
                ("d.data", DATA),
                (
                    "in.x",
                    "units si\natom_style molecular\nread_data d.data\npair_style soft ${rc}\n",
                ),
            ],
            scale,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("in.x:4:") && e.contains("`rc` is not defined"),
            "{e}"
        );
        // A triclinic box.
        let tilted = DATA.replace("-1 1 zlo zhi\n", "-1 1 zlo zhi\n1 0 0 xy xz yz\n");
        let e = import_files("tilt", &[("d.data", &tilted)], scale)
            .unwrap_err()
            .to_string();
        assert!(e.contains("d.data:14:") && e.contains("triclinic"), "{e}");
        // Commands that are not mapped are listed with their line.
        let im = import_files(
            "unmapped",
            &[("d.data", DATA), ("in.x", "units lj\natom_style molecular\nread_data d.data\nvelocity all create 1.0 1234\nfix 1 all nvt temp 1 1 1\nfix 2 all momentum 1 linear 1 1 1\nkspace_style ewald 1e-4\ndump 1 all atom 10 x.dump\nrun 10\n")],
            scale,
        )
        .expect("imports");
        let lines: Vec<&str> = im
            .unmapped
            .iter()
            .map(|u| u.at.rsplit(':').next().unwrap_or(""))
            .collect();
        for l in ["4", "5", "6", "7"] {
            assert!(lines.contains(&l), "line {l}: {:#?}", im.unmapped);
        }
        assert!(
            im.scene.contains("in.x:8: dump 1 all atom 10 x.dump"),
            "{}",
            im.scene
        );
        // Without bond and angle styles, the topology is listed too.
        assert!(
            im.unmapped.iter().any(|u| u.text == "3 bonds"),
            "{:#?}",
            im.unmapped
        );
    }

    #[test]
    fn type_ranges() {
        assert_eq!(type_range("*", 5), Some((1, 5)));
        assert_eq!(type_range("2*", 5), Some((2, 5)));
        assert_eq!(type_range("*3", 5), Some((1, 3)));
        assert_eq!(type_range("4", 5), Some((4, 4)));
        assert_eq!(type_range("6", 5), None);
    }
}
