//! Drives: the parameter a `drive` sets and the live expression it reads.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;

/// A `drive` whose path does not end in a parameter's key.
pub(in crate::model) fn drive_without_key(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "a drive sets a parameter: its path ends in the parameter's key",
    )
    .label("no parameter named")
    .help("write the interaction's path, a dot and the key: `drive gate.push.force = …`")
}

/// An interaction `name` (`kind style`) that has no parameter `key`;
/// `help` lists its keys or a near one.
pub(in crate::model) fn drive_unknown_key(
    span: Span,
    key: &str,
    name: &str,
    what: &str,
    help: String,
) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("`{what}` `{name}` has no parameter `{key}`"),
    )
    .label("no such parameter")
    .help(help)
}

/// An interaction whose parameters a drive cannot set, and why.
pub(in crate::model) fn not_drivable(span: Span, name: &str, what: &str, why: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("the parameters of `{what}` `{name}` cannot be driven"),
    )
    .label("not drivable")
    .help(why.to_string())
}

/// A scalar parameter given a vector, or a vector one given a scalar.
pub(in crate::model) fn drive_shape(span: Span, key: &str, vector: bool, dim: usize) -> Diagnostic {
    let (msg, help) = if vector {
        (
            format!("`{key}` is a vector"),
            if dim == 2 {
                "write its components: `(fx, fy)`".to_string()
            } else {
                "write its components: `(fx, fy, fz)`".to_string()
            },
        )
    } else {
        (
            format!("`{key}` is a scalar"),
            "write one value".to_string(),
        )
    };
    Diagnostic::new(Code::ValueKind, span, msg)
        .label(if vector {
            "not a vector"
        } else {
            "not a scalar"
        })
        .help(help)
}

/// Something a live expression (one read during the run) cannot hold.
pub(in crate::model) fn not_live(span: Span, what: &str, help: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("{what} cannot be read during the run"),
    )
    .label("not available during the run")
    .help(help.to_string())
}

/// A function that a live expression cannot call.
pub(in crate::model) fn live_function(span: Span, f: &str, functions: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{f}` cannot take a value read during the run"),
    )
    .label("not available during the run")
    .help(format!(
        "the functions of a live value are {functions}; a random draw goes into a `param`"
    ))
}

/// A sensor of several channels read without saying which.
pub(in crate::model) fn which_channel(span: Span, sensor: &str, channels: usize) -> Diagnostic {
    Diagnostic::new(
        Code::SelectorNotOne,
        span,
        format!("sensor `{sensor}` records {channels} channels: say which one"),
    )
    .label("which channel?")
    .help(format!(
        "write `{sensor}[0]` … `{sensor}[{}]`",
        channels - 1
    ))
}

/// A sensor channel out of range.
pub(in crate::model) fn channel_out_of_range(
    span: Span,
    sensor: &str,
    channels: usize,
    k: i64,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!(
            "sensor `{sensor}` has channels 0 to {}, not {k}",
            channels - 1
        ),
    )
    .label("no such channel")
    .help(format!("write an index from 0 to {}", channels - 1))
}

/// A parameter that an earlier drive already sets.
pub(in crate::model) fn driven_twice(span: Span, key: &str, name: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("`{key}` of `{name}` is driven twice"),
    )
    .label("driven again here")
    .help("write one drive for it, its value the sum or the choice of the two")
}

/// A `stop when … for T` with T < 0.
pub(in crate::model) fn negative_hold(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        "a condition cannot hold for a negative time",
    )
    .label("negative")
    .help("write a time ≥ 0, or leave `for` out to stop as soon as it holds")
}

/// `change(…)` outside an experiment's `reward`, the one expression read
/// once per control step.
pub(in crate::model) fn change_outside_reward(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "`change` is read only in an experiment's `reward`",
    )
    .label("no previous value here")
    .help("`change(x)` is x minus its value at the previous control step; elsewhere, read the value itself or record it with a sensor")
}

/// A field named as a declared property or a built-in quantity (`record NAME`
/// would be ambiguous).
pub(in crate::model) fn field_is_property(span: Span, name: &str, what: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameDuplicate,
        span,
        format!("`{name}` is {what} and a field"),
    )
    .label("already taken")
    .help("a sensor's `record` names either; give the field another name")
}

/// A field that reads a name other than a coordinate, the time or a
/// parameter (a sensor, a neuron, or nothing known).
pub(in crate::model) fn field_reads_run(span: Span, text: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("a field cannot read `{text}`"),
    )
    .label("not a coordinate, the time or a parameter")
    .help("a field is a function of the coordinates `x`, `y`, `z`, the time `t` and parameters only; a value the run decides (a sensor, a neuron) belongs in a `drive`")
}

/// `stop when decided` in a scene without exactly one experiment.
pub(in crate::model) fn decided_which(span: Span, experiments: &[String]) -> Diagnostic {
    let (message, help) = match experiments {
        [] => (
            "`decided` reads an experiment's outcome, and the scene has no `experiment`".to_string(),
            "add an `experiment` with an `outcome { … }` block, or stop on a comparison (`stop when x > 3 um`)".to_string(),
        ),
        _ => (
            format!(
                "`decided` of which experiment? The scene has {}",
                experiments.len()
            ),
            format!(
                "name one: {}",
                experiments
                    .iter()
                    .map(|e| format!("`decided {e}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
    };
    Diagnostic::new(Code::NameUnknown, span, message)
        .label("here")
        .help(help)
}

/// `stop when decided` of an experiment without an `outcome`.
pub(in crate::model) fn decided_without_outcome(span: Span, experiment: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("experiment `{experiment}` has no `outcome`, so nothing is decided"),
    )
    .label("reads the outcome")
    .help("give the experiment an `outcome { of SENSOR; region NAME { … } }` block")
}
