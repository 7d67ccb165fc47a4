//! The report of an ensemble: classification error by population label and
//! by the true target, the closed-loop routing error, confusion matrices,
//! losses and the Bayes floor; printed and written as Markdown.

use serde::Serialize;

use super::RunResult;
use crate::model::{Realization, SceneSource};
use crate::neural::{self, Stage, Trained};

/// Validation outcome of one run.
#[derive(Debug, Clone, Serialize)]
pub struct Judged {
    /// Run index.
    pub run: u64,
    /// Population.
    pub population: String,
    /// True normalised target k*.
    pub truth: f64,
    /// Network output (in closed loop: what the network in the time loop
    /// answered).
    pub predicted: f64,
    /// The outcome region the run ended in (closed loop with an outcome).
    pub region: Option<String>,
}

/// Where the validation runs physically ended up, with the network in
/// their time loop.
#[derive(Debug, Clone, Serialize)]
pub struct Routing {
    /// Share of validation runs that did not end in their population's
    /// region (a run in no region counts as wrong).
    pub error: f64,
    /// How many.
    pub wrong: usize,
    /// Runs that ended in no region.
    pub unrouted: usize,
    /// Runs that ended elsewhere than the network sent them (its decision
    /// is the population of class `output >= 0.5`).
    pub against_decision: usize,
    /// Rows: true population; columns: region, in population order, then
    /// "in no region".
    pub confusion: Vec<Vec<usize>>,
}

/// The report of an ensemble.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// What the results were made from.
    pub provenance: crate::provenance::Provenance,
    /// How: the command and the scene's file.
    pub made_by: crate::provenance::Invocation,
    /// Experiment name.
    pub experiment: String,
    /// The parameter the network learns (its normalised value is k*).
    pub target: String,
    /// Runs used for training and validation.
    pub train: usize,
    /// Validation runs.
    pub validate: usize,
    /// Population names, in order: the first is the "low" class (k* < 0.5).
    pub populations: Vec<String>,
    /// The training stages, as the trainer ran them while simulations went on.
    pub training_stages: Vec<Stage>,
    /// Training loss (the experiment's loss function) after the last epoch.
    pub train_loss: f64,
    /// With `restarts` > 1: each start's final training loss, in order.
    pub restart_losses: Vec<f64>,
    /// The start that was kept (lowest final training loss).
    pub kept_start: usize,
    /// Mean squared error of the trained network on the normalised
    /// validation targets.
    pub validation_loss: f64,
    /// Share of validation runs whose prediction falls on the wrong side of
    /// 0.5 for their population label.
    pub error_by_population: f64,
    /// Share of validation runs whose prediction falls on the other side of
    /// 0.5 from their true k*.
    pub error_by_true_target: f64,
    /// Confusion matrix by population: rows true, columns predicted.
    pub confusion: [[usize; 2]; 2],
    /// Closed-loop routing, when the experiment declares an `outcome`.
    pub routing: Option<Routing>,
    /// The least error by population label that any classifier reading only
    /// the target could reach, when both populations draw it uniformly
    /// (equal priors): half the overlap integral of min(p_soft, p_rigid).
    pub bayes_floor: Option<f64>,
    /// What that best rule, given each validation cell's true target,
    /// misclassifies on these validation cells: the floor is an
    /// expectation, about which a sample of n cells scatters by
    /// √(f (1 − f) / n) (±3.4 % for f = 22.5 %, n = 150).
    pub bayes_rule_on_validation: Option<f64>,
    /// Every validation run.
    pub validation: Vec<Judged>,
}

/// Judge the validation runs against the trained network.
#[allow(clippy::too_many_arguments)]
pub fn judge(
    name: &str,
    target: &str,
    pops: Vec<String>,
    trained: &Trained,
    stages: Vec<Stage>,
    train: &[RunResult],
    validation: &[RunResult],
    bayes: Option<&BayesRule>,
) -> Report {
    let loss = |rs: &[RunResult]| {
        let x: Vec<Vec<f64>> = rs
            .iter()
            .map(|r| trained.inputs.apply(&r.fingerprint))
            .collect();
        let t: Vec<Vec<f64>> = rs
            .iter()
            .map(|r| trained.targets.apply(&[r.target]))
            .collect();
        let xr: Vec<&[f64]> = x.iter().map(|v| v.as_slice()).collect();
        let tr: Vec<&[f64]> = t.iter().map(|v| v.as_slice()).collect();
        trained.mlp.loss(&xr, &tr, neural::LossKind::Mse)
    };
    let mut confusion = [[0usize; 2]; 2];
    let mut wrong_pop = 0;
    let mut wrong_true = 0;
    let mut wrong_bayes = 0;
    let closed = !validation.is_empty() && validation.iter().all(|r| r.closed_loop.is_some());
    let routed = closed
        && validation.iter().all(|r| {
            r.closed_loop
                .as_ref()
                .is_some_and(|c| !c.last_frame.is_empty())
        });
    let mut routing = Routing {
        error: 0.0,
        wrong: 0,
        unrouted: 0,
        against_decision: 0,
        confusion: vec![vec![0; pops.len() + 1]; pops.len()],
    };
    let judged: Vec<Judged> = validation
        .iter()
        .map(|r| {
            // In closed loop the network's answer is the one it gave in the
            // time loop, which is what opened the gate.
            let predicted = match &r.closed_loop {
                Some(c) => c.output.first().copied().unwrap_or(f64::NAN),
                None => trained.predict(&r.fingerprint)[0],
            };
            let truth = trained.targets.apply(&[r.target])[0];
            let label = pops.iter().position(|p| *p == r.population).unwrap_or(0);
            let class = usize::from(predicted >= 0.5);
            confusion[label][class] += 1;
            wrong_pop += usize::from(class != label);
            wrong_true += usize::from((predicted >= 0.5) != (truth >= 0.5));
            if let Some(b) = bayes {
                wrong_bayes += usize::from(b.decide(r.target) != label);
            }
            let region = r.closed_loop.as_ref().and_then(|c| c.region.clone());
            if routed {
                let at = region
                    .as_ref()
                    .and_then(|g| pops.iter().position(|p| p == g));
                routing.confusion[label][at.unwrap_or(pops.len())] += 1;
                routing.wrong += usize::from(at != Some(label));
                routing.unrouted += usize::from(at.is_none());
                routing.against_decision += usize::from(at != Some(class));
            }
            Judged {
                run: r.run,
                population: r.population.clone(),
                truth,
                predicted,
                region,
            }
        })
        .collect();
    let n = judged.len().max(1) as f64;
    routing.error = routing.wrong as f64 / n;
    Report {
        provenance: trained.provenance.clone().unwrap_or_default(),
        made_by: crate::provenance::Invocation::default(),
        experiment: name.to_string(),
        target: target.to_string(),
        train: train.len(),
        validate: judged.len(),
        populations: pops,
        training_stages: stages,
        train_loss: trained.loss_history.last().copied().unwrap_or(f64::NAN),
        restart_losses: trained.restart_losses.clone(),
        kept_start: trained.kept_start,
        validation_loss: loss(validation),
        error_by_population: wrong_pop as f64 / n,
        error_by_true_target: wrong_true as f64 / n,
        confusion,
        routing: routed.then_some(routing),
        bayes_floor: bayes.map(BayesRule::floor),
        bayes_rule_on_validation: bayes.map(|_| wrong_bayes as f64 / n),
        validation: judged,
    }
}

/// The best classifier of two populations whose target is uniform on an
/// interval each, given the target alone, with equal priors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BayesRule {
    /// Each population's interval (lo, hi), in population order.
    pub ranges: [(f64, f64); 2],
}

impl BayesRule {
    /// The rule of the experiment's two populations, when the scene draws
    /// the target uniformly for each; `None` otherwise.
    pub fn of(
        src: &SceneSource,
        seed: Option<u64>,
        target: &str,
        pops: &[String],
    ) -> Option<BayesRule> {
        let mut ranges = Vec::new();
        for p in pops {
            let r = Realization {
                seed,
                run_index: None,
                population: Some(p.clone()),
            };
            let m = src.build(&r).ok()?;
            match m
                .parameters
                .iter()
                .find(|q| q.name == target)?
                .distribution?
            {
                crate::model::Distribution::Uniform { lo, hi } if hi > lo => ranges.push((lo, hi)),
                _ => return None,
            }
        }
        let [a, b] = ranges[..] else {
            return None;
        };
        Some(BayesRule { ranges: [a, b] })
    }

    /// The expected error of the rule: half the overlap of the two
    /// densities, ½ ∫ min(p₁, p₂) dk.
    pub fn floor(&self) -> f64 {
        let [(a0, a1), (b0, b1)] = self.ranges;
        let overlap = (a1.min(b1) - a0.max(b0)).max(0.0);
        let density = (1.0 / (a1 - a0)).min(1.0 / (b1 - b0));
        0.5 * overlap * density
    }

    /// The population (0 or 1) the rule assigns to target `k`: the one of
    /// higher density there (the first on a tie, or where neither reaches).
    pub fn decide(&self, k: f64) -> usize {
        let density = |(lo, hi): (f64, f64)| {
            if (lo..=hi).contains(&k) {
                1.0 / (hi - lo)
            } else {
                0.0
            }
        };
        usize::from(density(self.ranges[1]) > density(self.ranges[0]))
    }
}

/// The Bayes floor of two uniform populations (see [`BayesRule::floor`]).
pub fn bayes_floor(
    src: &SceneSource,
    seed: Option<u64>,
    target: &str,
    pops: &[String],
) -> Option<f64> {
    BayesRule::of(src, seed, target, pops).map(|b| b.floor())
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// The report as Markdown tables.
pub fn markdown(r: &Report) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let n = r.validate;
    let wrong = |x: f64| (x * n as f64).round() as usize;
    let _ = writeln!(s, "# {}\n\n| | |\n|---|---|", r.experiment);
    let _ = writeln!(s, "| training runs | {} |", r.train);
    let _ = writeln!(s, "| validation runs | {n} |");
    let stages: Vec<String> = r
        .training_stages
        .iter()
        .map(|t| format!("{} runs × {} epochs", t.samples, t.epochs))
        .collect();
    let _ = writeln!(
        s,
        "| training stages (while simulations ran) | {} |",
        stages.join(", then ")
    );
    if r.restart_losses.len() > 1 {
        let losses: Vec<String> = r
            .restart_losses
            .iter()
            .map(|l| format!("{l:.2e}"))
            .collect();
        let _ = writeln!(
            s,
            "| starts trained (final training losses); the lowest kept | {} ({}); start {} |",
            r.restart_losses.len(),
            losses.join(", "),
            r.kept_start
        );
    }
    let _ = writeln!(
        s,
        "| final training loss (the experiment's loss) | {:.4e} |",
        r.train_loss
    );
    let _ = writeln!(
        s,
        "| validation MSE on the normalised target | {:.4e} |",
        r.validation_loss
    );
    let _ = writeln!(
        s,
        "| validation error by population | {} ({} of {n}) |",
        pct(r.error_by_population),
        wrong(r.error_by_population)
    );
    let _ = writeln!(
        s,
        "| validation error against the true side (`{}` normalised < 0.5 or not) | {} ({} of {n}) |",
        r.target,
        pct(r.error_by_true_target),
        wrong(r.error_by_true_target)
    );
    match &r.routing {
        Some(g) => {
            let _ = writeln!(
                s,
                "| closed-loop routing error (runs that ended outside their population's region) | {} ({} of {n}) |",
                pct(g.error),
                g.wrong
            );
            let _ = writeln!(s, "| runs that ended in no region | {} |", g.unrouted);
            let _ = writeln!(
                s,
                "| runs that ended elsewhere than the network sent them | {} |",
                g.against_decision
            );
        }
        None => {
            let _ = writeln!(s, "| closed-loop routing error | — (no `outcome`) |");
        }
    }
    let _ = writeln!(
        s,
        "| Bayes floor by population label | {} |",
        r.bayes_floor.map_or("—".to_string(), pct)
    );
    if let Some(b) = r.bayes_rule_on_validation {
        let _ = writeln!(
            s,
            "| that best rule, given the true target, on these validation runs | {} ({} of {n}) |",
            pct(b),
            wrong(b)
        );
    }
    let p = &r.populations;
    let _ = writeln!(
        s,
        "\nConfusion (rows: true population, columns: predicted):\n\n| | {} | {} |\n|---|---|---|",
        p[0], p[1]
    );
    for (i, row) in r.confusion.iter().enumerate() {
        let _ = writeln!(s, "| {} | {} | {} |", p[i], row[0], row[1]);
    }
    if let Some(g) = &r.routing {
        let _ = writeln!(
            s,
            "\nRouting in closed loop (rows: true population, columns: region reached):\n"
        );
        let _ = writeln!(s, "| | {} | no region |", p.join(" | "));
        let _ = writeln!(s, "|{}", "---|".repeat(p.len() + 2));
        for (i, row) in g.confusion.iter().enumerate() {
            let cells: Vec<String> = row.iter().map(|c| c.to_string()).collect();
            let _ = writeln!(s, "| {} | {} |", p[i], cells.join(" | "));
        }
    }
    let _ = writeln!(
        s,
        "\n{}",
        crate::provenance::made_line(&r.provenance, &r.made_by)
    );
    s
}
