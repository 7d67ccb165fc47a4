//! `switch`: interactions turned on or off, and references to neurons.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, Expr, ExprKind};
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::groups::{matches, PatKey};
use super::super::types::*;
use super::*;

impl<'a> Builder<'a> {
    pub(in crate::model) fn switch(&mut self, s: &'a ast::Switch, scope: &Scope) {
        let t = &s.target;
        let Some(targets) = self.interactions_at(&t.head, &t.segments, t.span, "switch", scope)
        else {
            return;
        };
        let trigger = match &s.trigger {
            ast::Trigger::At(t) => {
                let Some(time) = self.eval_scalar(t, Dimension::TIME, scope) else {
                    return;
                };
                if time < 0.0 {
                    self.error(catalogue::negative_switch_time(t.span));
                    return;
                }
                let step = (time / self.model.scene.timestep).round() as u64;
                SwitchTrigger::At { time, step }
            }
            ast::Trigger::When { lhs, cmp, rhs } => {
                let Some((network, layer, neuron)) = self.neuron_ref(lhs, scope) else {
                    return;
                };
                let Some(threshold) = self.eval_scalar(rhs, Dimension::NONE, scope) else {
                    return;
                };
                SwitchTrigger::When {
                    network,
                    layer,
                    neuron,
                    compare: (*cmp).into(),
                    threshold,
                }
            }
        };
        self.model.switches.push(SwitchRule {
            targets,
            on: s.on,
            trigger,
        });
    }

    /// The interactions a path names (`gates.upper.hinge`, `seg[*].push`):
    /// inside the current instance first, then from the top. `None` after
    /// reporting that none matches (`span` is the path's text, `verb` what
    /// the statement does to them).
    pub(in crate::model) fn interactions_at(
        &mut self,
        head: &ast::Ident,
        segments: &[ast::Segment],
        span: crate::syntax::Span,
        verb: &str,
        scope: &Scope,
    ) -> Option<Vec<u32>> {
        let mut pat = vec![PatKey::Name(head.name.clone())];
        for seg in segments {
            pat.push(match seg {
                ast::Segment::Field(n) => PatKey::Name(n.name.clone()),
                ast::Segment::AnyField(_) => PatKey::AnyName,
                ast::Segment::Index(e) => PatKey::Index(self.eval_integer(e, scope)?),
                ast::Segment::AnyIndex(_) => PatKey::AnyIndex,
            });
        }
        let mut candidates = Vec::new();
        if !scope.prefix.is_empty() {
            let mut rel: Vec<PatKey> = scope.prefix.iter().map(PatKey::of).collect();
            rel.extend_from_slice(&pat);
            candidates.push(rel);
        }
        candidates.push(pat);
        let targets: Vec<u32> = candidates
            .iter()
            .map(|pat| {
                self.interaction_keys
                    .iter()
                    .enumerate()
                    .filter(|(_, k)| matches(pat, k))
                    .map(|(i, _)| i as u32)
                    .collect::<Vec<u32>>()
            })
            .find(|t| !t.is_empty())
            .unwrap_or_default();
        if targets.is_empty() {
            let names: Vec<&str> = self
                .model
                .interactions
                .iter()
                .map(|i| i.name.as_str())
                .collect();
            let text = super::super::params::source_text(self.sources, span);
            let help = did_you_mean(&text, names.iter().copied(), || {
                "name the interaction: `angle harmonic hinge { … }`".into()
            });
            self.error(catalogue::no_interaction_matches(span, &text, verb, help));
            return None;
        }
        Some(targets)
    }

    /// `net.layer` or `net.layer[i]`.
    pub(in crate::model) fn neuron_ref(
        &mut self,
        e: &Expr,
        scope: &Scope,
    ) -> Option<(u32, u32, u32)> {
        let bad = |b: &mut Builder| {
            b.error(catalogue::not_a_neuron(e.span));
            None
        };
        let ExprKind::Path(p) = &e.kind else {
            return bad(self);
        };
        // `a.b.net.layer[i]`: the last name is the layer, everything before
        // it the network's path.
        let (layer, index, net_segments) = match p.segments.as_slice() {
            [rest @ .., ast::Segment::Field(l)] => (l, None, rest),
            [rest @ .., ast::Segment::Field(l), ast::Segment::Index(i)] => (l, Some(i), rest),
            _ => return bad(self),
        };
        let mut net_name = p.head.name.clone();
        for seg in net_segments {
            match seg {
                ast::Segment::Field(n) => {
                    net_name.push('.');
                    net_name.push_str(&n.name);
                }
                ast::Segment::Index(i) => {
                    let k = self.eval_integer(i, scope)?;
                    net_name.push_str(&format!("[{k}]"));
                }
                _ => return bad(self),
            }
        }
        let local = qualified(scope, &net_name);
        let found = self
            .model
            .networks
            .iter()
            .position(|n| n.name == local)
            .or_else(|| self.model.networks.iter().position(|n| n.name == net_name));
        let Some(net) = found else {
            let names: Vec<&str> = self
                .model
                .networks
                .iter()
                .map(|n| n.name.as_str())
                .collect();
            let help = did_you_mean(&net_name, names.iter().copied(), || {
                "declare it with `network NAME { … }`".into()
            });
            self.error(catalogue::unknown_network(p.head.span, &net_name, help));
            return None;
        };
        let layers = &self.model.networks[net].layers;
        let Some(li) = layers.iter().position(|l| l.name == layer.name) else {
            let names: Vec<String> = layers.iter().map(|l| l.name.clone()).collect();
            let help = did_you_mean(&layer.name, names.iter().map(|s| s.as_str()), || {
                format!("its layers are {}", names.join(", "))
            });
            self.error(catalogue::no_such_layer(
                layer.span,
                &p.head.name,
                &layer.name,
                help,
            ));
            return None;
        };
        let size = layers[li].size;
        let neuron = match index {
            Some(i) => {
                let k = self.eval_integer(i, scope)?;
                if k < 0 || k as usize >= size {
                    self.error(catalogue::neuron_out_of_range(i.span, &layer.name, size, k));
                    return None;
                }
                k as u32
            }
            None if size == 1 => 0,
            None => {
                self.error(catalogue::which_neuron(
                    p.span,
                    &p.head.name,
                    &layer.name,
                    size,
                ));
                return None;
            }
        };
        Some((net as u32, li as u32, neuron))
    }
}
