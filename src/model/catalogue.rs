//! The model's diagnostics, one function per kind.
//!
//! Every problem the model finds in a scene is built here: each function
//! takes the parts that vary (the span, the key, the names, the values
//! found) and returns the [`Diagnostic`] with its code, message, label and
//! help. Readers decide *that* something is wrong; this module decides how
//! it is said, so two readers that find the same kind of problem say it the
//! same way. The texts are what the bad-scene corpus (`tests/bad/*.report`)
//! asserts, byte for byte.
//!
//! # Adding a diagnostic
//!
//! 1. Look for a function here that already says it (an unknown name, a
//!    missing property, a value out of range …) and call it. Otherwise add
//!    one, in the section of its [`Code`], with a doc comment saying when it
//!    is raised; take the varying parts as arguments and keep the text in
//!    the function.
//! 2. If no existing [`Code`] fits, add a variant to `Code` in
//!    `src/diagnostics.rs` with its namespaced string in `Code::as_str`
//!    (existing codes never change: the corpus asserts them).
//! 3. Add a bad scene to `tests/bad/` that raises it, and write its
//!    expected report with `DMP_BLESS=1 cargo test --release --test corpus`;
//!    read the `.report` before committing it.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::ast::Ident;
use crate::syntax::Span;
use crate::units::Dimension;

use super::groups::{Key, PathDisplay};

// ---------------------------------------------------------------------
// Properties: missing, duplicate, unknown, in conflict, of the wrong arity.
// ---------------------------------------------------------------------

/// A block (`what`, e.g. "pair soft") lacks the required property `key`;
/// `head` is the opening of its body, `example` a value to suggest.
pub(super) fn missing_property(head: Span, what: &str, key: &str, example: &str) -> Diagnostic {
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
pub(super) fn duplicate_property(span: Span, key: &str, what: &str, first: Span) -> Diagnostic {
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
pub(super) fn unknown_property(span: Span, key: &str, what: &str, help: String) -> Diagnostic {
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
pub(super) fn assignment_not_accepted(span: Span, what: &str, keys: &str) -> Diagnostic {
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
pub(super) fn no_effect(span: Span, key: &str, what: &str) -> Diagnostic {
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
pub(super) fn conflict(a: &Ident, b: &Ident) -> Diagnostic {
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
pub(super) fn not_one_value(span: Span, key: &str, found: usize) -> Diagnostic {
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
pub(super) fn wrong_form(key: &str, span: Span, what: &str, is_block: bool) -> Diagnostic {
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
pub(super) fn range_given(span: Span, key: &str, takes: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{key}` takes {takes}, not a range"),
    )
    .label("a range")
}

/// A keyword property `what` is given something other than a bare word;
/// `options` lists the words it takes.
pub(super) fn not_a_word(span: Span, what: &str, options: &str) -> Diagnostic {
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
pub(super) fn not_boolean(span: Span, key: &str, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{key}` takes `true` or `false`, found {found}"),
    )
    .label("not a boolean")
}

/// A string property `key` is given a value that is not a string.
pub(super) fn not_string(span: Span, key: &str, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{key}` takes a string, found {found}"),
    )
    .label("not a string")
    .help("write it in double quotes")
}

// ---------------------------------------------------------------------
// Values out of range.
// ---------------------------------------------------------------------

/// A property `key` that must be > 0 (`strict`) or ≥ 0 is given `shown`.
pub(super) fn not_positive(span: Span, key: &str, strict: bool, shown: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!(
            "`{key}` must be {}, found {shown}",
            if strict { "positive" } else { "non-negative" },
        ),
    )
    .label(if strict { "not positive" } else { "negative" })
    .help(format!(
        "give `{key}` a value {} 0",
        if strict { ">" } else { "≥" }
    ))
}

/// A whole-number property `key` is given `n` outside `[min, max]`. A large
/// upper bound (a million or more) is a resource limit ([`Code::Limit`]);
/// a small one, the range of meaningful values.
pub(super) fn count_out_of_range(span: Span, key: &str, n: i64, min: i64, max: i64) -> Diagnostic {
    let msg = if n < min {
        format!("`{key}` must be at least {min}, found {n}")
    } else {
        format!("`{key}` must be at most {max}, found {n}")
    };
    let code = if n > max && max >= 1_000_000 {
        Code::Limit
    } else {
        Code::ValueRange
    };
    Diagnostic::new(code, span, msg)
        .label("out of range")
        .help(format!("give `{key}` a whole number from {min} to {max}"))
}

// ---------------------------------------------------------------------
// Names.
// ---------------------------------------------------------------------

/// A name that nothing declares: "unknown {noun} `{name}`", with `label`
/// under it ("not defined", "no such type" …) and `help` (usually a
/// did-you-mean or the list of names).
pub(super) fn unknown_name(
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
pub(super) fn unknown_type(span: Span, name: &str, help: String) -> Diagnostic {
    unknown_name(span, "particle type", name, "no such type", help)
}

/// A group path that no group matches; `shown` is the path as written.
pub(super) fn no_group_matches(span: Span, shown: &str, help: String) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("no group matches `{shown}`"),
    )
    .label("unknown group")
    .help(help)
}

/// A run for a population `pop` that no experiment declares.
pub(super) fn unknown_population(pop: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        Span::default(),
        format!("no experiment declares a population `{pop}`"),
    )
}

/// A `what` (component, parameter, type, network, experiment …) named like
/// one defined before at `prev`.
pub(super) fn duplicate_name(what: &str, name: &Ident, prev: Span) -> Diagnostic {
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
pub(super) fn duplicate_group(name: &Ident, path: &[Key]) -> Diagnostic {
    group_defined_twice(name, path).help("give each group, generator and instance its own name")
}

/// A generator (`name`) at a `path` that already holds a group.
pub(super) fn duplicate_generator(name: &Ident, path: &[Key]) -> Diagnostic {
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

/// A second `scene` block (`name`); `first` is the first one's name.
pub(super) fn second_scene(name: &Ident, first: Span) -> Diagnostic {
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
pub(super) fn duplicate_binding(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::NameDuplicate,
        name.span,
        format!("`{}` is bound twice in this block", name.name),
    )
    .label("bound again here")
    .help("give the second binding another name")
}

/// A group named `all`, which always selects every particle.
pub(super) fn reserved_all(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::NameReserved,
        span,
        "`all` is reserved: it selects every particle",
    )
    .label("reserved name")
    .help("give the group another name")
}

/// A parameter named like a built-in constant (`pi`, `k_B` …).
pub(super) fn reserved_constant(name: &Ident) -> Diagnostic {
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
pub(super) fn missing_scene() -> Diagnostic {
    Diagnostic::new(
        Code::SceneMissing,
        Span::default(),
        "no `scene` block in this scene",
    )
    .label("the scene starts here")
    .help("add `scene NAME { dimension 2; timestep 1 us; steps 1000 }`")
}

// ---------------------------------------------------------------------
// Selections and groups.
// ---------------------------------------------------------------------

/// A selection that must hold particles is empty; `msg` says which
/// ("this fix acts on an empty group").
pub(super) fn empty_group(span: Span, msg: &str) -> Diagnostic {
    Diagnostic::new(Code::GroupEmpty, span, msg.to_string())
        .label("no particles")
        .help("check the group's name, or that its generator makes particles")
}

/// Where one particle is expected, a selection of `n`.
pub(super) fn not_one_particle(span: Span, n: usize) -> Diagnostic {
    Diagnostic::new(
        Code::SelectorNotOne,
        span,
        format!("expected one particle, but this selects {n}"),
    )
    .label(format!("{n} particles"))
    .help("pick one with an index (`stem[0]`, `stem[-1]`) or `nearest(group, point)`")
}

/// A particle index `i` into a group of `n`.
pub(super) fn index_out_of_range(span: Span, i: i64, n: i64) -> Diagnostic {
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
pub(super) fn selector_arity(span: Span, message: &str, help: Option<&str>) -> Diagnostic {
    let d = Diagnostic::new(Code::PropertyArity, span, message.to_string()).label("here");
    match help {
        Some(h) => d.help(h.to_string()),
        None => d,
    }
}

/// `type(…)` given something other than a type name.
pub(super) fn type_selector_not_a_name(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, "`type(…)` takes a type name").label("not a name")
}

/// An expression where particles are expected that selects none.
pub(super) fn not_a_selection(span: Span) -> Diagnostic {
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
pub(super) fn group_chain_too_deep(span: Span, path: &[Key]) -> Diagnostic {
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

// ---------------------------------------------------------------------
// Potentials.
// ---------------------------------------------------------------------

/// An angle parameter `key` of a potential outside [0, 180] deg.
pub(super) fn angle_out_of_range(span: Span, key: &str, radians: f64) -> Diagnostic {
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
pub(super) fn refused(span: Span, kind: &str, style: &str, why: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("this {kind} {style} cannot be built: {why}"),
    )
    .label("refused")
    .help("change its parameters as the message says")
}

// ---------------------------------------------------------------------
// Expressions: units, kinds and ranges of evaluated values.
// ---------------------------------------------------------------------

/// A value of dimension `found` where `expected` is needed; `why`, if not
/// empty, replaces the help (which otherwise shows a value in a unit of
/// `expected`).
pub(super) fn wrong_dimension(
    span: Span,
    expected: Dimension,
    found: Dimension,
    why: &str,
) -> Diagnostic {
    let help = if why.is_empty() {
        format!(
            "write the value in a unit of {expected}, e.g. `{}`",
            unit_example(expected)
        )
    } else {
        why.to_string()
    };
    Diagnostic::new(
        Code::UnitMismatch,
        span,
        format!("wrong dimension: expected {expected}, found {found}"),
    )
    .label(format!("this is {found}"))
    .help(help)
}

fn unit_example(d: Dimension) -> String {
    match d.unit().as_str() {
        "1" => "2".into(),
        u => format!("1 {u}"),
    }
}

/// A unit the unit table cannot read (the grammar admits only known
/// units, so this guards the two drifting apart); `msg` is the table's.
pub(super) fn bad_unit(span: Span, msg: String) -> Diagnostic {
    Diagnostic::new(Code::UnitPower, span, msg).label("bad unit")
}

/// A power with an exponent that is not a plain number; `msg` is the
/// arithmetic's.
pub(super) fn exponent_not_plain(span: Span, msg: String) -> Diagnostic {
    Diagnostic::new(Code::UnitPower, span, msg)
        .label("here")
        .help("write the exponent as a plain number, e.g. `x^2`")
}

/// A fractional power of a quantity with a dimension; `msg` is the
/// arithmetic's.
pub(super) fn fractional_power(span: Span, msg: String) -> Diagnostic {
    Diagnostic::new(Code::UnitPower, span, msg)
        .label("here")
        .help("only dimensionless numbers take fractional powers; use `sqrt` for a square root")
}

/// `sqrt` of a quantity of dimension `dim` with an odd base-unit exponent.
pub(super) fn odd_root(span: Span, dim: Dimension) -> Diagnostic {
    Diagnostic::new(
        Code::UnitPower,
        span,
        format!("the square root of {dim} has no dimension"),
    )
    .label("odd exponent")
    .help("every base-unit exponent must be even under `sqrt`")
}

/// An operation on values of kinds it does not take; `msg` is the
/// arithmetic's.
pub(super) fn operand_kinds(span: Span, msg: String) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, msg).label("here")
}

/// A value that evaluates to an infinity or a NaN.
pub(super) fn non_finite(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueNonFinite, span, "this value is not finite")
        .label("infinite or not a number")
        .help("check for a division by zero or an overflow")
}

/// A group path (`a.b`) where a value is expected.
pub(super) fn path_not_value(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "a group path cannot stand where a value is expected",
    )
    .label("a group, not a value")
    .help("use a parameter or a number here")
}

/// A vector component that is not a number (`found` describes it).
pub(super) fn component_not_number(span: Span, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("a vector component must be a number, not {found}"),
    )
    .label("not a number")
}

/// A vector literal of `n` > 3 components.
pub(super) fn too_many_components(span: Span, n: usize) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("a vector has 2 or 3 components, not {n}"),
    )
    .label("too many components")
}

/// A number expected, something else `found`.
pub(super) fn not_a_number(span: Span, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("expected a number, found {found}"),
    )
    .label("not a number")
}

/// A vector expected in a `dim`-D scene, something else `found`.
pub(super) fn not_a_vector(span: Span, found: &str, dim: usize) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("expected a vector, found {found}"),
    )
    .label("not a vector")
    .help(vector_form(dim))
}

/// A vector of `n` components in a `dim`-D scene.
pub(super) fn wrong_vector_size(span: Span, dim: usize, n: usize) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("expected a {dim}-vector in a {dim}-D scene, found a {n}-vector"),
    )
    .label("wrong number of components")
    .help(vector_form(dim))
}

fn vector_form(dim: usize) -> &'static str {
    if dim == 2 {
        "write `(x, y)`"
    } else {
        "write `(x, y, z)`"
    }
}

/// A whole number expected, `x` found.
pub(super) fn not_whole(span: Span, x: f64) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("expected a whole number, found {x}"),
    )
    .label("not a whole number")
    .help("use `round(…)`, `floor(…)` or `ceil(…)`")
}

/// A distribution (`uniform`, `normal`) anywhere but the definition of a
/// parameter.
pub(super) fn random_misplaced(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::RandomMisplaced,
        span,
        "a distribution can only define a parameter",
    )
    .label("random value outside `param`")
    .help("write `param x = …` at the top level and use `x` here; each run samples it once")
}

/// A function `f` called with a named argument.
pub(super) fn named_argument(span: Span, f: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{f}` takes no named arguments"),
    )
    .label("named argument")
    .help("pass the arguments in order")
}

/// A selector function `f` (`type`, `nearest`) where a value is expected.
pub(super) fn selector_as_value(span: Span, f: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{f}(…)` selects particles; it has no numeric value"),
    )
    .label("a selection, not a value")
    .help("use it where particles are chosen: `on`, `along`, `between`, `of`")
}

/// A function `f` of `n` arguments called with `found`.
pub(super) fn function_arity(span: Span, f: &str, n: usize, found: usize) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        format!("`{f}` takes {n} argument(s), found {found}"),
    )
    .label("wrong number of arguments")
}

/// `norm` of something that is not a vector.
pub(super) fn norm_not_vector(span: Span, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`norm` takes a vector, not {found}"),
    )
}

/// `sqrt` of a negative number.
pub(super) fn sqrt_negative(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueRange, span, "`sqrt` of a negative number").label("negative")
}

/// `uniform(a, b)` with b < a.
pub(super) fn empty_interval(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueRange, span, "`uniform(a, b)` needs a ≤ b")
        .label("empty interval")
        .help("swap the bounds")
}

/// `normal(mean, sd)` with sd < 0.
pub(super) fn negative_deviation(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        "a standard deviation cannot be negative",
    )
    .label("negative")
}

// ---------------------------------------------------------------------
// Parameters.
// ---------------------------------------------------------------------

/// A parameter whose definition uses itself, found at `at`; `def` is its
/// definition.
pub(super) fn param_cycle(at: &Ident, def: Span) -> Diagnostic {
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
pub(super) fn no_z_axis(span: Span, help: &str) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, "a 2-D scene has no z axis")
        .label("z in 2-D")
        .help(help.to_string())
}

/// A run of `n` steps, more than [`crate::limit::MAX_STEPS`]; `n` is shown
/// as the reader has it (`1e12` from a duration, a count from `steps`).
pub(super) fn too_many_steps(span: Span, n: &str, max: &str) -> Diagnostic {
    Diagnostic::new(
        Code::Limit,
        span,
        format!("the run would take {n} steps, more than {max}"),
    )
    .label("too many steps")
    .help("shorten the duration or lengthen the time step")
}

/// An axis of the scene (`key`) not given as `lo .. hi, boundary`.
pub(super) fn axis_form(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        format!("`{key}` takes a range and a boundary"),
    )
    .label("expected `lo .. hi, boundary`")
    .help(format!("write `{key} 0 um .. 100 um, periodic`"))
}

/// An axis of the scene (`key`) whose upper bound is not above its lower.
pub(super) fn empty_axis(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(Code::ValueRange, span, format!("the {key} range is empty"))
        .label("upper bound not above lower")
        .help("write the lower bound first")
}

/// A particle type with no `mass` (and not a neuron type).
pub(super) fn type_without_mass(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        name.span,
        format!("type `{}` needs a `mass`", name.name),
    )
    .label("no mass")
    .help("add `mass 1e-11 kg` to the type (or `neuron` for a neuron type)")
}

/// A per-particle property declared twice in one type.
pub(super) fn duplicate_type_property(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyDuplicate,
        name.span,
        format!("property `{}` is declared twice", name.name),
    )
    .label("declared again")
}

/// A `type` property given something other than a type name.
pub(super) fn not_a_type_name(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "`type` takes the name of a particle type",
    )
    .label("not a type name")
}

/// A generator sets a per-particle property (`name`) its type `ty` does
/// not carry.
pub(super) fn property_not_carried(name: &Ident, ty: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        name.span,
        format!("type `{ty}` carries no property `{}`", name.name),
    )
    .label("not carried")
    .help(format!(
        "declare it in the type: `type {ty} {{ {} = … }}`",
        name.name
    ))
}

// ---------------------------------------------------------------------
// Generators.
// ---------------------------------------------------------------------

/// A generator (`name`) whose shape holds no particle.
pub(super) fn generator_empty(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::GroupEmpty,
        name.span,
        format!("`{}` makes no particles", name.name),
    )
    .label("empty")
    .help("check its count, spacing or size")
}

/// Particles beyond [`crate::limit::MAX_PARTICLES`]: the scene would hold
/// more (`message` says what would), `help` says how to make fewer.
pub(super) fn too_many_particles(span: Span, message: String, help: &str) -> Diagnostic {
    Diagnostic::new(Code::Limit, span, message)
        .label("too many particles")
        .help(help.to_string())
}

/// A generator that lacks one of a set of properties, or a combination of
/// them: `message` says which, `label` asks the question, `help` shows
/// what to add.
pub(super) fn missing_one_of(head: Span, message: String, label: &str, help: &str) -> Diagnostic {
    Diagnostic::new(Code::PropertyMissing, head, message)
        .label(label.to_string())
        .help(help.to_string())
}

/// A zero vector where a direction or an axis is needed; `help`, if any,
/// shows one.
pub(super) fn zero_vector(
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
pub(super) fn polyline_too_short(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        "a polyline needs at least two points",
    )
    .label("one point")
    .help("list the vertices separated by commas")
}

/// A ring of `n` < 3 particles.
pub(super) fn ring_too_small(head: Span, n: impl std::fmt::Display) -> Diagnostic {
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
pub(super) fn wrong_dimensionality(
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
pub(super) fn component_recursion(span: Span, name: &str, chain: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ComponentRecursion,
        span,
        format!("component `{name}` places itself (through {chain})"),
    )
    .label("placed again here")
    .help("a component cannot contain itself; place the parts side by side")
}

/// A named argument (`n`) that the component `comp` does not declare.
pub(super) fn component_param_unknown(n: &Ident, comp: &Ident, help: String) -> Diagnostic {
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
pub(super) fn component_extra_argument(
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
pub(super) fn component_param_twice(span: Span, name: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ComponentParamUnknown,
        span,
        format!("parameter `{name}` is given twice"),
    )
    .label("given again here")
}

/// A placement of `comp` that gives no value to `param`, which has no
/// default.
pub(super) fn component_param_missing(span: Span, comp: &str, param: &Ident) -> Diagnostic {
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
pub(super) fn too_many_iterations(span: Span) -> Diagnostic {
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
pub(super) fn wildcard_instance(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, "an instance name cannot hold `*`")
        .label("wildcard")
        .help("name the instance, e.g. `as up[i]`")
}

// ---------------------------------------------------------------------
// Imports.
// ---------------------------------------------------------------------

/// An import that closes a cycle; `chain` lists the files ("a → b → a").
pub(super) fn import_cycle(span: Span, chain: &str) -> Diagnostic {
    Diagnostic::new(Code::ImportCycle, span, format!("circular import: {chain}"))
        .label("imports a file that is already being imported")
        .help("move what both files need into a third file that both import")
}

/// An imported `path` that cannot be read, for the reason `why`.
pub(super) fn import_missing(span: Span, path: &str, why: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ImportMissing,
        span,
        format!("cannot read `{path}`: {why}"),
    )
    .label("imported here")
    .help("an import's path is relative to the folder of the file that imports it")
}
