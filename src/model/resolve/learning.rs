//! `experiment … { reward … }`: reinforcement learning. The network is a
//! policy that acts every control step; the reward of each action is read
//! at the next one (`change(x)`: x's change since the action).

use std::collections::HashMap;
use std::rc::Rc;

use crate::syntax::ast::{self, ExprKind};
use crate::units::Dimension;

use super::super::build::{Builder, Frame, Scope};
use super::super::catalogue;
use super::super::props::{keys, Props};
use super::super::types::*;
use super::super::value::Value;

impl<'a> Builder<'a> {
    pub(in crate::model) fn learning(&mut self, x: &'a ast::Named, scope: &Scope) {
        let mut p = Props::new(&x.body, "experiment", keys::LEARNING);
        for key in [
            "runs",
            "train",
            "validate",
            "target",
            "normalize",
            "population",
            "outcome",
        ] {
            for q in p.all(key) {
                self.error(catalogue::supervised_key(q.key.span, key));
            }
            for b in p.blocks(key) {
                self.error(catalogue::supervised_key(b.kind.span, key));
            }
        }
        let network = self.experiment_network(&mut p, x).and_then(|k| {
            let net = &self.model.networks[k as usize];
            if net.every.is_none() {
                let name = net.name.clone();
                self.error(catalogue::policy_fires_once(x.name.span, &name));
                return None;
            }
            Some(k)
        });
        // The agents that act: the network, or every copy of an `each`
        // one; the reward, score and baselines are read inside each.
        let agents: Vec<(u32, Scope)> = match network {
            Some(k) => {
                let family = self.model.networks[k as usize].family().to_string();
                (0..self.model.networks.len())
                    .filter(|&j| self.model.networks[j].family() == family)
                    .map(|j| (j as u32, self.agent_scope(j, scope)))
                    .collect()
            }
            None => vec![],
        };
        let reward = p
            .require(self, "reward", "change(position_sensor)")
            .and_then(|r| {
                let e = self.one_arg(r)?;
                let mut out = Vec::with_capacity(agents.len());
                let mut dim = None;
                for (_, here) in &agents {
                    self.change_slots = Some(0);
                    let mut ops = Vec::new();
                    let d = self.live(e, here, &mut ops);
                    self.change_slots = None;
                    dim = Some(d?);
                    out.push(LiveExpr {
                        depth: super::drive::depth(&ops),
                        ops,
                    });
                }
                Some((out, dim.unwrap_or(Dimension::NONE)))
            });
        let score = match p.get(self, "score") {
            None => Some((Vec::new(), Dimension::NONE)),
            Some(q) => self.one_arg(q).and_then(|e| {
                let mut out = Vec::with_capacity(agents.len());
                let mut dim = Dimension::NONE;
                for (_, here) in &agents {
                    let mut ops = Vec::new();
                    dim = self.live(e, here, &mut ops)?;
                    out.push(LiveExpr {
                        depth: super::drive::depth(&ops),
                        ops,
                    });
                }
                Some((out, dim))
            }),
        };
        let episodes = p
            .require(self, "episodes", "200")
            .and_then(|r| self.prop_count(r, 1, crate::limit::MAX_RUNS as i64, scope));
        let evaluate = match p.get(self, "evaluate") {
            Some(v) => self.prop_count(v, 0, crate::limit::MAX_RUNS as i64, scope),
            None => Some(20),
        };
        let blocks = p.blocks("training");
        if let Some(extra) = blocks.get(1) {
            self.error(catalogue::second_experiment_block(
                extra.kind.span,
                "training",
                blocks[0].kind.span,
            ));
        }
        let training = match blocks.first() {
            Some(t) => self.rl_training(t, scope),
            None => Some(RlTraining::default()),
        };
        // Bernoulli actions are read as the output's probabilities.
        let training = training.and_then(|t| {
            let k = network?;
            let net = &self.model.networks[k as usize];
            let out = net
                .layers
                .last()
                .map_or(Activation::Linear, |l| l.activation);
            if t.actions == Actions::Bernoulli && out != Activation::Logistic {
                let name = net.name.clone();
                let word = format!("{out:?}").to_lowercase();
                self.error(catalogue::bernoulli_needs_logistic(
                    x.name.span,
                    &name,
                    &word,
                ));
                return None;
            }
            Some(t)
        });
        let outputs = network.map(|k| {
            let net = &self.model.networks[k as usize];
            net.layers.last().map_or(0, |l| l.size)
        });
        let baselines = self.baselines(&mut p, outputs, &agents);
        p.finish(self);
        let (
            Some(network),
            Some((rewards, reward_dimension)),
            Some((scores, score_dimension)),
            Some(episodes),
            Some(evaluate),
            Some(training),
            Some(baselines),
        ) = (
            network, reward, score, episodes, evaluate, training, baselines,
        )
        else {
            return;
        };
        if let Some(prev) = self.experiment_named(&x.name.name) {
            self.error(catalogue::duplicate_name("experiment", &x.name, prev));
            return;
        }
        self.learning_spans.push(x.name.span);
        self.model.learning.push(Learning {
            name: x.name.name.clone(),
            network,
            agents: agents.iter().map(|(k, _)| *k).collect(),
            rewards,
            reward_dimension,
            scores,
            score_dimension,
            episodes: episodes as usize,
            evaluate: evaluate as usize,
            baselines,
            training,
        });
    }

    /// The `baseline`s: `none`, `random`, and blocks `NAME { action EXPR }`
    /// compiled once per output with `i` its index.
    fn baselines(
        &mut self,
        p: &mut Props<'a>,
        outputs: Option<usize>,
        agents: &[(u32, Scope)],
    ) -> Option<Vec<Baseline>> {
        let mut out: Vec<(Baseline, crate::syntax::Span)> = Vec::new();
        let mut ok = true;
        for q in p.all("baseline") {
            let Some(e) = self.one_arg(q) else {
                ok = false;
                continue;
            };
            let word = match &e.kind {
                ExprKind::Path(path) => path.as_name().map(|n| n.name.clone()),
                _ => None,
            };
            let kind = match word.as_deref() {
                Some("none") => BaselineKind::None,
                Some("random") => BaselineKind::Random,
                _ => {
                    let text = super::super::params::source_text(self.sources, e.span);
                    self.error(catalogue::baseline_kind(e.span, &text));
                    ok = false;
                    continue;
                }
            };
            let name = word.unwrap_or_default();
            out.push((Baseline { name, kind }, e.span));
        }
        for b in p.blocks("baseline") {
            let Some(name) = &b.name else {
                self.error(catalogue::missing_property(
                    b.kind.span,
                    "baseline",
                    "name",
                    "baseline wave { action … }",
                ));
                ok = false;
                continue;
            };
            let mut bp = Props::new(&b.body, "baseline", keys::BASELINE);
            let action = bp.require(self, "action", "max(0, sin(2 * pi * (t / T - i / 5)))");
            bp.finish(self);
            let (Some(action), Some(n)) = (action, outputs) else {
                ok = false;
                continue;
            };
            let Some(e) = self.one_arg(action) else {
                ok = false;
                continue;
            };
            let mut actions = Vec::with_capacity(agents.len());
            'agents: for (_, scope) in agents {
                let mut own = Vec::with_capacity(n);
                for i in 0..n {
                    let mut vars = HashMap::new();
                    vars.insert("i".to_string(), Value::number(i as f64));
                    let frame: Scope = Rc::new(Frame {
                        vars,
                        parent: Some(scope.clone()),
                        prefix: scope.prefix.clone(),
                        transform: scope.transform,
                        placing: scope.placing.clone(),
                    });
                    match self.live_of(
                        e,
                        Dimension::NONE,
                        "an action is a network output, a number",
                        &frame,
                    ) {
                        Some(a) if a.reads_neurons() => {
                            self.error(catalogue::baseline_reads_neurons(e.span));
                            ok = false;
                            break 'agents;
                        }
                        Some(a) => own.push(a),
                        None => {
                            ok = false;
                            break 'agents;
                        }
                    }
                }
                actions.push(own);
            }
            if actions.len() == agents.len() {
                out.push((
                    Baseline {
                        name: name.name.clone(),
                        kind: BaselineKind::Actions { actions },
                    },
                    name.span,
                ));
            }
        }
        let mut seen: Vec<&str> = Vec::new();
        for (b, span) in &out {
            if seen.contains(&b.name.as_str()) {
                self.error(catalogue::defined_twice(*span, "baseline", &b.name));
                ok = false;
            }
            seen.push(&b.name);
        }
        ok.then(|| out.into_iter().map(|(b, _)| b).collect())
    }

    fn rl_training(&mut self, t: &'a ast::Block, scope: &Scope) -> Option<RlTraining> {
        let mut p = Props::new(&t.body, "training", keys::RL_TRAINING);
        for key in ["optimizer", "momentum", "loss", "restarts"] {
            if let Some(q) = p.get(self, key) {
                self.error(catalogue::training_key_of_other_kind(q.key.span, key, true));
            }
        }
        let d = RlTraining::default();
        let method = match p.get(self, "method") {
            Some(m) => match self.prop_keyword(m, &["ppo", "reinforce"]) {
                Some("reinforce") => Some(RlMethod::Reinforce),
                Some(_) => Some(RlMethod::Ppo),
                None => None,
            },
            None => Some(d.method),
        };
        let kind = match p.get(self, "actions") {
            Some(a) => self.prop_keyword(a, &["bernoulli", "gaussian"]),
            None => Some("bernoulli"),
        };
        let spread = p.get(self, "spread");
        let actions = match (kind, spread) {
            (Some("gaussian"), s) => {
                let s = match s {
                    Some(s) => self.prop_positive(s, Dimension::NONE, true, scope),
                    None => Some(0.5),
                };
                s.map(|spread| Actions::Gaussian { spread })
            }
            (Some(_), Some(s)) => {
                self.error(catalogue::spread_without_gaussian(s.key.span));
                None
            }
            (Some(_), None) => Some(Actions::Bernoulli),
            (None, _) => None,
        };
        let count =
            |b: &mut Self, p: &mut Props<'a>, key: &'static str, default: usize, max: i64| match p
                .get(b, key)
            {
                Some(v) => b.prop_count(v, 1, max, scope).map(|n| n as usize),
                None => Some(default),
            };
        let batch = count(self, &mut p, "batch", d.batch, 1_000_000);
        let epochs = count(self, &mut p, "epochs", d.epochs, 10_000);
        let value_prop = p.get(self, "value");
        let value_hidden = match value_prop {
            Some(v) => self.prop_count(v, 1, 10_000, scope).map(|n| n as usize),
            None => Some(d.value_hidden),
        };
        let learning_rate = match p.get(self, "learning_rate") {
            Some(l) => self.prop_positive(l, Dimension::NONE, true, scope),
            None => Some(d.learning_rate),
        };
        let mut within =
            |b: &mut Self, key: &'static str, default: f64, lo: f64, hi: f64, shown: &str| match p
                .get(b, key)
            {
                Some(q) => {
                    let x = b.prop_scalar(q, Dimension::NONE, scope)?;
                    if !(lo..=hi).contains(&x) || (key == "clip" && x == 0.0) {
                        let e = b.one_arg(q)?;
                        b.error(catalogue::outside_interval(e.span, key, x, shown));
                        return None;
                    }
                    Some((x, Some(q)))
                }
                None => Some((default, None)),
            };
        let gamma = within(self, "gamma", d.gamma, 0.0, 1.0, "[0, 1]");
        let entropy = within(self, "entropy", d.entropy, 0.0, 1.0, "[0, 1]");
        let lambda = within(self, "lambda", d.lambda, 0.0, 1.0, "[0, 1]");
        let clip = within(self, "clip", d.clip, 0.0, 1.0, "(0, 1]");
        if method == Some(RlMethod::Reinforce) {
            for (key, q) in [
                ("lambda", lambda.and_then(|l| l.1)),
                ("clip", clip.and_then(|c| c.1)),
                ("value", value_prop),
            ] {
                if let Some(q) = q {
                    self.error(catalogue::ppo_key_with_reinforce(q.key.span, key));
                }
            }
        }
        p.finish(self);
        Some(RlTraining {
            method: method?,
            actions: actions?,
            batch: batch?,
            epochs: epochs?,
            learning_rate: learning_rate?,
            gamma: gamma?.0,
            lambda: lambda?.0,
            clip: clip?.0,
            value_hidden: value_hidden?,
            entropy: entropy?.0,
        })
    }

    /// The scope an agent's reward is read in: inside its instance (the
    /// experiment's own scope for a network that is not an `each` copy).
    fn agent_scope(&self, network: usize, scope: &Scope) -> Scope {
        match self.agent_prefixes.get(&network) {
            Some(prefix) => Rc::new(Frame {
                vars: HashMap::new(),
                parent: Some(scope.clone()),
                prefix: prefix.clone(),
                transform: scope.transform,
                placing: scope.placing.clone(),
            }),
            None => scope.clone(),
        }
    }

    /// Where an experiment of either kind called `name` was declared:
    /// experiment names are one namespace.
    pub(in crate::model) fn experiment_named(&self, name: &str) -> Option<crate::syntax::Span> {
        let supervised = self.model.experiments.iter().map(|e| e.name.as_str());
        let learning = self.model.learning.iter().map(|l| l.name.as_str());
        let spans = self.experiment_spans.iter().chain(&self.learning_spans);
        supervised
            .chain(learning)
            .zip(spans)
            .find(|(n, _)| *n == name)
            .map(|(_, s)| *s)
    }

    /// The network an experiment names (`network NAME`, or the scene's only
    /// one).
    pub(in crate::model) fn experiment_network(
        &mut self,
        p: &mut Props<'a>,
        x: &'a ast::Named,
    ) -> Option<u32> {
        match p.get(self, "network") {
            Some(n) => {
                let e = self.one_arg(n)?;
                let text = super::super::params::source_text(self.sources, e.span);
                let named = |n: &Network| {
                    n.name == text || n.agent.as_ref().is_some_and(|a| a.family == text)
                };
                match self.model.networks.iter().position(named) {
                    Some(i) => Some(i as u32),
                    None => {
                        let names: Vec<&str> = self
                            .model
                            .networks
                            .iter()
                            .map(|n| n.name.as_str())
                            .collect();
                        let help =
                            crate::diagnostics::did_you_mean(&text, names.iter().copied(), || {
                                "declare it with `network NAME { … }`".into()
                            });
                        self.error(catalogue::unknown_network(e.span, &text, help));
                        None
                    }
                }
            }
            None if self.model.networks.len() == 1 => Some(0),
            // The copies of one `each` network are one network (and no
            // network is none: `all` of nothing holds).
            None if !self.model.networks.is_empty()
                && self.model.networks.iter().all(|n| {
                    n.agent.is_some() && n.family() == self.model.networks[0].family()
                }) =>
            {
                Some(0)
            }
            None => {
                self.error(catalogue::experiment_without_network(x.name.span));
                None
            }
        }
    }
}
