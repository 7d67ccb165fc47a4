//! `bond`: a potential of the bond registry, or a rigid constraint.

use crate::syntax::ast::{self};

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::props::Props;
use super::super::types::*;
use crate::potentials::bond::{self, Bond as BondPotential};
use crate::potentials::Entry;

impl<'a> Builder<'a> {
    /// `bond STYLE`: a potential of the bond registry per pair of particles,
    /// at rest at the pair's initial distance unless `length` says
    /// otherwise; or a rigid constraint.
    pub(in crate::model) fn bond(
        &mut self,
        i: &'a ast::Interaction,
        p: &mut Props<'a>,
        scope: &Scope,
        active: bool,
    ) {
        let entry = Entry::find(BondPotential::REGISTRY, &i.style.name);
        let params = entry.map_or(bond::RIGID_PARAMS, |e| e.params);
        let values = self.potential_values(p, params, scope);
        let pairs = self.topology(p, 2, scope);
        let (Some(values), Some(pairs)) = (values, pairs) else {
            return;
        };
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Bond, active) else {
            return;
        };
        for w in pairs {
            let (a, b) = (w[0], w[1]);
            let r = super::super::geometry::distance(
                self.particles.position[a as usize],
                self.particles.position[b as usize],
            );
            let at_rest = values.at_rest(r);
            // The rest length, or the initial one for a potential without
            // (FENE).
            let r0 = if params.iter().any(|p| p.key == "length") {
                at_rest.or_rest("length")
            } else {
                r
            };
            if r0 <= 0.0 || a == b {
                self.error(catalogue::zero_length_bond(i.span, a, b));
                return;
            }
            let style = match entry {
                Some(e) => match (e.build)(&at_rest) {
                    Ok(pot) => BondStyle::Potential(pot),
                    Err(why) => return self.refused(i, why),
                },
                None => BondStyle::Rigid { r0 },
            };
            self.model.bonds.push(Bond {
                i: a,
                j: b,
                interaction: id,
                style,
            });
        }
    }
}
