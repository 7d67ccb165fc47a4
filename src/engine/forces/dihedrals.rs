//! The dihedral loop: every active torsion i–j–k–l adds its forces
//! ([`crate::potentials::dihedral::Torsion`]) to the four particles, the
//! bonds taken as minimum images in periodic boxes.

use crate::model::Model;
use crate::potentials::dihedral::{Dihedral, Torsion};
use crate::potentials::vector::V3;

use super::super::geometry::Geometry;

/// A dihedral potential on a chain of four particles.
#[derive(Debug, Clone, Copy)]
pub struct DihedralTerm {
    /// The chain i, j, k, l.
    pub p: [u32; 4],
    /// The potential.
    pub potential: Dihedral,
    /// Model interaction index.
    pub interaction: u32,
}

/// The model's dihedrals, compiled.
pub(super) fn compile(model: &Model) -> Vec<DihedralTerm> {
    model
        .dihedrals
        .iter()
        .map(|d| DihedralTerm {
            p: [d.i, d.j, d.k, d.l],
            potential: d.potential,
            interaction: d.interaction,
        })
        .collect()
}

/// Add the forces (N) of the active dihedrals to the mobile particles
/// (`frozen` ones receive none); returns their energy, J.
pub(super) fn apply(
    terms: &[DihedralTerm],
    pos: &[V3],
    force: &mut [V3],
    frozen: &[bool],
    geom: &Geometry,
    active: &[bool],
) -> f64 {
    let mut energy = 0.0;
    for t in terms {
        if !active[t.interaction as usize] {
            continue;
        }
        let [i, j, k, l] = t.p.map(|x| x as usize);
        let torsion = Torsion::new(
            geom.delta(pos[j], pos[i]),
            geom.delta(pos[k], pos[j]),
            geom.delta(pos[l], pos[k]),
        );
        let (e, g) = t.potential.eval(torsion.angle());
        energy += e;
        for (p, f) in [i, j, k, l].into_iter().zip(torsion.forces(g)) {
            if !frozen[p] {
                let a = &mut force[p];
                a[0] += f[0];
                a[1] += f[1];
                a[2] += f[2];
            }
        }
    }
    energy
}
