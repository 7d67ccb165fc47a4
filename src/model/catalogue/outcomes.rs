//! Outcomes: the regions of a sensor's channels that name what happened in a run.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;

// ---------------------------------------------------------------------
// The outcome block and its sensor.
// ---------------------------------------------------------------------

/// An outcome reading a `sensor` of `channels` values per frame that are
/// neither one point nor one value.
pub(in crate::model) fn outcome_shape(span: Span, sensor: &str, channels: usize) -> Diagnostic {
    Diagnostic::new(
        Code::ShapeMismatch,
        span,
        format!("sensor `{sensor}` records {channels} values per frame; an outcome reads one point or one value"),
    )
    .label("this outcome")
    .help("read a sensor with `reduce mean` (and `component all` for a point), or of one particle")
}

/// A population of the experiment (`name`) that no region is named after;
/// `head` is the opening of the outcome's body.
pub(in crate::model) fn population_without_region(head: Span, name: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        head,
        format!("population `{name}` has no region"),
    )
    .label("where do its runs belong?")
    .help(format!("add `region {name} {{ … }}`"))
}

// ---------------------------------------------------------------------
// Regions.
// ---------------------------------------------------------------------

/// A `region` block with no name.
pub(in crate::model) fn unnamed_region(span: Span) -> Diagnostic {
    Diagnostic::new(Code::PropertyMissing, span, "a region needs a name")
        .label("unnamed")
        .help("name it after the population that belongs there: `region soft { … }`")
}

/// A region named `name`, which is not a population of the experiment;
/// `help` is a did-you-mean or what a region is named after.
pub(in crate::model) fn not_a_population(span: Span, name: &str, help: String) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("`{name}` is not a population of this experiment"),
    )
    .label("no such population")
    .help(help)
}

/// A region bounding a channel `key` that the `sensor`, of channels
/// `axes`, does not record.
pub(in crate::model) fn no_such_channel(
    span: Span,
    sensor: &str,
    key: &str,
    axes: &[&str],
) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("sensor `{sensor}` has no channel `{key}`"),
    )
    .label("not a channel of the sensor")
    .help(format!("its channels are {}", axes.join(", ")))
}

/// A region (`name`) that bounds no channel; `axis` is one it could bound.
pub(in crate::model) fn region_bounds_nothing(span: Span, name: &str, axis: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        span,
        format!("region `{name}` bounds nothing"),
    )
    .label("no bounds")
    .help(format!("bound a channel: `{axis} lo .. hi`"))
}

/// Regions `a` (at `other`) and `b` that share a point.
pub(in crate::model) fn regions_overlap(span: Span, a: &str, b: &str, other: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("regions `{a}` and `{b}` overlap"),
    )
    .label("overlaps the other region")
    .help("bounds are half-open, `lo .. hi` holds lo ≤ v < hi: let one region end where the other begins")
    .note(other, "the other region")
}

/// A region's channel `key` given something other than one range.
pub(in crate::model) fn region_not_a_range(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        format!("`{key}` takes one range"),
    )
    .label("expected `lo .. hi`")
    .help(format!("write `{key} 0 um .. 25 um`"))
}

/// A region's channel `key` bounded by a range whose upper bound is not
/// above its lower.
pub(in crate::model) fn empty_region_range(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("the {key} range of this region is empty"),
    )
    .label("upper bound not above lower")
    .help("write the lower bound first")
}
