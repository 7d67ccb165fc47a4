//! Generators, components and placements, and imports.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::ast::Ident;
use crate::syntax::Span;

// ---------------------------------------------------------------------
// Generators.
// ---------------------------------------------------------------------

/// A generator (`name`) whose shape holds no particle.
pub(in crate::model) fn generator_empty(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::GroupEmpty,
        name.span,
        format!("`{}` makes no particles", name.name),
    )
    .label("empty")
    .help("check its count, spacing or size")
}

/// `velocity thermal` with other than one temperature (`found` says what).
pub(in crate::model) fn thermal_form(span: Span, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`velocity thermal` takes one temperature, found {found}"),
    )
    .label("not one temperature")
    .help("write `velocity thermal 300 K`: Maxwell–Boltzmann velocities at 300 K")
}

/// Particles beyond [`crate::limit::MAX_PARTICLES`]: the scene would hold
/// more (`message` says what would), `help` says how to make fewer.
pub(in crate::model) fn too_many_particles(span: Span, message: String, help: &str) -> Diagnostic {
    Diagnostic::new(Code::Limit, span, message)
        .label("too many particles")
        .help(help.to_string())
}

/// A generator that lacks one of a set of properties, or a combination of
/// them: `message` says which, `label` asks the question, `help` shows
/// what to add.
pub(in crate::model) fn missing_one_of(
    head: Span,
    message: String,
    label: &str,
    help: &str,
) -> Diagnostic {
    Diagnostic::new(Code::PropertyMissing, head, message)
        .label(label.to_string())
        .help(help.to_string())
}

/// A zero vector where a direction or an axis is needed; `help`, if any,
/// shows one.
pub(in crate::model) fn zero_vector(
    span: Span,
    message: &str,
    label: &str,
    help: Option<&str>,
) -> Diagnostic {
    let d = Diagnostic::new(Code::ValueRange, span, message.to_string()).label(label.to_string());
    match help {
        Some(h) => d.help(h.to_string()),
        None => d,
    }
}

/// A polyline of fewer than two points.
pub(in crate::model) fn polyline_too_short(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        "a polyline needs at least two points",
    )
    .label("one point")
    .help("list the vertices separated by commas")
}

/// A ring of `n` < 3 particles.
pub(in crate::model) fn ring_too_small(head: Span, n: impl std::fmt::Display) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        head,
        format!("a ring needs at least 3 particles, this one has {n}"),
    )
    .label("too few")
    .help("raise `count` or lower `spacing`")
}

/// A form only meaningful in another dimension: `message` says which, the
/// `label` names it, `help` the alternative (`lattice hex` in 3-D, an axis
/// of a 2-D rotation).
pub(in crate::model) fn wrong_dimensionality(
    span: Span,
    message: &str,
    label: &str,
    help: &str,
) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, message.to_string())
        .label(label.to_string())
        .help(help.to_string())
}

// ---------------------------------------------------------------------
// Components, placements and loops.
// ---------------------------------------------------------------------

/// A component placed inside itself, directly or through the components in
/// `chain` ("a → b"), or nested deeper than
/// [`crate::limit::MAX_COMPONENT_DEPTH`].
pub(in crate::model) fn component_recursion(span: Span, name: &str, chain: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ComponentRecursion,
        span,
        format!("component `{name}` places itself (through {chain})"),
    )
    .label("placed again here")
    .help("a component cannot contain itself; place the parts side by side")
}

/// A named argument (`n`) that the component `comp` does not declare.
pub(in crate::model) fn component_param_unknown(
    n: &Ident,
    comp: &Ident,
    help: String,
) -> Diagnostic {
    Diagnostic::new(
        Code::ComponentParamUnknown,
        n.span,
        format!("component `{}` has no parameter `{}`", comp.name, n.name),
    )
    .label("unknown parameter")
    .help(help)
    .note(comp.span, "declared here")
}

/// Positional argument number `i` (from 1) to a component `comp` of
/// `count` parameters, listed in `params`.
pub(in crate::model) fn component_extra_argument(
    span: Span,
    comp: &str,
    count: usize,
    i: usize,
    params: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::ComponentParamUnknown,
        span,
        format!("component `{comp}` takes {count} argument(s), but this is argument {i}"),
    )
    .label("one too many")
    .help(format!("`{comp}` takes {params}"))
}

/// A component parameter `name` given twice in one placement.
pub(in crate::model) fn component_param_twice(span: Span, name: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ComponentParamUnknown,
        span,
        format!("parameter `{name}` is given twice"),
    )
    .label("given again here")
}

/// A placement of `comp` that gives no value to `param`, which has no
/// default.
pub(in crate::model) fn component_param_missing(
    span: Span,
    comp: &str,
    param: &Ident,
) -> Diagnostic {
    Diagnostic::new(
        Code::ComponentParamMissing,
        span,
        format!("component `{comp}` needs a value for `{}`", param.name),
    )
    .label(format!("`{}` not given", param.name))
    .help(format!("pass it as `{comp}({} = …)`", param.name))
    .note(param.span, "declared without a default here")
}

/// Loop iterations and placements beyond [`crate::limit::MAX_ITERATIONS`].
pub(in crate::model) fn too_many_iterations(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::Limit,
        span,
        format!(
            "more than {} loop iterations and placements",
            crate::limit::MAX_ITERATIONS
        ),
    )
    .label("the limit is passed here")
    .help("check the loop bounds")
}

/// A wildcard (`*`, `[*]`) in the name of an instance.
pub(in crate::model) fn wildcard_instance(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, "an instance name cannot hold `*`")
        .label("wildcard")
        .help("name the instance, e.g. `as up[i]`")
}

// ---------------------------------------------------------------------
// Imports.
// ---------------------------------------------------------------------

/// An import that closes a cycle; `chain` lists the files ("a → b → a").
pub(in crate::model) fn import_cycle(span: Span, chain: &str) -> Diagnostic {
    Diagnostic::new(Code::ImportCycle, span, format!("circular import: {chain}"))
        .label("imports a file that is already being imported")
        .help("move what both files need into a third file that both import")
}

/// An imported `path` that cannot be read, for the reason `why`.
pub(in crate::model) fn import_missing(span: Span, path: &str, why: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ImportMissing,
        span,
        format!("cannot read `{path}`: {why}"),
    )
    .label("imported here")
    .help("an import's path is relative to the folder of the file that imports it")
}
