//! `field NAME = EXPR`: a scalar field over the scene's coordinates `x`,
//! `y`, `z` and the time `t`, compiled into a live expression (its
//! constant parts folded), which sensors read at their particles.

use crate::syntax::ast;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::types::*;

impl<'a> Builder<'a> {
    pub(in crate::model) fn field(&mut self, f: &'a ast::Binding, scope: &Scope) {
        let name = &f.name;
        if let Some(prev) = self.model.fields.iter().position(|x| x.name == name.name) {
            let prev = self.field_spans[prev];
            self.error(catalogue::duplicate_name("field", name, prev));
            return;
        }
        if self
            .particles
            .properties
            .iter()
            .any(|c| c.name == name.name)
        {
            self.error(catalogue::field_is_property(
                name.span,
                &name.name,
                "a particle property",
            ));
            return;
        }
        // A sensor's `record` looks the quantities up first.
        if Quantity::names()
            .chain(Collective::names())
            .any(|q| q == name.name)
        {
            self.error(catalogue::field_is_property(
                name.span,
                &name.name,
                "a quantity sensors record",
            ));
            return;
        }
        self.coordinates = true;
        let mut ops = Vec::new();
        let dimension = self.live(&f.value, scope, &mut ops);
        self.coordinates = false;
        let Some(dimension) = dimension else {
            return;
        };
        self.field_spans.push(name.span);
        self.model.fields.push(Field {
            name: name.name.clone(),
            dimension,
            value: LiveExpr {
                depth: super::drive::depth(&ops),
                ops,
            },
        });
    }
}
