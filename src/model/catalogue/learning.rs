//! Reinforcement-learning experiments: their policy, reward, baselines and
//! training.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;

/// A policy network that fires once: a policy acts at every control step.
pub(in crate::model) fn policy_fires_once(span: Span, network: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("the experiment's policy `{network}` fires once"),
    )
    .label("not a controller")
    .help(format!(
        "a policy acts every control step: give `{network}` an interval, `every 20 ms`"
    ))
}

/// Bernoulli actions from an output layer that is not logistic.
pub(in crate::model) fn bernoulli_needs_logistic(
    span: Span,
    network: &str,
    activation: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("on/off actions need probabilities, but the output of `{network}` is {activation}"),
    )
    .label("`bernoulli` reads each output as a probability")
    .help("give the output layer `activation logistic`, or use `actions gaussian`")
}

/// A key of a supervised experiment in one that learns from a reward.
pub(in crate::model) fn supervised_key(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("`{key}` belongs to a supervised experiment, and this one learns from `reward`"),
    )
    .label("not read with `reward`")
    .help("an experiment with `reward` has `episodes`, `evaluate`, `baseline` and `training { method … }`; remove this line, or remove `reward` to train on a target")
}

/// A key of reinforcement learning in a supervised experiment.
pub(in crate::model) fn learning_key(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("`{key}` belongs to an experiment that learns from a reward"),
    )
    .label("read only with `reward`")
    .help("add `reward EXPR` to learn by reinforcement, or remove this line")
}

/// A training key of the other kind of experiment.
pub(in crate::model) fn training_key_of_other_kind(
    span: Span,
    key: &str,
    learning: bool,
) -> Diagnostic {
    let (this, other) = if learning {
        ("reinforcement learning", "a supervised experiment's")
    } else {
        ("a supervised experiment", "reinforcement learning's")
    };
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("`{key}` is {other} training key, not read in {this}"),
    )
    .label("not read here")
    .help(if learning {
        "reinforcement learning reads `method`, `actions`, `spread`, `batch`, `epochs`, `learning_rate`, `gamma`, `lambda`, `clip`, `value` and `entropy`"
    } else {
        "a supervised experiment reads `batch`, `epochs`, `optimizer`, `momentum`, `learning_rate`, `loss` and `restarts`"
    })
}

/// A number outside the interval it must lie in (`gamma`, `lambda`, `clip`).
pub(in crate::model) fn outside_interval(
    span: Span,
    key: &str,
    x: f64,
    interval: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("`{key}` must lie in {interval}, found {x}"),
    )
    .label("out of range")
    .help(format!("give `{key}` a number in {interval}"))
}

/// `spread` with on/off actions, which have none.
pub(in crate::model) fn spread_without_gaussian(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        "`spread` is the initial σ of Gaussian actions, and these are on/off",
    )
    .label("not read with `actions bernoulli`")
    .help("remove it, or use `actions gaussian`")
}

/// `lambda`, `clip` or `value` with REINFORCE, which reads none of them.
pub(in crate::model) fn ppo_key_with_reinforce(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("`{key}` is read by PPO, and this experiment learns with REINFORCE"),
    )
    .label("not read with `method reinforce`")
    .help("remove it, or use `method ppo`")
}

/// A baseline that is neither `none`, `random` nor a block of actions.
pub(in crate::model) fn baseline_kind(span: Span, written: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("unknown baseline `{written}`"),
    )
    .label("not `none` or `random`")
    .help("a baseline is `baseline none` (every action 0), `baseline random`, or a hand-written controller `baseline NAME { action EXPR }` (`i` is the output's index)")
}

/// A baseline's action that reads a neuron: the baseline acts in the
/// network's place, so no neuron has a value it could read.
pub(in crate::model) fn baseline_reads_neurons(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "a baseline's action cannot read a neuron",
    )
    .label("reads a neuron")
    .help("a baseline acts in the network's place: write its action from the time `t`, the sensors and the parameters")
}
