//! Names: unknown, duplicate, reserved; the scene as a whole.

use super::super::groups::{Key, PathDisplay};
use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::ast::Ident;
use crate::syntax::Span;

// ---------------------------------------------------------------------
// Names.
// ---------------------------------------------------------------------

/// A name that nothing declares: "unknown {noun} `{name}`", with `label`
/// under it ("not defined", "no such type" …) and `help` (usually a
/// did-you-mean or the list of names).
pub(in crate::model) fn unknown_name(
    span: Span,
    noun: &str,
    name: &str,
    label: impl Into<String>,
    help: String,
) -> Diagnostic {
    Diagnostic::new(Code::NameUnknown, span, format!("unknown {noun} `{name}`"))
        .label(label)
        .help(help)
}

/// An unknown particle type `name` (in `type(…)` or a `type` property).
pub(in crate::model) fn unknown_type(span: Span, name: &str, help: String) -> Diagnostic {
    unknown_name(span, "particle type", name, "no such type", help)
}

/// A sensor `name` that no sensor declares.
pub(in crate::model) fn unknown_sensor(span: Span, name: &str, help: String) -> Diagnostic {
    unknown_name(span, "sensor", name, "no such sensor", help)
}

/// A network `name` that no network declares.
pub(in crate::model) fn unknown_network(span: Span, name: &str, help: String) -> Diagnostic {
    unknown_name(span, "network", name, "no such network", help)
}

/// A group path that no group matches; `shown` is the path as written.
pub(in crate::model) fn no_group_matches(span: Span, shown: &str, help: String) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("no group matches `{shown}`"),
    )
    .label("unknown group")
    .help(help)
}

/// A run for a population `pop` that no experiment declares.
pub(in crate::model) fn unknown_population(pop: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        Span::default(),
        format!("no experiment declares a population `{pop}`"),
    )
}

/// A `what` (component, parameter, type, network, experiment …) named like
/// one defined before at `prev`.
pub(in crate::model) fn duplicate_name(what: &str, name: &Ident, prev: Span) -> Diagnostic {
    Diagnostic::new(
        Code::NameDuplicate,
        name.span,
        format!("{what} `{}` is defined twice", name.name),
    )
    .label("defined again here")
    .help(format!(
        "rename one of them; names of a {what} must be unique"
    ))
    .note(prev, "first defined here")
}

/// A group or an instance (`name`) at a `path` that already holds one.
pub(in crate::model) fn duplicate_group(name: &Ident, path: &[Key]) -> Diagnostic {
    group_defined_twice(name, path).help("give each group, generator and instance its own name")
}

/// A generator (`name`) at a `path` that already holds a group.
pub(in crate::model) fn duplicate_generator(name: &Ident, path: &[Key]) -> Diagnostic {
    group_defined_twice(name, path).help(
        "give each generator its own name; inside a `for`, make it part of a component placed `as name[i]`",
    )
}

fn group_defined_twice(name: &Ident, path: &[Key]) -> Diagnostic {
    Diagnostic::new(
        Code::NameDuplicate,
        name.span,
        format!("group `{}` is defined twice", PathDisplay(path)),
    )
    .label("defined again here")
}

/// A selection (`group name = …`) at a `path` that already holds a group.
pub(in crate::model) fn duplicate_selection(name: &Ident, path: &[Key]) -> Diagnostic {
    group_defined_twice(name, path).help("give the selection another name")
}

/// A `what` (population, sensor, transition) named `name` like one before
/// it: "{what} `{name}` is defined twice".
pub(in crate::model) fn defined_twice(span: Span, what: &str, name: &str) -> Diagnostic {
    defined_again(span, what, name).help(format!("give each {what} its own name"))
}

/// A layer of a network named (or, unnamed, numbered) like one before it.
pub(in crate::model) fn duplicate_layer(span: Span, name: &str) -> Diagnostic {
    defined_again(span, "layer", name)
}

/// A named interaction whose full `name` another interaction has.
pub(in crate::model) fn duplicate_interaction(span: Span, name: &str) -> Diagnostic {
    defined_again(span, "interaction", name).help("give each named interaction its own name")
}

/// A second region of an outcome named after the same population; `first`
/// is the first one's name.
pub(in crate::model) fn duplicate_region(span: Span, name: &str, first: Span) -> Diagnostic {
    defined_again(span, "region", name)
        .help("give each population one region")
        .note(first, "first defined here")
}

fn defined_again(span: Span, what: &str, name: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameDuplicate,
        span,
        format!("{what} `{name}` is defined twice"),
    )
    .label("defined again here")
}

/// A second `scene` block (`name`); `first` is the first one's name.
pub(in crate::model) fn second_scene(name: &Ident, first: Span) -> Diagnostic {
    Diagnostic::new(
        Code::NameDuplicate,
        name.span,
        format!(
            "a scene has one `scene` block, but `{}` is a second one",
            name.name
        ),
    )
    .label("second scene block")
    .help("keep one `scene` block; an imported file should not have its own")
    .note(first, "the first one")
}

/// A `let` name bound twice in one block.
pub(in crate::model) fn duplicate_binding(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::NameDuplicate,
        name.span,
        format!("`{}` is bound twice in this block", name.name),
    )
    .label("bound again here")
    .help("give the second binding another name")
}

/// A group named `all`, which always selects every particle.
pub(in crate::model) fn reserved_all(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::NameReserved,
        span,
        "`all` is reserved: it selects every particle",
    )
    .label("reserved name")
    .help("give the group another name")
}

/// A parameter named like a built-in constant (`pi`, `k_B` …).
pub(in crate::model) fn reserved_constant(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::NameReserved,
        name.span,
        format!("`{}` is a built-in constant", name.name),
    )
    .label("reserved name")
    .help("give the parameter another name")
}

// ---------------------------------------------------------------------
// The scene as a whole.
// ---------------------------------------------------------------------

/// The files read hold no `scene` block.
pub(in crate::model) fn missing_scene() -> Diagnostic {
    Diagnostic::new(
        Code::SceneMissing,
        Span::default(),
        "no `scene` block in this scene",
    )
    .label("the scene starts here")
    .help("add `scene NAME { dimension 2; timestep 1 us; steps 1000 }`")
}
