//! Selections and groups, and the potentials read from them.

use super::super::groups::{Key, PathDisplay};
use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;

// ---------------------------------------------------------------------
// Selections and groups.
// ---------------------------------------------------------------------

/// A selection that must hold particles is empty; `msg` says which
/// ("this fix acts on an empty group").
pub(in crate::model) fn empty_group(span: Span, msg: &str) -> Diagnostic {
    Diagnostic::new(Code::GroupEmpty, span, msg.to_string())
        .label("no particles")
        .help("check the group's name, or that its generator makes particles")
}

/// Where one particle is expected, a selection of `n`.
pub(in crate::model) fn not_one_particle(span: Span, n: usize) -> Diagnostic {
    Diagnostic::new(
        Code::SelectorNotOne,
        span,
        format!("expected one particle, but this selects {n}"),
    )
    .label(format!("{n} particles"))
    .help("pick one with an index (`stem[0]`, `stem[-1]`) or `nearest(group, point)`")
}

/// A particle index `i` into a group of `n`.
pub(in crate::model) fn index_out_of_range(span: Span, i: i64, n: i64) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("index {i} is out of range: the group holds {n} particles"),
    )
    .label("no such particle")
    .help(format!(
        "use an index from 0 to {} (or -1 for the last)",
        n - 1
    ))
}

/// A selector function called with the wrong number of arguments:
/// `message` names it, `help` (if any) shows a call.
pub(in crate::model) fn selector_arity(
    span: Span,
    message: &str,
    help: Option<&str>,
) -> Diagnostic {
    let d = Diagnostic::new(Code::PropertyArity, span, message.to_string()).label("here");
    match help {
        Some(h) => d.help(h.to_string()),
        None => d,
    }
}

/// `type(…)` given something other than a type name.
pub(in crate::model) fn type_selector_not_a_name(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, "`type(…)` takes a type name").label("not a name")
}

/// An expression where particles are expected that selects none.
pub(in crate::model) fn not_a_selection(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "expected particles: a group, `all`, `type(…)` or `nearest(…)`",
    )
    .label("not a selection")
    .help("name a generator, an instance or a group, e.g. `cilia.*.root`")
}

/// A chain of selections using each other deeper than
/// [`crate::limit::MAX_GROUP_DEPTH`], reached at the group at `path`.
pub(in crate::model) fn group_chain_too_deep(span: Span, path: &[Key]) -> Diagnostic {
    Diagnostic::new(
        Code::Limit,
        span,
        format!(
            "group `{}` is reached through more than {} selections that use each other",
            PathDisplay(path),
            crate::limit::MAX_GROUP_DEPTH
        ),
    )
    .label("too deep a chain of groups")
    .help("select the particles of this group directly, or from a group nearer the start of the chain")
}

/// A selection (`group name = …`) at `path` that uses itself, directly or
/// through other selections.
pub(in crate::model) fn group_cycle(span: Span, path: &[Key]) -> Diagnostic {
    Diagnostic::new(
        Code::GroupCycle,
        span,
        format!("group `{}` is defined through itself", PathDisplay(path)),
    )
    .label("its selection uses it")
    .help("a selection cannot contain itself")
}

// ---------------------------------------------------------------------
// Potentials.
// ---------------------------------------------------------------------

/// An angle parameter `key` of a potential outside [0, 180] deg.
pub(in crate::model) fn angle_out_of_range(span: Span, key: &str, radians: f64) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!(
            "`{key}` must lie in [0, 180] deg, found {:.4} deg",
            radians.to_degrees()
        ),
    )
    .label("out of range")
    .help("angles between bonds lie between 0 and 180 deg")
}

/// A potential (`kind` `style`, e.g. "pair soft") refused by its own check
/// of its parameters together; `why` is the potential's reason.
pub(in crate::model) fn refused(span: Span, kind: &str, style: &str, why: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("this {kind} {style} cannot be built: {why}"),
    )
    .label("refused")
    .help("change its parameters as the message says")
}
