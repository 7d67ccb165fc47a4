//! Experiments: their target, network, populations and training.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;

// ---------------------------------------------------------------------
// The experiment block.
// ---------------------------------------------------------------------

/// A `target` (`text`, as written) that is not a declared parameter;
/// `help` is a did-you-mean or what a target is.
pub(in crate::model) fn target_not_parameter(span: Span, text: &str, help: String) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("the target `{text}` is not a parameter"),
    )
    .label("not a parameter")
    .help(help)
}

/// An experiment with no `network`, in a scene of other than one network.
pub(in crate::model) fn experiment_without_network(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        span,
        "this experiment needs `network`",
    )
    .label("which network is trained?")
    .help("add `network NAME`")
}

/// A second `key` block (`training`, `outcome`) in an experiment; `first`
/// is the first one.
pub(in crate::model) fn second_experiment_block(span: Span, key: &str, first: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyDuplicate,
        span,
        format!("an experiment has one `{key}` block"),
    )
    .label(format!("a second `{key}` block"))
    .help("merge the two blocks")
    .note(first, "the first one")
}

/// `train` + `validate` runs more than the experiment's `runs`.
pub(in crate::model) fn runs_exceeded(
    span: Span,
    train: i64,
    validate: i64,
    runs: i64,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("train ({train}) + validate ({validate}) exceed the {runs} runs"),
    )
    .label("more runs used than made")
    .help("raise `runs` or lower `train`/`validate`")
}

// ---------------------------------------------------------------------
// Populations.
// ---------------------------------------------------------------------

/// A `population` block with no name.
pub(in crate::model) fn unnamed_population(span: Span) -> Diagnostic {
    Diagnostic::new(Code::PropertyMissing, span, "a population needs a name")
        .label("unnamed")
        .help("write `population soft { … }`")
}

// ---------------------------------------------------------------------
// Training.
// ---------------------------------------------------------------------

/// A `momentum` `x` outside [0, 1).
pub(in crate::model) fn momentum_out_of_range(span: Span, x: f64) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("`momentum` must lie in [0, 1), found {x}"),
    )
    .label("out of range")
    .help("typical values are 0.9 or 0.99")
}

/// `momentum` given with an optimizer other than `sgd`.
pub(in crate::model) fn momentum_without_sgd(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        "`momentum` applies to `optimizer sgd` only",
    )
    .label("not used by adam")
    .help("remove it, or use `optimizer sgd`")
}

/// An experiment whose network fires every interval or reads several
/// sensors: the supervised trainer reads one fingerprint per run.
pub(in crate::model) fn experiment_network_not_once(span: Span, network: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("the experiment trains `{network}`, which fires every interval or reads several sensors"),
    )
    .label("not a fingerprint classifier")
    .help("an experiment trains a network that fires once on one sensor's frames: give it one `from` and no `every`")
}
