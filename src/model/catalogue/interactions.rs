//! Interactions: the particles they join (`along`, `between`, `closed`) and the checks of bonds, pairs and dihedrals.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;

// ---------------------------------------------------------------------
// The particles an interaction joins.
// ---------------------------------------------------------------------

/// A range (`a .. b`) where particles are listed; `what` is what is
/// expected ("particles" in `along`, "a particle" in `between`).
pub(in crate::model) fn range_not_particles(span: Span, what: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("expected {what}, found a range"),
    )
    .label("a range")
}

/// A property `key` that lists groups (`along`, `of`) given none.
pub(in crate::model) fn nothing_listed(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        format!("`{key}` needs at least one group"),
    )
    .label("nothing listed")
}

/// `between` of an interaction on `n` particles lists `found`.
pub(in crate::model) fn between_arity(span: Span, n: usize, found: usize) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        format!("`between` takes {n} particles here, found {found}"),
    )
    .label("wrong number of particles")
    .help(format!("list {n} particles separated by commas"))
}

/// An `along` chain of `found` particles, fewer than the `n` one
/// interaction joins.
pub(in crate::model) fn along_too_short(span: Span, n: usize, found: usize) -> Diagnostic {
    Diagnostic::new(
        Code::GroupEmpty,
        span,
        format!("`along` needs at least {n} particles, found {found}"),
    )
    .label("too short")
    .help("list more particles, e.g. `along root, stem`")
}

/// `closed` (at `span`) in a `what` whose particles are listed by
/// `between` (at `between`), which has no chain to close.
pub(in crate::model) fn closed_without_along(span: Span, what: &str, between: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("`closed` wraps a chain given by `along`; this {what} is given by `between`"),
    )
    .label("nothing to close")
    .help("remove `closed`, or list the chain with `along`")
    .note(between, "the particles are listed here")
}

/// A bonded interaction (`what`) with neither `along` nor `between`.
pub(in crate::model) fn joins_nothing(head: Span, what: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        head,
        format!("this {what} needs `along` or `between`"),
    )
    .label("joins nothing")
    .help("add `along GROUP` or `between a, b`")
}

// ---------------------------------------------------------------------
// Bonds, pairs and dihedrals.
// ---------------------------------------------------------------------

/// A bond between particles `a` and `b` at rest at length zero: the two
/// coincide, or are the same particle.
pub(in crate::model) fn zero_length_bond(span: Span, a: u32, b: u32) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("bond between particles {a} and {b} has zero length"),
    )
    .label("coincident particles")
    .help("two particles of a bond stand at the same place; check the geometry")
}

/// A pair kernel's `between` that is not one or two groups.
pub(in crate::model) fn pair_between_arity(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        "`between` takes one or two groups for a pair kernel",
    )
    .label("expected `A, B`")
    .help("write `between all, all` or `between type(cell), type(wall)`")
}

/// An `exclude types` entry that is not a pair of type names `(a, b)`, or
/// a pair of types with no `types` before it.
pub(in crate::model) fn exclude_type_pair(span: Span, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("expected a pair of type names `(a, b)` after `types`, found {found}"),
    )
    .label("not a pair of types")
    .help("write `exclude types (wall, root), (wall, gate)`: each pair of types in parentheses, after the word `types`")
}

/// A dihedral in a scene of `dim` (< 3) dimensions, where it has no
/// torsion.
pub(in crate::model) fn dihedral_not_3d(span: Span, dim: usize) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("a dihedral needs a 3-D scene; this one is {dim}-D"),
    )
    .label("torsion in a plane")
    .help(
        "in a plane every torsion is 0 or 180 deg; use `dimension 3`, \
         or an `angle` to stiffen a planar chain",
    )
}
