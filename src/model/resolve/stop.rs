//! `stop when`: a condition over the time, sensors and neurons that ends
//! the run, compiled into live expressions whose dimensions must agree.

use crate::syntax::ast;
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::types::*;
use super::drive::depth;

impl<'a> Builder<'a> {
    pub(in crate::model) fn stop(&mut self, s: &'a ast::Stop, scope: &Scope) {
        let mut ops = Vec::new();
        let Some(dim) = self.live(&s.lhs, scope, &mut ops) else {
            return;
        };
        let lhs = LiveExpr {
            depth: depth(&ops),
            ops,
        };
        let Some(rhs) = self.live_of(
            &s.rhs,
            dim,
            "the two sides of a condition share a dimension",
            scope,
        ) else {
            return;
        };
        let hold = match &s.hold {
            Some(h) => {
                let Some(t) = self.eval_scalar(h, Dimension::TIME, scope) else {
                    return;
                };
                if t < 0.0 {
                    self.error(catalogue::negative_hold(h.span));
                    return;
                }
                t
            }
            None => 0.0,
        };
        let hold_steps = (hold / self.model.scene.timestep).round() as u64;
        let text = super::super::params::source_text(self.sources, s.span);
        self.model.stops.push(StopRule {
            text,
            lhs,
            compare: s.cmp.into(),
            rhs,
            hold,
            hold_steps,
        });
    }
}
