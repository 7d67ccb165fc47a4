//! Transitions and switches: particles that change type, interactions turned on or off.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;

// ---------------------------------------------------------------------
// Transitions.
// ---------------------------------------------------------------------

/// A transition (`name`) whose `to` type is its `from` type, `ty`.
pub(in crate::model) fn transition_to_itself(span: Span, name: &str, ty: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("transition `{name}` leads from `{ty}` to itself"),
    )
    .label("the same type")
    .help("a transition changes a particle's type: name another type after `to`")
}

/// A transition whose condition does not start with a property's name.
pub(in crate::model) fn transition_not_a_property(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "a transition compares a particle property: write its name",
    )
    .label("not a property name")
    .help("write e.g. `when temperature < 273 K`")
}

/// A transition from type `from` into type `to`, which does not carry the
/// property `missing` that `from` carries: its value would be lost.
pub(in crate::model) fn transition_loses_property(
    span: Span,
    to: &str,
    missing: &str,
    from: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("type `{to}` does not carry `{missing}`, which `{from}` carries"),
    )
    .label("the value would be lost")
    .help(format!("declare `{missing} = …` in type `{to}` too"))
}

/// A transition on a property `prop` of a type `ty` that has no particles
/// (so the property has no column yet).
pub(in crate::model) fn transition_without_particles(
    span: Span,
    prop: &str,
    ty: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::GroupEmpty,
        span,
        format!("no particle carries `{prop}`: type `{ty}` has none"),
    )
    .label("no particles")
    .help("make particles of this type, or remove the transition")
}

/// A second `bond` block in a transition.
pub(in crate::model) fn second_transition_bond(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyDuplicate,
        span,
        "a transition forms one kind of bond",
    )
    .label("a second `bond`")
    .help("keep one `bond harmonic { … }`")
}

/// A transition's `bond` of a `style` other than `harmonic`, or of none.
pub(in crate::model) fn transition_bond_style(span: Span, style: Option<&str>) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        match style {
            Some(o) => format!("a transition cannot form `{o}` bonds"),
            None => "a transition's bond needs a style".into(),
        },
    )
    .label("not `harmonic`")
    .help("write `bond harmonic { k 10 N/m; within 1.2 mm }`")
}

/// A transition bond's `with` listing something other than type names.
pub(in crate::model) fn with_not_type_names(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, "`with` lists type names")
        .label("not a type name")
        .help("write e.g. `with ice, plate`")
}

// ---------------------------------------------------------------------
// Switches.
// ---------------------------------------------------------------------

/// A switch whose target (`text`, as written) matches no interaction;
/// `help` is a did-you-mean or how to name one.
pub(in crate::model) fn no_interaction_matches(
    span: Span,
    text: &str,
    verb: &str,
    help: String,
) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("no interaction matches `{text}`"),
    )
    .label(format!("nothing to {verb}"))
    .help(help)
}

/// A switch `at` a negative time.
pub(in crate::model) fn negative_switch_time(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueRange, span, "a switch time cannot be negative").label("negative")
}
