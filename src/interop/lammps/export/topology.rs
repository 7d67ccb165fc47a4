//! Bonds, angles and dihedrals as LAMMPS types (one per distinct style and
//! coefficients), the check that dmp's `exclude angles` is LAMMPS's 1–3
//! exclusion, and the `*_style` and `*_coeff` lines.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use super::coeffs::{angle_coeffs, bond_coeffs, dihedral_coeffs};
use super::refusals::refuse;
use super::Exporter;
use crate::interop::lammps::data::Topo;
use crate::model::BondStyle;
use crate::potentials::angle::Angle;

/// The 0-based index of `c` among `types`, added if new.
fn type_index(types: &mut Vec<(&'static str, String)>, c: (&'static str, String)) -> usize {
    match types.iter().position(|x| *x == c) {
        Some(t) => t,
        None => {
            types.push(c);
            types.len() - 1
        }
    }
}

impl Exporter<'_> {
    /// The active bonds, angles and dihedrals with their LAMMPS types.
    pub(super) fn topology(&mut self) {
        let model = self.model;
        for b in &model.bonds {
            match b.style {
                BondStyle::Rigid { .. } => self.errors.push(refuse(
                    self.span_of(b.interaction),
                    "a rigid bond (SHAKE/RATTLE to 1e-12)",
                    "LAMMPS's `fix rattle` holds bonds to its own tolerance and algorithm, not dmp's; use `bond harmonic` with a stiff k to export",
                )),
                BondStyle::Potential(p) => {
                    if !self.active(b.interaction) {
                        continue;
                    }
                    let t = type_index(&mut self.bond_types, bond_coeffs(&p));
                    self.bonds.push(Topo {
                        id: self.bonds.len() as u64 + 1,
                        kind: t + 1,
                        atoms: [b.i as u64 + 1, b.j as u64 + 1],
                        line: 0,
                    });
                }
            }
        }
        let (mut unfloored, mut other_floor) = (0usize, 0usize);
        for a in &model.angles {
            if !self.active(a.interaction) {
                continue;
            }
            if let Angle::Harmonic(h) = a.potential {
                if h.sin_floor == 0.0 {
                    unfloored += 1;
                } else if h.sin_floor != 1e-3 {
                    other_floor += 1;
                }
            }
            let c = match angle_coeffs(&a.potential) {
                Ok(c) => c,
                Err((message, help)) => {
                    self.errors
                        .push(refuse(self.span_of(a.interaction), message, help));
                    continue;
                }
            };
            let t = type_index(&mut self.angle_types, c);
            self.angles.push(Topo {
                id: self.angles.len() as u64 + 1,
                kind: t + 1,
                atoms: [a.i as u64 + 1, a.j as u64 + 1, a.l as u64 + 1],
                line: 0,
            });
        }
        if unfloored > 0 {
            self.notes.push(format!(
                "{unfloored} harmonic angle(s) without `sin_floor 1e-3`: LAMMPS replaces sin θ by 1e-3 where smaller, so their forces differ from dmp's wherever a joint is within 0.06° of straight (or folded); write `sin_floor 1e-3` to follow LAMMPS exactly"
            ));
        }
        if other_floor > 0 {
            self.notes.push(format!(
                "{other_floor} harmonic angle(s) with a `sin_floor` other than LAMMPS's 1e-3: their forces differ where sin θ is below the larger floor"
            ));
        }
        for d in &model.dihedrals {
            if !self.active(d.interaction) {
                continue;
            }
            let c = match dihedral_coeffs(&d.potential) {
                Ok(c) => c,
                Err((message, help)) => {
                    self.errors
                        .push(refuse(self.span_of(d.interaction), message, help));
                    continue;
                }
            };
            let t = type_index(&mut self.dihedral_types, c);
            self.dihedrals.push(Topo {
                id: self.dihedrals.len() as u64 + 1,
                kind: t + 1,
                atoms: [
                    d.i as u64 + 1,
                    d.j as u64 + 1,
                    d.k as u64 + 1,
                    d.l as u64 + 1,
                ],
                line: 0,
            });
        }
    }

    /// LAMMPS's special neighbours come from the bonds, dmp's `exclude
    /// angles` are the outer pairs of the angles: they must agree.
    pub(super) fn exclusions(&mut self) {
        let (n, exclusion, kernels) = (self.n, &self.exclusion, &self.kernels);
        let (bonds, angles) = (&self.bonds, &self.angles);
        if exclusion.angles && !kernels.is_empty() {
            let mut nb: Vec<BTreeSet<u64>> = vec![BTreeSet::new(); n + 1];
            for b in bonds {
                nb[b.atoms[0] as usize].insert(b.atoms[1]);
                nb[b.atoms[1] as usize].insert(b.atoms[0]);
            }
            let mut from_bonds = BTreeSet::new();
            for (j, set) in nb.iter().enumerate() {
                for &i in set {
                    for &l in set {
                        if i < l && !nb[i as usize].contains(&l) && i != l {
                            from_bonds.insert((i, l));
                        }
                    }
                }
                let _ = j;
            }
            let from_angles: BTreeSet<(u64, u64)> = angles
                .iter()
                .map(|a| (a.atoms[0].min(a.atoms[2]), a.atoms[0].max(a.atoms[2])))
                .filter(|(i, l)| !nb[*i as usize].contains(l))
                .collect();
            if from_bonds != from_angles {
                self.errors.push(refuse(
                    self.span_of(kernels[0].0.interaction),
                    "`exclude angles`: the angles' outer pairs are not the bonds' 1–3 neighbours",
                    "LAMMPS's `special_bonds` finds 1–3 pairs from the bonds; export when every two-bond path carries an angle and every angle runs along two bonds",
                ));
            }
        }
    }
}

/// The style and coefficient lines of one family (`what`: bond, angle or
/// dihedral), `hybrid` when its types differ in style.
pub(super) fn style_lines(s: &mut String, what: &str, types: &[(&str, String)]) {
    if types.is_empty() {
        return;
    }
    let hybrid = types.iter().any(|t| t.0 != types[0].0);
    let mut all: Vec<&str> = types.iter().map(|t| t.0).collect();
    all.sort_unstable();
    all.dedup();
    if hybrid {
        let _ = writeln!(
            s,
            "{what}_style{} hybrid {}",
            " ".repeat(10 - what.len()),
            all.join(" ")
        );
    } else {
        let _ = writeln!(
            s,
            "{what}_style{} {}",
            " ".repeat(10 - what.len()),
            types[0].0
        );
    }
    for (k, (st, c)) in types.iter().enumerate() {
        let _ = writeln!(
            s,
            "{what}_coeff{} {} {}{c}",
            " ".repeat(10 - what.len()),
            k + 1,
            if hybrid {
                format!("{st} ")
            } else {
                String::new()
            }
        );
    }
}
