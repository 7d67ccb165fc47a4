//! The report of a reinforcement-learning experiment: the learning curve
//! (one point per update) and the evaluation of the learnt policy beside
//! each baseline, over the same new-seed runs.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::EpisodeRow;
use crate::model::{Learning, RlMethod};
use crate::neural::learner::UpdateStats;
use crate::provenance::Provenance;
use crate::units::{format_quantity, Dimension};

/// One controller's evaluation episodes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluated {
    /// `policy`, or `baseline NAME`.
    pub controller: String,
    /// Each episode's return (Σ rewards, SI), in run order.
    pub returns: Vec<f64>,
    /// Their mean.
    pub mean: f64,
    /// Their sample standard deviation.
    pub sd: f64,
    /// Each episode's score (the mean over its agents), if the experiment
    /// declares a `score`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scores: Vec<f64>,
    /// Their mean (`None` without a score: a report compares equal to
    /// itself, as NaN would not).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub score_mean: Option<f64>,
    /// Their sample standard deviation (`None` without a score).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub score_sd: Option<f64>,
}

/// What `results.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LearningReport {
    /// What it was made from.
    pub provenance: Provenance,
    /// How: the command and the scene's file.
    pub made_by: crate::provenance::Invocation,
    /// The experiment.
    pub experiment: String,
    /// The method.
    pub method: RlMethod,
    /// Training episodes.
    pub episodes: usize,
    /// Episodes per update.
    pub batch: usize,
    /// The reward's unit (SI).
    pub reward_unit: String,
    /// The score's unit (SI), if the experiment declares a score.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub score_unit: Option<String>,
    /// The reward scale fitted on the first batch (rewards are divided by
    /// it for learning), SI.
    pub reward_scale: f64,
    /// Hash of the learnt policy (`policy.json`).
    pub policy: String,
    /// The learning curve: one entry per update.
    pub curve: Vec<UpdateStats>,
    /// The learnt policy (its mode), then each baseline.
    pub evaluation: Vec<Evaluated>,
    #[serde(skip)]
    dimension: Dimension,
    #[serde(skip)]
    score_dimension: Dimension,
}

/// Judge the rows of an experiment.
#[allow(clippy::too_many_arguments)]
pub fn judge(
    l: &Learning,
    provenance: Provenance,
    policy: &str,
    reward_scale: f64,
    curve: Vec<UpdateStats>,
    rows: &[EpisodeRow],
    episodes: usize,
    evaluate: usize,
) -> LearningReport {
    let evaluation = rows[episodes..]
        .chunks(evaluate.max(1))
        .map(|c| {
            let returns: Vec<f64> = c.iter().map(|r| r.total_reward).collect();
            let (mean, sd) = mean_sd(&returns);
            let scores: Vec<f64> = c.iter().filter_map(|r| r.score).collect();
            let (score_mean, score_sd) = if scores.is_empty() {
                (None, None)
            } else {
                let (m, sd) = mean_sd(&scores);
                (Some(m), Some(sd))
            };
            Evaluated {
                controller: c[0].controller.clone(),
                returns,
                mean,
                sd,
                scores,
                score_mean,
                score_sd,
            }
        })
        .collect();
    LearningReport {
        provenance,
        made_by: crate::provenance::Invocation::default(),
        experiment: l.name.clone(),
        method: l.training.method,
        episodes,
        batch: l.training.batch,
        reward_unit: l.reward_dimension.unit(),
        score_unit: (!l.scores.is_empty()).then(|| l.score_dimension.unit()),
        reward_scale,
        policy: policy.to_string(),
        curve,
        evaluation,
        dimension: l.reward_dimension,
        score_dimension: l.score_dimension,
    }
}

/// Mean and sample standard deviation.
fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    if x.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

/// The report as Markdown.
pub fn markdown(r: &LearningReport) -> String {
    let q = |x: f64| format_quantity(x, r.dimension);
    let mut s = String::new();
    let method = match r.method {
        RlMethod::Ppo => "PPO",
        RlMethod::Reinforce => "REINFORCE",
    };
    let _ = writeln!(
        s,
        "# {}: {method}, {} episodes in batches of {}\n",
        r.experiment, r.episodes, r.batch
    );
    if let (Some(first), Some(last)) = (r.curve.first(), r.curve.last()) {
        let _ = writeln!(
            s,
            "Mean return per training batch: {} (first) → {} (last, update {}).\n",
            q(first.mean_return),
            q(last.mean_return),
            last.update
        );
    }
    let n = r.evaluation.first().map_or(0, |e| e.returns.len());
    let _ = writeln!(
        s,
        "Evaluation: {n} episode{} per controller, the same new-seed runs for each (the policy takes its most likely action).\n",
        if n == 1 { "" } else { "s" }
    );
    let scored = r.score_unit.is_some();
    if scored {
        let _ = writeln!(
            s,
            "| controller | mean return | sd | mean score | sd | policy / controller (score) |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|");
    } else {
        let _ = writeln!(s, "| controller | mean return | sd | policy / controller |");
        let _ = writeln!(s, "|---|---|---|---|");
    }
    let first = r.evaluation.first();
    let nan = f64::NAN;
    let policy = first.map_or(nan, |e| {
        if scored {
            e.score_mean.unwrap_or(nan)
        } else {
            e.mean
        }
    });
    let qs = |x: f64| format_quantity(x, r.score_dimension);
    for e in &r.evaluation {
        let own = if scored {
            e.score_mean.unwrap_or(nan)
        } else {
            e.mean
        };
        // A mean a billion times smaller than the policy's is no
        // transport at all (rounding): no ratio is meaningful.
        let ratio = if e.controller == "policy" || own.abs() <= 1e-9 * policy.abs() {
            "—".to_string()
        } else {
            format!("{:.2}", policy / own)
        };
        let score = if scored {
            let (m, sd) = (e.score_mean.unwrap_or(nan), e.score_sd.unwrap_or(nan));
            format!(" {} | {} |", qs(m), qs(sd))
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} |{score} {ratio} |",
            e.controller,
            q(e.mean),
            q(e.sd)
        );
    }
    let _ = writeln!(s, "\nPolicy `{}` (policy.json).", r.policy);
    let _ = writeln!(
        s,
        "\n{}",
        crate::provenance::made_line(&r.provenance, &r.made_by)
    );
    s
}

/// Write `results.json`, `results.md` and `learning_curve.csv` (update,
/// episodes, mean return and the losses), and `training_returns.csv`
/// (each training episode's return), atomically.
pub fn write(r: &LearningReport, training: &[EpisodeRow], out: &Path) -> std::io::Result<()> {
    let json = serde_json::to_vec_pretty(r).map_err(std::io::Error::other)?;
    crate::io::atomic::write(&out.join("results.json"), &json)?;
    crate::io::atomic::write(&out.join("results.md"), markdown(r).as_bytes())?;
    let mut csv = format!(
        "update,episodes,mean_return_{},policy_loss,value_loss,entropy,kl\n",
        r.reward_unit.replace('/', "_per_")
    );
    for u in &r.curve {
        let _ = writeln!(
            csv,
            "{},{},{:e},{:e},{:e},{:e},{:e}",
            u.update, u.episodes, u.mean_return, u.policy_loss, u.value_loss, u.entropy, u.kl
        );
    }
    crate::io::atomic::write(&out.join("learning_curve.csv"), csv.as_bytes())?;
    let mut csv = String::from("episode,run,return\n");
    for e in training {
        let _ = writeln!(csv, "{},{},{:e}", e.index, e.run, e.total_reward);
    }
    crate::io::atomic::write(&out.join("training_returns.csv"), csv.as_bytes())
}
