//! `stop when`: a condition over the time, sensors and neurons that ends
//! the run, compiled into live expressions whose dimensions must agree; or
//! `decided`, an experiment's outcome read during the run. Stops are
//! resolved after the experiments, so `decided` finds their outcomes.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, StopCondition as Cond};
use crate::syntax::Span;
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::types::*;
use super::drive::depth;

impl<'a> Builder<'a> {
    pub(in crate::model) fn stop(&mut self, s: &'a ast::Stop, scope: &Scope) {
        let condition = match &s.condition {
            Cond::Compare { lhs, cmp, rhs } => {
                let mut ops = Vec::new();
                let Some(dim) = self.live(lhs, scope, &mut ops) else {
                    return;
                };
                let lhs = LiveExpr {
                    depth: depth(&ops),
                    ops,
                };
                let Some(rhs) = self.live_of(
                    rhs,
                    dim,
                    "the two sides of a condition share a dimension",
                    scope,
                ) else {
                    return;
                };
                StopCondition::Compare {
                    lhs,
                    compare: (*cmp).into(),
                    rhs,
                }
            }
            Cond::Decided { span, experiment } => match self.decided(*span, experiment.as_ref()) {
                Some(c) => c,
                None => return,
            },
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
            condition,
            hold,
            hold_steps,
        });
    }

    /// `decided [NAME]`: the outcome of the experiment named, or of the
    /// scene's only experiment.
    fn decided(&mut self, span: Span, named: Option<&ast::Ident>) -> Option<StopCondition> {
        let declared: Vec<String> = self
            .declared_experiments
            .iter()
            .map(|d| d.0.clone())
            .collect();
        // A reinforcement-learning experiment has no outcome.
        if let Some(l) = self
            .model
            .learning
            .iter()
            .find(|l| named.is_none_or(|n| n.name == l.name))
        {
            if named.is_some() || declared.len() == 1 {
                let name = l.name.clone();
                self.error(catalogue::decided_without_outcome(span, &name));
                return None;
            }
        }
        let e = match named {
            Some(n) => {
                let Some(e) = self.model.experiments.iter().find(|e| e.name == n.name) else {
                    // One that failed to build has had its errors reported.
                    if !declared.contains(&n.name) {
                        let help =
                            did_you_mean(&n.name, declared.iter().map(String::as_str), || {
                                "`decided` reads the outcome of an `experiment` of the scene".into()
                            });
                        self.error(catalogue::unknown_name(
                            n.span,
                            "experiment",
                            &n.name,
                            "not an experiment of the scene",
                            help,
                        ));
                    }
                    return None;
                };
                e
            }
            None => {
                if declared.len() != 1 {
                    self.error(catalogue::decided_which(span, &declared));
                    return None;
                }
                self.model.experiments.first()?
            }
        };
        let Some(o) = &e.outcome else {
            let name = e.name.clone();
            // An outcome block that failed to build has had its errors reported.
            if !self.declared_experiments.iter().any(|d| d.0 == name && d.1) {
                self.error(catalogue::decided_without_outcome(span, &name));
            }
            return None;
        };
        Some(StopCondition::Decided {
            experiment: e.name.clone(),
            sensor: o.sensor,
            regions: o.regions.clone(),
        })
    }
}
