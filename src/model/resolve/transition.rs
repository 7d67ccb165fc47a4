//! `transition` statements (a particle changes model when a property
//! crosses a threshold) and the type-written selections that let kernels
//! and fixes follow a particle into its new type.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, Arg, BinOp, Expr, ExprKind};
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::groups::Key;
use super::super::props::{keys, Props};
use super::super::types::*;

impl<'a> Builder<'a> {
    /// The types of a selection written with types only (`all`,
    /// `type(a)`, `type(a) + type(b)`); `None` for anything else. Reports
    /// nothing: [`Builder::select`] reports what is wrong with it.
    pub(in crate::model) fn type_set(&self, e: &Expr) -> Option<Vec<u32>> {
        match &e.kind {
            ExprKind::Path(p) if p.as_name().is_some_and(|n| n.name == "all") => {
                Some((0..self.types.len() as u32).collect())
            }
            ExprKind::Call { name, args } if name.name == "type" => match args.as_slice() {
                [a] => match &a.value.kind {
                    ExprKind::Path(p) => p
                        .as_name()
                        .and_then(|n| self.type_index.get(&n.name))
                        .map(|&t| vec![t]),
                    _ => None,
                },
                _ => None,
            },
            ExprKind::Binary {
                op: BinOp::Add,
                lhs,
                rhs,
            } => {
                let mut v = self.type_set(lhs)?;
                v.extend(self.type_set(rhs)?);
                v.sort_unstable();
                v.dedup();
                Some(v)
            }
            _ => None,
        }
    }

    /// [`Builder::type_set`] over a list of arguments (a fix's `on`).
    pub(in crate::model) fn types_of_args(&self, args: &[Arg]) -> Option<Vec<u32>> {
        let mut v = Vec::new();
        for a in args {
            let Arg::Expr(e) = a else { return None };
            v.extend(self.type_set(e)?);
        }
        v.sort_unstable();
        v.dedup();
        Some(v)
    }

    /// Whether a selection of these types can gain particles during the
    /// run (some transition leads into one of them).
    pub(in crate::model) fn fillable(&self, types: &Option<Vec<u32>>) -> bool {
        types
            .as_ref()
            .is_some_and(|t| self.model.transitions.iter().any(|x| t.contains(&x.to)))
    }

    fn type_named(&mut self, n: &ast::Ident) -> Option<u32> {
        if let Some(&t) = self.type_index.get(&n.name) {
            return Some(t);
        }
        let names: Vec<String> = self.type_index.keys().cloned().collect();
        let help = did_you_mean(&n.name, names.iter().map(|s| s.as_str()), || {
            "declare it with `type NAME { … }`".into()
        });
        self.error(catalogue::unknown_name(
            n.span,
            "type",
            &n.name,
            "no such type",
            help,
        ));
        None
    }

    pub(in crate::model) fn transition(&mut self, t: &'a ast::Transition, scope: &Scope) {
        let from = self.type_named(&t.from);
        let to = self.type_named(&t.to);
        let (Some(from), Some(to)) = (from, to) else {
            return;
        };
        let name = super::qualified_name(scope, &t.name.name);
        if self.model.transitions.iter().any(|x| x.name == name) {
            self.error(catalogue::defined_twice(t.name.span, "transition", &name));
            return;
        }
        if from == to {
            self.error(catalogue::transition_to_itself(
                t.to.span, &name, &t.to.name,
            ));
            return;
        }
        // The property: a plain name that the type left carries.
        let prop = match &t.lhs.kind {
            ExprKind::Path(p) => p.as_name(),
            _ => None,
        };
        let Some(prop) = prop else {
            self.error(catalogue::transition_not_a_property(t.lhs.span));
            return;
        };
        let carried = |b: &Self, ty: u32| {
            b.types[ty as usize]
                .properties
                .iter()
                .map(|q| q.name.clone())
                .collect::<Vec<_>>()
        };
        let from_props = carried(self, from);
        if !from_props.contains(&prop.name) {
            let tname = self.types[from as usize].name.clone();
            let help = did_you_mean(&prop.name, from_props.iter().map(|s| s.as_str()), || {
                format!("declare it in type `{tname}`: `{} = …`", prop.name)
            });
            self.error(catalogue::transition_property_not_carried(
                prop, &tname, help,
            ));
            return;
        }
        // Values carried over must have somewhere to go.
        let to_props = carried(self, to);
        if let Some(missing) = from_props.iter().find(|q| !to_props.contains(q)) {
            let (f, tt) = (
                self.types[from as usize].name.clone(),
                self.types[to as usize].name.clone(),
            );
            self.error(catalogue::transition_loses_property(
                t.to.span, &tt, missing, &f,
            ));
            return;
        }
        let column = self
            .particles
            .properties
            .iter()
            .position(|c| c.name == prop.name);
        let dim = column.map_or(Dimension::NONE, |c| self.particles.properties[c].dimension);
        let Some(threshold) = self.eval_scalar(&t.rhs, dim, scope) else {
            return;
        };
        let Some(column) = column else {
            // A property declared by a type with no particles yet has no
            // column; the threshold was checked against nothing.
            self.error(catalogue::transition_without_particles(
                t.from.span,
                &prop.name,
                &t.from.name,
            ));
            return;
        };
        let bond = match &t.body {
            Some(body) => self.transition_bond(body, &name, to, scope),
            None => Some(None),
        };
        let Some(bond) = bond else { return };
        self.model.transitions.push(Transition {
            name,
            from,
            to,
            property: column as u32,
            compare: t.cmp.into(),
            threshold,
            bond,
        });
    }

    /// `{ bond harmonic { k …; within … } }`; `Some(None)` for no bond.
    fn transition_bond(
        &mut self,
        body: &'a ast::Body,
        name: &str,
        to: u32,
        scope: &Scope,
    ) -> Option<Option<TransitionBond>> {
        let mut p = Props::new(body, "transition", keys::TRANSITION);
        let blocks = p.blocks("bond");
        p.finish(self);
        let Some(b) = blocks.first() else {
            return Some(None);
        };
        if let Some(second) = blocks.get(1) {
            self.error(catalogue::second_transition_bond(second.span));
            return None;
        }
        match b.name.as_ref().map(|n| n.name.as_str()) {
            Some("harmonic") => {}
            other => {
                self.error(catalogue::transition_bond_style(
                    b.name.as_ref().map_or(b.span, |n| n.span),
                    other,
                ));
                return None;
            }
        }
        let mut q = Props::new(&b.body, "bond harmonic", keys::TRANSITION_BOND);
        let k = q
            .require(self, "k", "10 N/m")
            .and_then(|x| self.prop_positive(x, Dimension::STIFFNESS, true, scope));
        let within = q
            .require(self, "within", "1.2 mm")
            .and_then(|x| self.prop_positive(x, Dimension::LENGTH, true, scope));
        let with = match q.get(self, "with") {
            Some(w) => {
                let mut v = Vec::new();
                for a in &w.args {
                    let name = match a {
                        Arg::Expr(Expr {
                            kind: ExprKind::Path(p),
                            ..
                        }) => p.as_name(),
                        _ => None,
                    };
                    match name {
                        Some(n) => v.push(self.type_named(n)),
                        None => {
                            self.error(catalogue::with_not_type_names(w.span));
                            v.push(None);
                        }
                    }
                }
                v.into_iter().collect::<Option<Vec<u32>>>()
            }
            None => Some(vec![to]),
        };
        q.finish(self);
        let (k, within, with) = (k?, within?, with?);
        self.model.interactions.push(Interaction {
            name: format!("{name}.bond"),
            kind: InteractionKind::Bond,
            style: "harmonic".into(),
            active: true,
            span: b.span,
        });
        let mut path = scope.prefix.clone();
        path.push(Key::Name(
            name.rsplit('.').next().unwrap_or(name).to_string(),
        ));
        path.push(Key::Name("bond".into()));
        self.interaction_set.insert(path.clone());
        self.interaction_keys.push(path);
        Some(Some(TransitionBond {
            interaction: self.model.interactions.len() as u32 - 1,
            k,
            within,
            with,
        }))
    }
}
