//! `fix`: one-body fixes.

use crate::syntax::ast::{self};

use super::super::build::{Builder, Scope};
use super::super::catalogue::empty_group;
use super::super::props::Props;
use super::super::types::*;
use super::*;
use crate::potentials::fixes::Fix as FixPotential;
use crate::potentials::Entry;

impl<'a> Builder<'a> {
    pub(in crate::model) fn fix(
        &mut self,
        i: &'a ast::Interaction,
        p: &mut Props<'a>,
        scope: &Scope,
        active: bool,
    ) {
        // A set: naming a particle twice does not apply the fix twice.
        let on_prop = p.require(self, "on", "GROUP");
        let on_types = on_prop.and_then(|o| self.types_of_args(&o.args));
        let on = on_prop.and_then(|o| self.chain(o, scope)).map(dedupe);
        let entry = Entry::find(FixPotential::REGISTRY, &i.style.name);
        let values = entry.and_then(|e| self.potential_values(p, e.params, scope));
        let style = match (i.style.name.as_str(), entry) {
            ("langevin", _) => self.langevin(p, scope),
            ("hold", _) => self.hold(p, scope, on.as_deref()),
            (_, Some(_)) => None,
            // The schema admitted only the registry, the styles above and
            // `freeze`.
            _ => Some(FixStyle::Freeze),
        };
        let Some(on) = on else {
            return;
        };
        if on.is_empty() && !self.fillable(&on_types) {
            self.error(empty_group(i.span, "this fix acts on an empty group"));
            return;
        }
        let style = match (entry, values, style) {
            (Some(e), Some(v), _) => match (e.build)(&v.on_members(on.len())) {
                Ok(f) => FixStyle::Body(f),
                Err(why) => {
                    self.refused(i, why);
                    return;
                }
            },
            (None, _, Some(s)) => s,
            _ => return,
        };
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Fix, active) else {
            return;
        };
        let on = if on.len() == self.particles.len() {
            Selection::All
        } else {
            Selection::Members(on)
        };
        self.model.fixes.push(Fix {
            interaction: id,
            on,
            style,
            on_types,
        });
    }
}
