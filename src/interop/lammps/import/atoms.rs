//! The commands that read the atoms and act on them: `read_data`,
//! `group`, `fix`, `velocity`, `displace_atoms`.

use std::collections::{BTreeSet, HashMap};
use std::path::Path;

use super::{note, Coeff, Fix, Importer, Unmapped, OUTPUT_FIXES};
use crate::interop::lammps::data;
use crate::interop::lammps::input::Command;
use crate::interop::lammps::LammpsError;

impl Importer {
    pub(super) fn read_data(&mut self, c: &Command) -> Result<(), LammpsError> {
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

    pub(super) fn group(&mut self, c: &Command) -> Result<(), LammpsError> {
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

    pub(super) fn fix(&mut self, c: &Command) -> Result<(), LammpsError> {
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

    /// The types a group is exactly made of, if it is made of whole types.
    pub(super) fn types_of(&self, g: &str) -> Option<Vec<usize>> {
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

    pub(super) fn velocity(&mut self, c: &Command) -> Result<(), LammpsError> {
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

    pub(super) fn displace(&mut self, c: &Command) -> Result<(), LammpsError> {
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
