//! The commands that set up the run: units, styles and coefficients,
//! `special_bonds`, `neigh_modify`, `run`, … (each into the importer's `State`).

use super::{note, Coeff, Importer, Style, Unmapped, OUTPUT};
use crate::interop::lammps::data::{AtomStyle, DataFile};
use crate::interop::lammps::input::Command;
use crate::interop::lammps::units::Units;
use crate::interop::lammps::LammpsError;

/// `*`, `n`, `n*`, `*n`, `m*n` of 1..=max.
pub(super) fn type_range(w: &str, max: usize) -> Option<(usize, usize)> {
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
    pub(super) fn units(&self) -> Units {
        self.state
            .units
            .unwrap_or_else(|| Units::of("si", None).expect("si"))
    }

    pub(super) fn number(&self, c: &Command, w: &str, what: &str) -> Result<f64, LammpsError> {
        w.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| c.error(format!("{what}: `{w}` is not a number")))
    }

    pub(super) fn data(&self, c: &Command) -> Result<&DataFile, LammpsError> {
        self.state
            .data
            .as_ref()
            .ok_or_else(|| c.error("a command that needs the atoms before `read_data`"))
    }

    pub(super) fn set_units(&mut self, c: &Command, name: &str) -> Result<(), LammpsError> {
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

    pub(super) fn command(&mut self, c: &Command) -> Result<(), LammpsError> {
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
}
