//! The files: the data file (particle i as atom i + 1, the classes as
//! types) and the input script, its sections in LAMMPS's order.

use std::fmt::Write as _;

use super::domain::Domain;
use super::topology::style_lines;
use super::{Exporter, DUMP_LAST, DUMP_STEP0};
use crate::interop::lammps::data::{Atom, AtomStyle, DataFile};
use crate::interop::lammps::num;

impl Exporter<'_> {
    /// `data.lammps`: atomic, or molecular when there is topology.
    pub(super) fn data_file(&self, dom: &Domain) -> DataFile {
        let (model, n, classes, types) = (self.model, self.n, &self.classes, &self.types);
        let (bonds, angles, dihedrals) = (&self.bonds, &self.angles, &self.dihedrals);
        let (bond_types, angle_types, dihedral_types) =
            (&self.bond_types, &self.angle_types, &self.dihedral_types);
        let sc = &model.scene;
        let style = if bonds.is_empty() && angles.is_empty() && dihedrals.is_empty() {
            AtomStyle::Atomic
        } else {
            AtomStyle::Molecular
        };
        DataFile {
            title: format!(
                "LAMMPS data file of dmp scene `{}` (units si), written by dmp export lammps",
                sc.name
            ),
            style,
            atom_types: classes.len(),
            bond_types: bond_types.len(),
            angle_types: angle_types.len(),
            dihedral_types: dihedral_types.len(),
            improper_types: 0,
            bounds: dom.bounds,
            tilt: [0.0; 3],
            tilt_line: None,
            masses: classes
                .iter()
                .map(|c| Some(model.types[c.kind as usize].mass))
                .collect(),
            type_names: classes
                .iter()
                .map(|c| {
                    let t = &model.types[c.kind as usize];
                    Some(format!(
                        "dmp type `{}`{}{}",
                        t.name,
                        if c.frozen { ", frozen" } else { "" },
                        if c.sides != 0 {
                            format!(", kernel sides {:#b}", c.sides)
                        } else {
                            String::new()
                        }
                    ))
                })
                .collect(),
            atoms: (0..n)
                .map(|i| Atom {
                    id: i as u64 + 1,
                    molecule: 0,
                    kind: types[i],
                    charge: 0.0,
                    x: dom.pos[i],
                    image: [0; 3],
                    line: 0,
                })
                .collect(),
            velocities: if dom.vel.iter().any(|v| *v != [0.0; 3]) {
                (0..n).map(|i| (i as u64 + 1, dom.vel[i])).collect()
            } else {
                Vec::new()
            },
            bonds: bonds.clone(),
            angles: angles.clone(),
            dihedrals: dihedrals.clone(),
            impropers: Vec::new(),
            coeffs: Vec::new(),
            skipped: Vec::new(),
        }
    }

    /// `in.lammps`.
    pub(super) fn input(&self, dom: &Domain, data: &DataFile) -> String {
        let (model, classes, total) = (self.model, &self.classes, self.total);
        let (kernels, exclusion) = (&self.kernels, &self.exclusion);
        let sc = &model.scene;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# LAMMPS input of dmp scene `{}` (source hash {}), written by dmp export lammps.",
            sc.name, sc.hash
        );
        let _ = writeln!(
            s,
            "# lmp -in in.lammps writes {DUMP_STEP0} (the state and forces at step 0) and {DUMP_LAST} (after step {total}):"
        );
        let _ = writeln!(
            s,
            "# id x y z vx vy vz fx fy fz, SI, sorted by id; atom i + 1 is dmp's particle i."
        );
        for note in &self.notes {
            let _ = writeln!(s, "# note: {note}");
        }
        for (t, c) in classes.iter().enumerate() {
            let ty = &model.types[c.kind as usize];
            let _ = writeln!(
                s,
                "# type {}: dmp type `{}`{}",
                t + 1,
                ty.name,
                if c.frozen { " (frozen)" } else { "" }
            );
        }
        let _ = writeln!(s, "\nunits           si");
        let _ = writeln!(s, "dimension       {}", sc.dimension);
        let _ = writeln!(
            s,
            "boundary        {} {} {}",
            dom.boundary[0], dom.boundary[1], dom.boundary[2]
        );
        let _ = writeln!(s, "atom_style      {}", data.style.name());
        let _ = writeln!(s, "atom_modify     map array");
        let _ = writeln!(s, "read_data       data.lammps");

        let excluded_types = self.pair_lines(&mut s);
        if !data.bonds.is_empty() || !kernels.is_empty() {
            let w = |x: bool| if x { "0.0" } else { "1.0" };
            let _ = writeln!(
                s,
                "special_bonds   lj {} {} 1.0",
                w(exclusion.bonded && !kernels.is_empty()),
                w(exclusion.angles && !kernels.is_empty())
            );
        }
        style_lines(&mut s, "bond", &self.bond_types);
        style_lines(&mut s, "angle", &self.angle_types);
        style_lines(&mut s, "dihedral", &self.dihedral_types);

        let comm = (dom.cutoff + dom.skin).max(1.5 * dom.span_bonded + dom.skin);
        let nskin = if dom.skin > 0.0 {
            dom.skin
        } else {
            (0.1 * dom.scale).max(1e-12)
        };
        let _ = writeln!(s, "\nneighbor        {} bin", num(nskin));
        let _ = writeln!(s, "neigh_modify    every 1 delay 0 check yes");
        for (i, j) in &excluded_types {
            let _ = writeln!(s, "neigh_modify    exclude type {i} {j}");
        }
        if dom.span_bonded > 0.0 {
            let _ = writeln!(s, "comm_modify     cutoff {}", num(comm));
        }

        self.fix_lines(&mut s, &dom.walls);
        let _ = writeln!(s, "\ntimestep        {}", num(sc.timestep));
        let _ = writeln!(s, "thermo_style    custom step time pe ke etotal");
        let _ = writeln!(s, "thermo_modify   norm no format float %.17g");
        let _ = writeln!(s, "thermo          {}", total.clamp(1, 10000));
        self.run_lines(&mut s);
        s
    }
}
