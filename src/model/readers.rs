//! Typed values of a block's properties: a scalar of a dimension, a
//! positive one, a vector, a whole number in a range, a keyword, a flag, a
//! string; each reports what is wrong with the value where it is written.

use crate::diagnostics::{did_you_mean, Code, Diagnostic};
use crate::syntax::ast::{Arg, Expr, ExprKind, Property};
use crate::units::Dimension;

use super::build::{Builder, Scope};

impl<'a> Builder<'a> {
    /// The single argument of a property.
    pub(super) fn one_arg<'p>(&mut self, p: &'p Property) -> Option<&'p Expr> {
        match p.args.as_slice() {
            [Arg::Expr(e)] => Some(e),
            [Arg::Range(_, _, s)] => {
                self.error(
                    Diagnostic::new(
                        Code::ValueKind,
                        *s,
                        format!("`{}` takes a value, not a range", p.key.name),
                    )
                    .label("a range"),
                );
                None
            }
            args => {
                self.error(
                    Diagnostic::new(
                        Code::PropertyArity,
                        p.span,
                        format!("`{}` takes one value, found {}", p.key.name, args.len()),
                    )
                    .label("wrong number of values")
                    .help("give one value; separate properties with a newline or `;`"),
                );
                None
            }
        }
    }

    /// A scalar property of a dimension.
    pub(super) fn prop_scalar(
        &mut self,
        p: &Property,
        dim: Dimension,
        scope: &Scope,
    ) -> Option<f64> {
        let e = self.one_arg(p)?;
        self.eval_scalar(e, dim, scope)
    }

    /// A scalar property that must be > 0 (`strict`) or ≥ 0.
    pub(super) fn prop_positive(
        &mut self,
        p: &Property,
        dim: Dimension,
        strict: bool,
        scope: &Scope,
    ) -> Option<f64> {
        let x = self.prop_scalar(p, dim, scope)?;
        let bad = if strict { x <= 0.0 } else { x < 0.0 };
        if bad {
            let e = self.one_arg(p)?;
            self.error(
                Diagnostic::new(
                    Code::ValueRange,
                    e.span,
                    format!(
                        "`{}` must be {}, found {}",
                        p.key.name,
                        if strict { "positive" } else { "non-negative" },
                        show(x, dim)
                    ),
                )
                .label(if strict { "not positive" } else { "negative" })
                .help(format!(
                    "give `{}` a value {} 0",
                    p.key.name,
                    if strict { ">" } else { "≥" }
                )),
            );
            return None;
        }
        Some(x)
    }

    /// A vector property.
    pub(super) fn prop_vector(
        &mut self,
        p: &Property,
        dim: Dimension,
        scope: &Scope,
    ) -> Option<[f64; 3]> {
        let e = self.one_arg(p)?;
        self.eval_vector(e, dim, scope)
    }

    /// A whole-number property in `[min, max]`.
    pub(super) fn prop_count(
        &mut self,
        p: &Property,
        min: i64,
        max: i64,
        scope: &Scope,
    ) -> Option<i64> {
        let e = self.one_arg(p)?;
        let n = self.eval_integer(e, scope)?;
        if n < min || n > max {
            let msg = if n < min {
                format!("`{}` must be at least {min}, found {n}", p.key.name)
            } else {
                format!("`{}` must be at most {max}, found {n}", p.key.name)
            };
            // A large upper bound is a resource limit; a small one, the range
            // of meaningful values.
            let code = if n > max && max >= 1_000_000 {
                Code::Limit
            } else {
                Code::ValueRange
            };
            self.error(
                Diagnostic::new(code, e.span, msg)
                    .label("out of range")
                    .help(format!(
                        "give `{}` a whole number from {min} to {max}",
                        p.key.name
                    )),
            );
            return None;
        }
        Some(n)
    }

    /// A keyword property: a bare word out of `choices`.
    pub(super) fn prop_keyword(
        &mut self,
        p: &Property,
        choices: &[&'static str],
    ) -> Option<&'static str> {
        let e = self.one_arg(p)?;
        self.keyword(e, &p.key.name, choices)
    }

    /// A bare word out of `choices`.
    pub(super) fn keyword(
        &mut self,
        e: &Expr,
        what: &str,
        choices: &[&'static str],
    ) -> Option<&'static str> {
        let word = match &e.kind {
            ExprKind::Path(path) => path.as_name().map(|n| n.name.as_str()),
            _ => None,
        };
        let options = choices
            .iter()
            .map(|c| format!("`{c}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let noun = noun(what);
        match word {
            Some(w) => match choices.iter().find(|c| **c == w) {
                Some(c) => Some(c),
                None => {
                    let help = did_you_mean(w, choices.iter().copied(), || {
                        format!("the {noun} is one of {options}")
                    });
                    self.error(
                        Diagnostic::new(Code::NameUnknown, e.span, format!("unknown {noun} `{w}`"))
                            .label(format!("not {} {noun}", article(noun)))
                            .help(help),
                    );
                    None
                }
            },
            None => {
                self.error(
                    Diagnostic::new(
                        Code::ValueKind,
                        e.span,
                        format!("`{what}` takes a word: one of {options}"),
                    )
                    .label("not a word")
                    .help(format!("write one of {options}")),
                );
                None
            }
        }
    }

    /// A flag: no argument (true) or a boolean.
    pub(super) fn prop_flag(&mut self, p: &Property, scope: &Scope) -> Option<bool> {
        if p.args.is_empty() {
            return Some(true);
        }
        let e = self.one_arg(p)?;
        match self.eval(e, scope)? {
            super::value::Value::Bool(b) => Some(b),
            other => {
                self.error(
                    Diagnostic::new(
                        Code::ValueKind,
                        e.span,
                        format!(
                            "`{}` takes `true` or `false`, found {}",
                            p.key.name,
                            other.describe()
                        ),
                    )
                    .label("not a boolean"),
                );
                None
            }
        }
    }

    /// A string property.
    pub(super) fn prop_string(&mut self, p: &Property, scope: &Scope) -> Option<String> {
        let e = self.one_arg(p)?;
        match self.eval(e, scope)? {
            super::value::Value::Str(s) => Some(s),
            other => {
                self.error(
                    Diagnostic::new(
                        Code::ValueKind,
                        e.span,
                        format!(
                            "`{}` takes a string, found {}",
                            p.key.name,
                            other.describe()
                        ),
                    )
                    .label("not a string")
                    .help("write it in double quotes"),
                );
                None
            }
        }
    }

    /// Report two properties that exclude each other.
    pub(super) fn conflict(&mut self, a: &Property, b: &Property) {
        self.error(
            Diagnostic::new(
                Code::PropertyConflict,
                b.key.span,
                format!("`{}` and `{}` cannot both be given", a.key.name, b.key.name),
            )
            .label("conflicts")
            .help(format!("keep `{}` or `{}`", a.key.name, b.key.name))
            .note(a.key.span, "the other one"),
        );
    }
}

/// The noun for the value of a keyword property, for messages.
fn noun(key: &str) -> &str {
    match key {
        "normalize" => "normalisation",
        "reduce" => "reduction",
        "component" => "sensor component",
        "exclude" => "exclusion",
        k => k,
    }
}

/// `a` or `an`.
fn article(noun: &str) -> &'static str {
    if noun.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// A value with its unit, for messages.
pub(super) fn show(x: f64, dim: Dimension) -> String {
    crate::units::format_quantity(x, dim)
}
