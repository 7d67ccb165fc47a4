//! `pair`: a central potential of the pair registry, or a particle method
//! of the methods registry.

use crate::syntax::ast::{self, Arg};

use super::super::build::{Builder, Scope};
use super::super::catalogue::{empty_group, pair_between_arity};
use super::super::props::Props;
use super::super::types::*;
use crate::potentials::methods::Method;
use crate::potentials::pair::Pair;
use crate::potentials::Entry;

impl<'a> Builder<'a> {
    pub(in crate::model) fn pair(
        &mut self,
        i: &'a ast::Interaction,
        p: &mut Props<'a>,
        scope: &Scope,
        active: bool,
    ) {
        let style = match i.style.name.as_str() {
            name if Method::forms(name).next().is_some() => self.method(i, p, scope),
            name => {
                // The schema admitted only the methods above and the registry.
                let entry = Entry::find(Pair::REGISTRY, name).expect("a registered style");
                let values = self.potential_values(p, entry.params, scope);
                match values.map(|v| (entry.build)(&v)) {
                    Some(Ok(pot)) => Some(PairStyle::Central(pot)),
                    Some(Err(why)) => {
                        self.refused(i, why);
                        None
                    }
                    None => None,
                }
            }
        };
        let mut exclude = Exclusion::default();
        if let Some(x) = p.get(self, "exclude") {
            for a in &x.args {
                let Arg::Expr(e) = a else { continue };
                match self.keyword(e, "exclusion", &["bonded", "angles", "none"]) {
                    Some("bonded") => exclude.bonded = true,
                    Some("angles") => exclude.angles = true,
                    _ => {}
                }
            }
        }
        let mut types = (None, None);
        let sides = match p.require(self, "between", "all, all") {
            Some(b) => match b.args.as_slice() {
                [Arg::Expr(x)] => {
                    types = (self.type_set(x), self.type_set(x));
                    self.select(x, scope).map(|s| (s.clone(), s))
                }
                [Arg::Expr(x), Arg::Expr(y)] => {
                    types = (self.type_set(x), self.type_set(y));
                    let a = self.select(x, scope);
                    let b = self.select(y, scope);
                    a.zip(b)
                }
                _ => {
                    self.error(pair_between_arity(b.span));
                    None
                }
            },
            None => None,
        };
        let (Some(style), Some((a, b))) = (style, sides) else {
            return;
        };
        // A side of types that a transition fills may start empty.
        if (a.is_empty() && !self.fillable(&types.0)) || (b.is_empty() && !self.fillable(&types.1))
        {
            self.error(empty_group(
                i.span,
                "this pair kernel acts on an empty group",
            ));
            return;
        }
        let Some(style) = self.bind_pair(style, &a, &b, &types, i) else {
            return;
        };
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Pair, active) else {
            return;
        };
        let n = self.particles.len();
        let sel = |m: Vec<u32>| {
            if m.len() == n {
                Selection::All
            } else {
                Selection::Members(m)
            }
        };
        self.model.pairs.push(PairKernel {
            interaction: id,
            a: sel(a),
            b: sel(b),
            style,
            exclude,
            a_types: types.0,
            b_types: types.1,
        });
    }
}
