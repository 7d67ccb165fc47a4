//! `experiment`: ensembles, populations and training.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, ExprKind};
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::props::{keys, Props};
use super::super::types::*;

impl<'a> Builder<'a> {
    pub(in crate::model) fn experiment(&mut self, x: &'a ast::Named, scope: &Scope) {
        let learns = x
            .body
            .entries
            .iter()
            .any(|e| matches!(e, ast::Entry::Property(p) if p.key.name == "reward"));
        if learns {
            return self.learning(x, scope);
        }
        let mut p = Props::new(&x.body, "experiment", keys::EXPERIMENT);
        for key in ["episodes", "evaluate", "baseline"] {
            for q in p.all(key) {
                self.error(catalogue::learning_key(q.key.span, key));
            }
            for b in p.blocks(key) {
                self.error(catalogue::learning_key(b.kind.span, key));
            }
        }
        let runs = p
            .require(self, "runs", "300")
            .and_then(|r| self.prop_count(r, 1, 10_000_000, scope));
        let train = p
            .require(self, "train", "150")
            .and_then(|r| self.prop_count(r, 1, 10_000_000, scope));
        let validate = match p.get(self, "validate") {
            Some(v) => self.prop_count(v, 0, 10_000_000, scope),
            None => runs.zip(train).map(|(r, t)| (r - t).max(0)),
        };
        let target = p.require(self, "target", "PARAMETER").and_then(|t| {
            let e = self.one_arg(t)?;
            match &e.kind {
                ExprKind::Path(path)
                    if path
                        .as_name()
                        .is_some_and(|n| self.params.contains(&n.name)) =>
                {
                    Some(path.head.name.clone())
                }
                _ => {
                    let text = super::super::params::source_text(self.sources, e.span);
                    let help = did_you_mean(&text, self.params.names(), || {
                        "the target is a parameter declared with `param`".into()
                    });
                    self.error(catalogue::target_not_parameter(e.span, &text, help));
                    None
                }
            }
        });
        let target_normalize = match p.get(self, "normalize") {
            Some(n) => match self.prop_keyword(n, &["minmax", "none"]) {
                Some("none") => Normalize::None,
                _ => Normalize::MinMax,
            },
            None => Normalize::MinMax,
        };
        let network = self.experiment_network(&mut p, x);
        // Supervised training reads one fingerprint per run: a network that
        // fires once on one sensor.
        let network = network.and_then(|k| {
            let net = &self.model.networks[k as usize];
            if net.every.is_some() || net.layers[0].from.len() != 1 {
                let name = net.name.clone();
                self.error(catalogue::experiment_network_not_once(x.name.span, &name));
                return None;
            }
            Some(k)
        });
        let mut populations = Vec::new();
        for b in p.blocks("population") {
            let Some(name) = &b.name else {
                self.error(catalogue::unnamed_population(b.kind.span));
                continue;
            };
            let mut bp = Props::new(&b.body, "population", keys::POPULATION);
            let mut overrides = Vec::new();
            for a in bp.assignments() {
                if !self.params.contains(&a.name.name) {
                    let help = did_you_mean(&a.name.name, self.params.names(), || {
                        "a population sets parameters declared with `param`".into()
                    });
                    self.error(catalogue::unknown_name(
                        a.name.span,
                        "parameter",
                        &a.name.name,
                        "not a parameter",
                        help,
                    ));
                    continue;
                }
                // Checked here, nominally, so `dmp check` catches what a run
                // of this population would trip on.
                self.check_override(&a.name, &a.value);
                overrides.push((
                    a.name.name.clone(),
                    super::super::params::source_text(self.sources, a.value.span),
                ));
            }
            bp.finish(self);
            if populations.iter().any(|q: &Population| q.name == name.name) {
                self.error(catalogue::defined_twice(
                    name.span,
                    "population",
                    &name.name,
                ));
                continue;
            }
            populations.push(Population {
                name: name.name.clone(),
                overrides,
            });
        }
        let blocks = p.blocks("training");
        if let Some(extra) = blocks.get(1) {
            self.error(catalogue::second_experiment_block(
                extra.kind.span,
                "training",
                blocks[0].kind.span,
            ));
        }
        let training = match blocks.as_slice() {
            [] => Some(Training {
                batch: 100,
                epochs: 1000,
                optimizer: Optimizer::Adam {
                    beta1: 0.9,
                    beta2: 0.999,
                },
                learning_rate: 0.01,
                loss: Loss::Mse,
                restarts: 1,
            }),
            [t, ..] => self.training(t, scope),
        };
        let outcome = self.outcome_blocks(&mut p, &populations, scope);
        p.finish(self);
        let (Some(runs), Some(train), Some(validate), Some(target), Some(network), Some(training)) =
            (runs, train, validate, target, network, training)
        else {
            return;
        };
        if train + validate > runs {
            self.error(catalogue::runs_exceeded(x.name.span, train, validate, runs));
            return;
        }
        if let Some(prev) = self.experiment_named(&x.name.name) {
            self.error(catalogue::duplicate_name("experiment", &x.name, prev));
            return;
        }
        self.experiment_spans.push(x.name.span);
        self.model.experiments.push(Experiment {
            name: x.name.name.clone(),
            runs: runs as usize,
            train: train as usize,
            validate: validate as usize,
            populations,
            target,
            target_normalize,
            network,
            training,
            outcome,
        });
    }

    pub(in crate::model) fn training(
        &mut self,
        t: &'a ast::Block,
        scope: &Scope,
    ) -> Option<Training> {
        let mut p = Props::new(&t.body, "training", keys::TRAINING);
        for key in [
            "method", "actions", "spread", "gamma", "lambda", "clip", "value", "entropy",
        ] {
            if let Some(q) = p.get(self, key) {
                self.error(catalogue::training_key_of_other_kind(
                    q.key.span, key, false,
                ));
            }
        }
        let batch = match p.get(self, "batch") {
            Some(b) => self.prop_count(b, 1, 1_000_000, scope),
            None => Some(100),
        };
        let epochs = match p.get(self, "epochs") {
            Some(b) => self.prop_count(b, 1, 100_000_000, scope),
            None => Some(1000),
        };
        let lr = match p.get(self, "learning_rate") {
            Some(l) => self.prop_positive(l, Dimension::NONE, true, scope),
            None => Some(0.01),
        };
        let momentum_prop = p.get(self, "momentum");
        let momentum = match momentum_prop {
            Some(m) => match self.prop_scalar(m, Dimension::NONE, scope) {
                Some(x) if !(0.0..1.0).contains(&x) => {
                    self.error(catalogue::momentum_out_of_range(m.span, x));
                    None
                }
                x => x,
            },
            None => Some(0.0),
        };
        let optimizer = match p.get(self, "optimizer") {
            Some(o) => match self.prop_keyword(o, &["sgd", "adam"]) {
                Some("sgd") => momentum.map(|m| Optimizer::Sgd { momentum: m }),
                Some(_) if momentum_prop.is_some() => {
                    let m = momentum_prop.expect("checked");
                    self.error(catalogue::momentum_without_sgd(m.key.span));
                    None
                }
                Some(_) => Some(Optimizer::Adam {
                    beta1: 0.9,
                    beta2: 0.999,
                }),
                None => None,
            },
            None => Some(Optimizer::Adam {
                beta1: 0.9,
                beta2: 0.999,
            }),
        };
        let loss = match p.get(self, "loss") {
            Some(l) => match self.prop_keyword(l, &["mse", "cross_entropy"]) {
                Some("mse") => Some(Loss::Mse),
                Some(_) => Some(Loss::CrossEntropy),
                None => None,
            },
            None => Some(Loss::Mse),
        };
        let restarts = match p.get(self, "restarts") {
            Some(r) => self.prop_count(r, 1, 1000, scope),
            None => Some(1),
        };
        p.finish(self);
        Some(Training {
            batch: batch? as usize,
            epochs: epochs? as usize,
            optimizer: optimizer?,
            learning_rate: lr?,
            loss: loss?,
            restarts: restarts? as usize,
        })
    }
}
