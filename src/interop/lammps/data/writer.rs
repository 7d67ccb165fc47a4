//! Writing a data file as `read_data` reads it.

use std::fmt::Write as _;

use super::{DataFile, Topo};
use crate::interop::lammps::num;

impl DataFile {
    /// The file as LAMMPS's `read_data` reads it: the header, `Masses` (with
    /// the type names as comments), `Atoms # style` (no image flags),
    /// `Velocities` and the topology sections present. Numbers are written
    /// with the shortest text that reads back to the same `f64`.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{}\n", self.title);
        let _ = writeln!(s, "{} atoms", self.atoms.len());
        for (n, w) in [
            (self.bonds.len(), "bonds"),
            (self.angles.len(), "angles"),
            (self.dihedrals.len(), "dihedrals"),
            (self.impropers.len(), "impropers"),
        ] {
            if n > 0 {
                let _ = writeln!(s, "{n} {w}");
            }
        }
        let _ = writeln!(s, "\n{} atom types", self.atom_types);
        for (n, w) in [
            (self.bond_types, "bond"),
            (self.angle_types, "angle"),
            (self.dihedral_types, "dihedral"),
            (self.improper_types, "improper"),
        ] {
            if n > 0 {
                let _ = writeln!(s, "{n} {w} types");
            }
        }
        s.push('\n');
        for (k, a) in ["x", "y", "z"].iter().enumerate() {
            let _ = writeln!(
                s,
                "{} {} {a}lo {a}hi",
                num(self.bounds[k][0]),
                num(self.bounds[k][1])
            );
        }
        s.push_str("\nMasses\n\n");
        for (t, m) in self.masses.iter().enumerate() {
            let _ = write!(s, "{} {}", t + 1, num(m.unwrap_or(1.0)));
            match &self.type_names[t] {
                Some(c) => {
                    let _ = writeln!(s, " # {c}");
                }
                None => s.push('\n'),
            }
        }
        let _ = writeln!(s, "\nAtoms # {}\n", self.style.name());
        for a in &self.atoms {
            let _ = write!(s, "{}", a.id);
            if self.style.has_molecule() {
                let _ = write!(s, " {}", a.molecule);
            }
            let _ = write!(s, " {}", a.kind);
            if self.style.has_charge() {
                let _ = write!(s, " {}", num(a.charge));
            }
            let _ = writeln!(s, " {} {} {}", num(a.x[0]), num(a.x[1]), num(a.x[2]));
        }
        if !self.velocities.is_empty() {
            s.push_str("\nVelocities\n\n");
            for (id, v) in &self.velocities {
                let _ = writeln!(s, "{id} {} {} {}", num(v[0]), num(v[1]), num(v[2]));
            }
        }
        fn section<const N: usize>(s: &mut String, name: &str, rows: &[Topo<N>]) {
            if rows.is_empty() {
                return;
            }
            let _ = writeln!(s, "\n{name}\n");
            for t in rows {
                let _ = write!(s, "{} {}", t.id, t.kind);
                for a in t.atoms {
                    let _ = write!(s, " {a}");
                }
                s.push('\n');
            }
        }
        section(&mut s, "Bonds", &self.bonds);
        section(&mut s, "Angles", &self.angles);
        section(&mut s, "Dihedrals", &self.dihedrals);
        section(&mut s, "Impropers", &self.impropers);
        s
    }
}
