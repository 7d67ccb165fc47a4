//! Parameters, the scene block and types.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::ast::Ident;
use crate::syntax::Span;

// ---------------------------------------------------------------------
// Parameters.
// ---------------------------------------------------------------------

/// A parameter whose definition uses itself, found at `at`; `def` is its
/// definition.
pub(in crate::model) fn param_cycle(at: &Ident, def: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ParamCycle,
        at.span,
        format!("parameter `{}` depends on itself", at.name),
    )
    .label("used here while it is being defined")
    .help("break the cycle: one of the parameters must not use the other")
    .note(def, "defined here")
}

// ---------------------------------------------------------------------
// The scene block and types.
// ---------------------------------------------------------------------

/// A z axis (`z` of the scene, a mirror in z) in a 2-D scene; `help` says
/// what to do where it stands.
pub(in crate::model) fn no_z_axis(span: Span, help: &str) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, "a 2-D scene has no z axis")
        .label("z in 2-D")
        .help(help.to_string())
}

/// A run of `n` steps, more than [`crate::limit::MAX_STEPS`]; `n` is shown
/// as the reader has it (`1e12` from a duration, a count from `steps`).
pub(in crate::model) fn too_many_steps(span: Span, n: &str, max: &str) -> Diagnostic {
    Diagnostic::new(
        Code::Limit,
        span,
        format!("the run would take {n} steps, more than {max}"),
    )
    .label("too many steps")
    .help("shorten the duration or lengthen the time step")
}

/// An axis of the scene (`key`) not given as `lo .. hi, boundary`.
pub(in crate::model) fn axis_form(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        format!("`{key}` takes a range and a boundary"),
    )
    .label("expected `lo .. hi, boundary`")
    .help(format!("write `{key} 0 um .. 100 um, periodic`"))
}

/// An axis of the scene (`key`) whose upper bound is not above its lower.
pub(in crate::model) fn empty_axis(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(Code::ValueRange, span, format!("the {key} range is empty"))
        .label("upper bound not above lower")
        .help("write the lower bound first")
}

/// A particle type with no `mass` (and not a neuron type).
pub(in crate::model) fn type_without_mass(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        name.span,
        format!("type `{}` needs a `mass`", name.name),
    )
    .label("no mass")
    .help("add `mass 1e-11 kg` to the type (or `neuron` for a neuron type)")
}

/// A per-particle property declared twice in one type.
pub(in crate::model) fn duplicate_type_property(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyDuplicate,
        name.span,
        format!("property `{}` is declared twice", name.name),
    )
    .label("declared again")
}

/// A `type` property given something other than a type name.
pub(in crate::model) fn not_a_type_name(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "`type` takes the name of a particle type",
    )
    .label("not a type name")
}

/// A generator sets a per-particle property (`name`) its type `ty` does
/// not carry.
pub(in crate::model) fn property_not_carried(name: &Ident, ty: &str) -> Diagnostic {
    not_carried(name, ty).help(format!(
        "declare it in the type: `type {ty} {{ {} = … }}`",
        name.name
    ))
}

/// A transition compares a property (`name`) that its `from` type `ty`
/// does not carry; `help` is a did-you-mean or how to declare it.
pub(in crate::model) fn transition_property_not_carried(
    name: &Ident,
    ty: &str,
    help: String,
) -> Diagnostic {
    not_carried(name, ty).help(help)
}

fn not_carried(name: &Ident, ty: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        name.span,
        format!("type `{ty}` carries no property `{}`", name.name),
    )
    .label("not carried")
}
