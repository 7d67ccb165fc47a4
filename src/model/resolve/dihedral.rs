//! `dihedral`: a potential of the dihedral registry on chains of four
//! particles (3-D scenes only).

use crate::syntax::ast::{self};

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::props::Props;
use super::super::types::*;
use crate::potentials::dihedral::{self, Dihedral as DihedralPotential};
use crate::potentials::Entry;

impl<'a> Builder<'a> {
    /// `dihedral STYLE`: a potential of the dihedral registry per chain
    /// i–j–k–l, at rest at the chain's initial torsion unless `phi0` says
    /// otherwise. A 2-D scene has no torsion (every chain is flat: φ is 0
    /// or 180°, and its forces leave the plane), so it is refused there.
    pub(in crate::model) fn dihedral(
        &mut self,
        i: &'a ast::Interaction,
        p: &mut Props<'a>,
        scope: &Scope,
        active: bool,
    ) {
        let Some(entry) = Entry::find(DihedralPotential::REGISTRY, &i.style.name) else {
            return;
        };
        if self.model.scene.dimension != 3 {
            self.error(catalogue::dihedral_not_3d(
                i.kind.span,
                self.model.scene.dimension,
            ));
            return;
        }
        let values = self.potential_values(p, entry.params, scope);
        let chains = self.topology(p, 4, scope);
        let (Some(values), Some(chains)) = (values, chains) else {
            return;
        };
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Dihedral, active) else {
            return;
        };
        for c in chains {
            let [a, b, d, e] =
                [c[0], c[1], c[2], c[3]].map(|x| self.particles.position[x as usize]);
            let potential = match (entry.build)(&values.at_rest(dihedral::dihedral(a, b, d, e))) {
                Ok(pot) => pot,
                Err(why) => return self.refused(i, why),
            };
            self.model.dihedrals.push(Dihedral {
                i: c[0],
                j: c[1],
                k: c[2],
                l: c[3],
                interaction: id,
                potential,
            });
        }
    }
}
