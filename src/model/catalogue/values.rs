//! Values: out of range, and the units, kinds and ranges of expressions.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;
use crate::units::Dimension;

// ---------------------------------------------------------------------
// Values out of range.
// ---------------------------------------------------------------------

/// A property `key` that must be > 0 (`strict`) or ≥ 0 is given `shown`.
pub(in crate::model) fn not_positive(
    span: Span,
    key: &str,
    strict: bool,
    shown: &str,
) -> Diagnostic {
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
pub(in crate::model) fn count_out_of_range(
    span: Span,
    key: &str,
    n: i64,
    min: i64,
    max: i64,
) -> Diagnostic {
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
// Expressions: units, kinds and ranges of evaluated values.
// ---------------------------------------------------------------------

/// A value of dimension `found` where `expected` is needed; `why`, if not
/// empty, replaces the help (which otherwise shows a value in a unit of
/// `expected`).
pub(in crate::model) fn wrong_dimension(
    span: Span,
    expected: Dimension,
    found: Dimension,
    why: &str,
) -> Diagnostic {
    let molar = expected.per(Dimension::AMOUNT) == Some(found);
    let help = if !why.is_empty() {
        why.to_string()
    } else if molar {
        // `0.2 kcal/mol` where an energy is read: per mole, not per particle.
        let example = if expected == Dimension::ENERGY {
            let e = 0.2e3 * crate::units::CALORIE / crate::units::AVOGADRO;
            format!(
                " (`0.2 kcal/mol / N_A` is {})",
                crate::units::format_quantity(e, Dimension::ENERGY)
            )
        } else {
            String::new()
        };
        format!(
            "this is per mole of particles: divide by Avogadro's constant for one particle, `… / N_A`{example}"
        )
    } else {
        format!(
            "write the value in a unit of {expected}, e.g. `{}`",
            unit_example(expected)
        )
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
pub(in crate::model) fn bad_unit(span: Span, msg: String) -> Diagnostic {
    Diagnostic::new(Code::UnitPower, span, msg).label("bad unit")
}

/// A number written in an offset scale (`degC`, `°C`): not a factor, so
/// refused. `value` is the number before it; `alone` whether the scale is
/// the whole unit (then the help gives the value in kelvin).
pub(in crate::model) fn offset_unit(
    span: Span,
    scale: &str,
    value: f64,
    alone: bool,
) -> Diagnostic {
    let help = if alone {
        format!(
            "write kelvin: {value} {scale} is {} K as a temperature, and a difference of {value} {scale} is {value} K",
            crate::units::format_quantity(value + crate::units::CELSIUS_ZERO, Dimension::NONE)
        )
    } else {
        format!("write kelvin: a difference of 1 {scale} is 1 K (`J/K`, not `J/{scale}`)")
    };
    Diagnostic::new(
        Code::UnitMismatch,
        span,
        format!("`{scale}` is an offset scale, not a unit"),
    )
    .label("temperatures are written in K")
    .help(help)
}

/// A power with an exponent that is not a plain number; `msg` is the
/// arithmetic's.
pub(in crate::model) fn exponent_not_plain(span: Span, msg: String) -> Diagnostic {
    Diagnostic::new(Code::UnitPower, span, msg)
        .label("here")
        .help("write the exponent as a plain number, e.g. `x^2`")
}

/// A fractional power of a quantity with a dimension; `msg` is the
/// arithmetic's.
pub(in crate::model) fn fractional_power(span: Span, msg: String) -> Diagnostic {
    Diagnostic::new(Code::UnitPower, span, msg)
        .label("here")
        .help("only dimensionless numbers take fractional powers; use `sqrt` for a square root")
}

/// `sqrt` of a quantity of dimension `dim` with an odd base-unit exponent.
pub(in crate::model) fn odd_root(span: Span, dim: Dimension) -> Diagnostic {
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
pub(in crate::model) fn operand_kinds(span: Span, msg: String) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, msg).label("here")
}

/// A value that evaluates to an infinity or a NaN.
pub(in crate::model) fn non_finite(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueNonFinite, span, "this value is not finite")
        .label("infinite or not a number")
        .help("check for a division by zero or an overflow")
}

/// A group path (`a.b`) where a value is expected.
pub(in crate::model) fn path_not_value(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "a group path cannot stand where a value is expected",
    )
    .label("a group, not a value")
    .help("use a parameter or a number here")
}

/// A vector component that is not a number (`found` describes it).
pub(in crate::model) fn component_not_number(span: Span, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("a vector component must be a number, not {found}"),
    )
    .label("not a number")
}

/// A vector literal of `n` > 3 components.
pub(in crate::model) fn too_many_components(span: Span, n: usize) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("a vector has 2 or 3 components, not {n}"),
    )
    .label("too many components")
}

/// A number expected, something else `found`.
pub(in crate::model) fn not_a_number(span: Span, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("expected a number, found {found}"),
    )
    .label("not a number")
}

/// A vector expected in a `dim`-D scene, something else `found`.
pub(in crate::model) fn not_a_vector(span: Span, found: &str, dim: usize) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("expected a vector, found {found}"),
    )
    .label("not a vector")
    .help(vector_form(dim))
}

/// A vector of `n` components in a `dim`-D scene.
pub(in crate::model) fn wrong_vector_size(span: Span, dim: usize, n: usize) -> Diagnostic {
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
pub(in crate::model) fn not_whole(span: Span, x: f64) -> Diagnostic {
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
pub(in crate::model) fn random_misplaced(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::RandomMisplaced,
        span,
        "a distribution can only define a parameter",
    )
    .label("random value outside `param`")
    .help("write `param x = …` at the top level and use `x` here; each run samples it once")
}

/// A function `f` called with a named argument.
pub(in crate::model) fn named_argument(span: Span, f: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{f}` takes no named arguments"),
    )
    .label("named argument")
    .help("pass the arguments in order")
}

/// A selector function `f` (`type`, `nearest`) where a value is expected.
pub(in crate::model) fn selector_as_value(span: Span, f: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{f}(…)` selects particles; it has no numeric value"),
    )
    .label("a selection, not a value")
    .help("use it where particles are chosen: `on`, `along`, `between`, `of`")
}

/// A function `f` of `n` arguments called with `found`.
pub(in crate::model) fn function_arity(span: Span, f: &str, n: usize, found: usize) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyArity,
        span,
        format!("`{f}` takes {n} argument(s), found {found}"),
    )
    .label("wrong number of arguments")
}

/// `norm` of something that is not a vector.
pub(in crate::model) fn norm_not_vector(span: Span, found: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`norm` takes a vector, not {found}"),
    )
}

/// `sqrt` of a negative number.
pub(in crate::model) fn sqrt_negative(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueRange, span, "`sqrt` of a negative number").label("negative")
}

/// `uniform(a, b)` with b < a.
pub(in crate::model) fn empty_interval(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueRange, span, "`uniform(a, b)` needs a ≤ b")
        .label("empty interval")
        .help("swap the bounds")
}

/// `normal(mean, sd)` with sd < 0.
pub(in crate::model) fn negative_deviation(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        "a standard deviation cannot be negative",
    )
    .label("negative")
}
