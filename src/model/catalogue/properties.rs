//! Properties: missing, duplicate, unknown, in conflict, of the wrong
//! arity, form or kind.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::ast::Ident;
use crate::syntax::Span;

// ---------------------------------------------------------------------
// Properties: missing, duplicate, unknown, in conflict, of the wrong arity.
// ---------------------------------------------------------------------

/// A block (`what`, e.g. "pair soft") lacks the required property `key`;
/// `head` is the opening of its body, `example` a value to suggest.
pub(in crate::model) fn missing_property(
    head: Span,
    what: &str,
    key: &str,
    example: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        head,
        format!("this {what} needs `{key}`"),
    )
    .label(format!("no `{key}`"))
    .help(format!("add `{key} {example}`"))
}

/// The property `key` is given a second time (at `span`) in one block;
/// `first` is where it was first given.
pub(in crate::model) fn duplicate_property(
    span: Span,
    key: &str,
    what: &str,
    first: Span,
) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyDuplicate,
        span,
        format!("`{key}` is given twice in this {what}"),
    )
    .label("given again here")
    .help("keep one of them")
    .note(first, "first given here")
}

/// A block does not accept the property `key`; `help` lists what it takes
/// or suggests the nearest key.
pub(in crate::model) fn unknown_property(
    span: Span,
    key: &str,
    what: &str,
    help: String,
) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyUnknown,
        span,
        format!("unknown property `{key}` in this {what}"),
    )
    .label("unknown")
    .help(help)
}

/// A `name = value` entry in a block that takes none; `keys` lists what it
/// takes.
pub(in crate::model) fn assignment_not_accepted(span: Span, what: &str, keys: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyUnknown,
        span,
        format!("a {what} takes no `name = value` entries"),
    )
    .label("not accepted here")
    .help(format!("the {what} takes {keys}"))
}

/// A key the block accepts was left unread by a reader that found no
/// error: with the block's other entries it means nothing.
pub(in crate::model) fn no_effect(span: Span, key: &str, what: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("`{key}` has no effect in this {what}"),
    )
    .label("not read")
    .help(format!(
        "remove `{key}`: with the other entries of this {what} it does not apply"
    ))
}

/// Two properties that exclude each other are both given; the second, `b`,
/// is pointed at.
pub(in crate::model) fn conflict(a: &Ident, b: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        b.span,
        format!("`{}` and `{}` cannot both be given", a.name, b.name),
    )
    .label("conflicts")
    .help(format!("keep `{}` or `{}`", a.name, b.name))
    .note(a.span, "the other one")
}

/// A property `key` that takes one value is given `found` values.
pub(in crate::model) fn not_one_value(span: Span, key: &str, found: usize) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        format!("`{key}` takes one value, found {found}"),
    )
    .label("wrong number of values")
    .help("give one value; separate properties with a newline or `;`")
}

/// A key written in the wrong form: as values where it opens a block
/// (`layer 5`, `is_block`), or as a block where it takes values
/// (`flow { … }`).
pub(in crate::model) fn wrong_form(
    key: &str,
    span: Span,
    what: &str,
    is_block: bool,
) -> Diagnostic {
    if is_block {
        Diagnostic::new(
            Code::ValueKind,
            span,
            format!("`{key}` opens a block in this {what}, but is given values here"),
        )
        .label("not a block")
        .help(match key {
            "layer" | "population" | "region" => {
                format!("write `{key} NAME {{ … }}` with its entries inside the braces")
            }
            _ => format!("write `{key} {{ … }}` with its entries inside the braces"),
        })
    } else {
        Diagnostic::new(
            Code::ValueKind,
            span,
            format!("`{key}` takes values in this {what}, not a block"),
        )
        .label("a block")
        .help(format!("write `{key} VALUE` without braces"))
    }
}

// ---------------------------------------------------------------------
// Values of the wrong kind.
// ---------------------------------------------------------------------

/// A range (`a .. b`) where `key` takes `takes` ("a value", "vectors").
pub(in crate::model) fn range_given(span: Span, key: &str, takes: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{key}` takes {takes}, not a range"),
    )
    .label("a range")
}

/// A keyword property `what` is given something other than a bare word;
/// `options` lists the words it takes.
pub(in crate::model) fn not_a_word(span: Span, what: &str, options: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{what}` takes a word: one of {options}"),
    )
    .label("not a word")
    .help(format!("write one of {options}"))
}

/// A flag `key` is given a value that is not a boolean (`found` describes
/// it).
pub(in crate::model) fn not_boolean(span: Span, key: &str, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{key}` takes `true` or `false`, found {found}"),
    )
    .label("not a boolean")
}

/// A string property `key` is given a value that is not a string.
pub(in crate::model) fn not_string(span: Span, key: &str, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{key}` takes a string, found {found}"),
    )
    .label("not a string")
    .help("write it in double quotes")
}
