//! `angle`: a potential of the angle registry on triples.

use crate::syntax::ast::{self};

use super::super::build::{Builder, Scope};
use super::super::props::Props;
use super::super::types::*;
use super::*;
use crate::potentials::angle::Angle as AnglePotential;
use crate::potentials::Entry;

impl<'a> Builder<'a> {
    /// `angle STYLE`: a potential of the angle registry per triple, at rest
    /// at the triple's initial angle unless `theta0` says otherwise.
    pub(in crate::model) fn angle(
        &mut self,
        i: &'a ast::Interaction,
        p: &mut Props<'a>,
        scope: &Scope,
        active: bool,
    ) {
        let Some(entry) = Entry::find(AnglePotential::REGISTRY, &i.style.name) else {
            return;
        };
        let values = self.potential_values(p, entry.params, scope);
        let triples = self.topology(p, 3, scope);
        let (Some(values), Some(triples)) = (values, triples) else {
            return;
        };
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Angle, active) else {
            return;
        };
        for t in triples {
            let [a, b, c] = [t[0], t[1], t[2]].map(|x| self.particles.position[x as usize]);
            let potential = match (entry.build)(&values.at_rest(angle_at(a, b, c))) {
                Ok(pot) => pot,
                Err(why) => return self.refused(i, why),
            };
            self.model.angles.push(Angle {
                i: t[0],
                j: t[1],
                l: t[2],
                interaction: id,
                potential,
            });
        }
    }
}
