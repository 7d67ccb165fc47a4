//! `pair`: a central potential of the pair registry, or a particle method
//! of the methods registry.

use crate::syntax::ast::{self, Arg, ExprKind};

use super::super::build::{Builder, Scope};
use super::super::catalogue::{empty_group, exclude_type_pair, pair_between_arity};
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
        let exclude = match p.get(self, "exclude") {
            Some(x) => self.exclusion(x),
            None => Exclusion::default(),
        };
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

    /// `exclude bonded, angles, types (a, b), (c, d), none`: after the word
    /// `types` (read as the call `types((a, b))`, see `dmp.pest`) every
    /// parenthesised pair up to the next word is a pair of type names.
    fn exclusion(&mut self, x: &ast::Property) -> Exclusion {
        let mut exclude = Exclusion::default();
        let mut in_types = false;
        for a in &x.args {
            let Arg::Expr(e) = a else { continue };
            match &e.kind {
                ExprKind::Call { name, args } if name.name == "types" => {
                    in_types = true;
                    for arg in args {
                        if let Some(pair) = self.type_pair(&arg.value) {
                            exclude.types.push(pair);
                        }
                    }
                }
                ExprKind::Vector(_) if in_types => {
                    if let Some(pair) = self.type_pair(e) {
                        exclude.types.push(pair);
                    }
                }
                ExprKind::Vector(_) => {
                    self.error(exclude_type_pair(
                        e.span,
                        "a pair with no `types` before it",
                    ));
                }
                _ => {
                    in_types = false;
                    match self.keyword(e, "exclusion", &["bonded", "angles", "types", "none"]) {
                        Some("bonded") => exclude.bonded = true,
                        Some("angles") => exclude.angles = true,
                        Some("types") => {
                            self.error(exclude_type_pair(e.span, "nothing"));
                        }
                        _ => {}
                    }
                }
            }
        }
        exclude.types.sort_unstable();
        exclude.types.dedup();
        exclude
    }

    /// `(a, b)`: two type names, as `[low, high]`.
    fn type_pair(&mut self, e: &ast::Expr) -> Option<[u32; 2]> {
        let names = match &e.kind {
            ExprKind::Vector(v) if v.len() == 2 => {
                fn name(x: &ast::Expr) -> Option<&ast::Ident> {
                    match &x.kind {
                        ExprKind::Path(p) => p.as_name(),
                        _ => None,
                    }
                }
                name(&v[0]).zip(name(&v[1]))
            }
            _ => None,
        };
        let Some((a, b)) = names else {
            let found = match &e.kind {
                ExprKind::Vector(v) => format!("a {}-vector", v.len()),
                ExprKind::Path(_) => "a name".to_string(),
                _ => "another value".to_string(),
            };
            self.error(exclude_type_pair(e.span, &found));
            return None;
        };
        let (a, b) = (self.known_type(a), self.known_type(b));
        let (a, b) = (a?, b?);
        Some([a.min(b), a.max(b)])
    }
}
