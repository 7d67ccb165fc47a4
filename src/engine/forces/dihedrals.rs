//! The dihedral loop: every active torsion i–j–k–l adds its forces
//! ([`crate::potentials::dihedral::Torsion`]) to the four particles, the
//! bonds taken as minimum images in periodic boxes.

use crate::model::Model;
use crate::potentials::dihedral::{Dihedral, Torsion};
use crate::potentials::vector::{dot, V3};

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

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

/// Which particles receive forces: the mobile ones, and the `frozen` ones
/// too with `reaction` ([`super::Forces::enable_reaction`]).
#[derive(Clone, Copy)]
pub(super) struct Receives<'a> {
    pub frozen: &'a [bool],
    pub reaction: bool,
}

/// Add the forces (N) of the active dihedrals to the particles that
/// receive them; returns their energy, J. With `tally`,
/// also adds each torsion's energy to its interaction's slot and its
/// virial Σ_a (x_a − x_i) · f_a (J) to the second.
pub(super) fn apply(
    terms: &[DihedralTerm],
    pos: &[V3],
    force: &mut [V3],
    receives: Receives,
    geom: &Geometry,
    active: &[bool],
    mut tally: Option<(&mut [f64], &mut f64)>,
) -> f64 {
    let mut energy = 0.0;
    for t in terms {
        if !active[t.interaction as usize] {
            continue;
        }
        let [i, j, k, l] = t.p.map(|x| x as usize);
        let (b1, b2, b3) = (
            geom.delta(pos[j], pos[i]),
            geom.delta(pos[k], pos[j]),
            geom.delta(pos[l], pos[k]),
        );
        let torsion = Torsion::new(b1, b2, b3);
        let (e, g) = t.potential.eval(torsion.angle());
        energy += e;
        let forces = torsion.forces(g);
        if let Some((by, virial)) = tally.as_mut() {
            by[t.interaction as usize] += e;
            // The positions from x_i: b1, b1 + b2, b1 + b2 + b3 (the
            // forces sum to zero, so any origin gives the same virial).
            let xk = add(b1, b2);
            let xl = add(xk, b3);
            **virial += dot(b1, forces[1]) + dot(xk, forces[2]) + dot(xl, forces[3]);
        }
        for (p, f) in [i, j, k, l].into_iter().zip(forces) {
            if receives.reaction || !receives.frozen[p] {
                let a = &mut force[p];
                a[0] += f[0];
                a[1] += f[1];
                a[2] += f[2];
            }
        }
    }
    energy
}
