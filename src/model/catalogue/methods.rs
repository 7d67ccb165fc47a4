//! Particle methods: their forms, slabs, the properties and radii they read.

use crate::diagnostics::{Code, Diagnostic};
use crate::potentials::methods::Meta;
use crate::syntax::Span;
use crate::units::Dimension;

/// "`a`, `b` and `c`".
fn listed(keys: &[&str]) -> String {
    let quoted: Vec<String> = keys.iter().map(|k| format!("`{k}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

/// A key of another form of `pair NAME` than the one read (`this`): either
/// `this` is selected by a key and `key` belongs to the default form, or
/// `key` belongs to a form that another key (absent) selects. `required`
/// lists the keys `this` form needs, for the hint.
pub(in crate::model) fn method_form_conflict(
    span: Span,
    key: &str,
    name: &str,
    this: &Meta,
    other: &Meta,
    required: &[&str],
) -> Diagnostic {
    match (this.selected_by, other.selected_by) {
        (Some(sel), _) => Diagnostic::new(
            Code::PropertyConflict,
            span,
            format!(
                "`{key}` belongs to {} of `pair {name}`, not to {}, which `{sel}` selects",
                other.form, this.form
            ),
        )
        .label(other.form)
        .help(format!(
            "remove it, or remove `{sel}` to use {}",
            other.form
        )),
        (None, sel) => Diagnostic::new(
            Code::PropertyConflict,
            span,
            format!(
                "`{key}` belongs to {} of `pair {name}`, which `{}` selects",
                other.form,
                sel.unwrap_or("another key")
            ),
        )
        .label(format!("not used by {}", this.form))
        .help(format!(
            "remove it, or write `{}` instead of {}",
            sel.unwrap_or("another key"),
            listed(required)
        )),
    }
}

/// A 2-D particle method without its slab `key` (`thickness`); `what` is
/// the block (`pair sph`), `example` a value for the hint.
pub(in crate::model) fn slab_missing(
    span: Span,
    what: &str,
    key: &str,
    example: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        span,
        format!("a 2-D SPH fluid is a slab: this `{what}` needs `{key}`"),
    )
    .label(format!("no `{key}`"))
    .help(format!(
        "add `{key} {example}`; a particle's mass is spread over it (m = ρ0 · dx² · {key})"
    ))
}

/// A slab `key` in a 3-D scene.
pub(in crate::model) fn slab_in_3d(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("`{key}` is for 2-D scenes only"),
    )
    .label("a 3-D scene")
    .help(format!(
        "remove `{key}`: in 3-D a particle's mass fills its own volume"
    ))
}

/// A parameter `key` that lies in (0, 1] is given `x` > 1.
pub(in crate::model) fn above_one(span: Span, key: &str, x: f64) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("`{key}` must be at most 1, found {x}"),
    )
    .label("more than 1")
    .help(format!("write `{key}` in (0, 1]"))
}

/// `what` reads property `name`, which type `tname` lacks; `via` when the
/// type comes by a transition. `example` is the hint's tail.
pub(in crate::model) fn lacks_property(
    span: Span,
    what: &str,
    name: &str,
    tname: &str,
    via_transition: bool,
    example: &str,
) -> Diagnostic {
    let (reached, label) = if via_transition {
        (
            " (reached by a transition)",
            "some particles would lack the property",
        )
    } else {
        ("", "some particles lack the property")
    };
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{what}` reads `{name}`, which type `{tname}`{reached} does not carry"),
    )
    .label(label)
    .help(format!("declare `{name} = …` in type `{tname}`{example}"))
}

/// `what` reads property `name` as `want`, but the particles carry it as
/// `have`.
pub(in crate::model) fn property_dimension(
    span: Span,
    what: &str,
    name: &str,
    want: Dimension,
    have: Dimension,
    example: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::UnitMismatch,
        span,
        format!("`{what}` reads `{name}` as {want}, but the particles carry it as {have}"),
    )
    .label("wrong dimension")
    .help(format!("declare `{name}`{example}"))
}

/// A contact method acts on particles of type `tname`, which has no radius.
pub(in crate::model) fn no_radius(span: Span, tname: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("a DEM contact needs a radius, but type `{tname}` has none"),
    )
    .label("particles without radius")
    .help(format!(
        "give type `{tname}` a `radius`, e.g. `radius 0.5 mm`"
    ))
}

/// A `fix hold` without a `NAME = value`.
pub(in crate::model) fn hold_nothing(span: Span) -> Diagnostic {
    Diagnostic::new(Code::PropertyMissing, span, "this `fix hold` holds nothing")
        .label("no `NAME = value`")
        .help("write the property and its value: `temperature = 250 K`")
}

/// A `fix hold` with a second property.
pub(in crate::model) fn hold_second(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        "a `fix hold` holds one property",
    )
    .label("a second property")
    .help("write one `fix hold` per property")
}
