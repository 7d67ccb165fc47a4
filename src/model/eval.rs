//! Expression evaluation with dimensions.

use crate::diagnostics::{did_you_mean, Code, Diagnostic};
use crate::syntax::ast::{BinOp, CallArg, Expr, ExprKind, Ident};
use crate::syntax::Span;
use crate::units::{parse_unit, Dimension};

use super::build::{Builder, Scope, POISON};
use super::types::Distribution;
use super::value::{self, OpError, Value};

/// Functions that stand in numeric expressions, for suggestions.
const FUNCTIONS: &[&str] = &[
    "sqrt", "abs", "sin", "cos", "tan", "exp", "ln", "log10", "min", "max", "floor", "ceil",
    "round", "atan2", "norm", "uniform", "normal",
];

/// Constants visible everywhere, with their dimensions.
pub(super) const CONSTANTS: &[(&str, f64, Dimension)] = &[
    ("pi", std::f64::consts::PI, Dimension::NONE),
    ("k_B", 1.380_649e-23, Dimension::HEAT_CAPACITY),
];

impl<'a> Builder<'a> {
    /// Evaluate an expression; `None` after reporting why not.
    pub(super) fn eval(&mut self, e: &Expr, scope: &Scope) -> Option<Value> {
        let v = self.eval_inner(e, scope)?;
        if !v.is_finite() {
            self.error(
                Diagnostic::new(Code::ValueNonFinite, e.span, "this value is not finite")
                    .label("infinite or not a number")
                    .help("check for a division by zero or an overflow"),
            );
            return None;
        }
        Some(v)
    }

    fn eval_inner(&mut self, e: &Expr, scope: &Scope) -> Option<Value> {
        match &e.kind {
            ExprKind::Number { value, unit } => match unit {
                None => Some(Value::number(*value)),
                Some((u, span)) => match parse_unit(u) {
                    Ok(u) => Some(Value::Scalar(value * u.factor, u.dim)),
                    Err(msg) => {
                        // The grammar admits only known units; this guards the
                        // grammar and the unit table drifting apart.
                        self.error(Diagnostic::new(Code::UnitPower, *span, msg).label("bad unit"));
                        None
                    }
                },
            },
            ExprKind::Bool(b) => Some(Value::Bool(*b)),
            ExprKind::Str(s) => Some(Value::Str(s.clone())),
            ExprKind::Path(p) => match p.as_name() {
                Some(n) => self.lookup(n, scope),
                None => {
                    self.error(
                        Diagnostic::new(
                            Code::ValueKind,
                            p.span,
                            "a group path cannot stand where a value is expected",
                        )
                        .label("a group, not a value")
                        .help("use a parameter or a number here"),
                    );
                    None
                }
            },
            ExprKind::Vector(items) => {
                let mut vals = Vec::with_capacity(items.len());
                let mut dim = None;
                for it in items {
                    let v = self.eval(it, scope)?;
                    match v {
                        Value::Scalar(x, d) => {
                            match dim {
                                None => dim = Some(d),
                                Some(d0) if d0 != d => {
                                    self.error(mismatch(
                                        it.span,
                                        d0,
                                        d,
                                        "the components of a vector share a dimension",
                                    ));
                                    return None;
                                }
                                _ => {}
                            }
                            vals.push(x);
                        }
                        other => {
                            self.error(
                                Diagnostic::new(
                                    Code::ValueKind,
                                    it.span,
                                    format!(
                                        "a vector component must be a number, not {}",
                                        other.describe()
                                    ),
                                )
                                .label("not a number"),
                            );
                            return None;
                        }
                    }
                }
                if vals.len() > 3 {
                    self.error(
                        Diagnostic::new(
                            Code::ValueKind,
                            e.span,
                            format!("a vector has 2 or 3 components, not {}", vals.len()),
                        )
                        .label("too many components"),
                    );
                    return None;
                }
                Some(Value::Vector(vals, dim.unwrap_or_default()))
            }
            ExprKind::Neg(x) => {
                let v = self.eval(x, scope)?;
                self.op(value::neg(&v), e.span)
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let a = self.eval(lhs, scope)?;
                let b = self.eval(rhs, scope)?;
                let r = match op {
                    BinOp::Add => value::add(&a, &b, 1.0),
                    BinOp::Sub => value::add(&a, &b, -1.0),
                    BinOp::Mul => value::mul(&a, &b, false),
                    BinOp::Div => value::mul(&a, &b, true),
                    BinOp::Pow => value::pow(&a, &b),
                };
                let span = match r {
                    Err(OpError::Dimensions(..)) => rhs.span,
                    _ => e.span,
                };
                self.op(r, span)
            }
            ExprKind::PlusMinus { center, spread } => {
                let c = self.eval_any_scalar(center, scope)?;
                let relative =
                    matches!(&spread.kind, ExprKind::Number { unit: Some((u, _)), .. } if u == "%");
                let s = self.eval_any_scalar(spread, scope)?;
                let half = if relative {
                    (c.0 * s.0).abs()
                } else {
                    if s.1 != c.1 {
                        self.error(mismatch(
                            spread.span,
                            c.1,
                            s.1,
                            "the spread of `a +- b` has the dimension of `a`, or is a percentage",
                        ));
                        return None;
                    }
                    s.0.abs()
                };
                let d = Distribution::Uniform {
                    lo: c.0 - half,
                    hi: c.0 + half,
                };
                let x = self.draw(d, e.span, true)?;
                Some(Value::Scalar(x, c.1))
            }
            ExprKind::Call { name, args } => self.call(name, args, e, scope),
        }
    }

    fn op(&mut self, r: Result<Value, OpError>, span: Span) -> Option<Value> {
        match r {
            Ok(v) => Some(v),
            Err(OpError::Dimensions(a, b)) => {
                self.error(mismatch(
                    span,
                    a,
                    b,
                    "both sides of `+` and `-` must have the same dimension",
                ));
                None
            }
            Err(OpError::Kinds(msg)) => {
                self.error(Diagnostic::new(Code::ValueKind, span, msg).label("here"));
                None
            }
            Err(OpError::Exponent(msg)) => {
                self.error(
                    Diagnostic::new(Code::UnitPower, span, msg)
                        .label("here")
                        .help("write the exponent as a plain number, e.g. `x^2`"),
                );
                None
            }
            Err(OpError::Power(msg)) => {
                self.error(
                    Diagnostic::new(Code::UnitPower, span, msg)
                        .label("here")
                        .help("only dimensionless numbers take fractional powers; use `sqrt` for a square root"),
                );
                None
            }
        }
    }

    /// Draw from a distribution inside a parameter definition.
    fn draw(&mut self, d: Distribution, span: Span, whole: bool) -> Option<f64> {
        let Some(top) = self.params.stack.last_mut() else {
            self.error(
                Diagnostic::new(Code::RandomMisplaced, span, "a distribution can only define a parameter")
                    .label("random value outside `param`")
                    .help("write `param x = …` at the top level and use `x` here; each run samples it once"),
            );
            return None;
        };
        // The parameter *is* this distribution only when it is its whole
        // definition (`2 * uniform(…)` is random, but not uniform(…) itself).
        top.top = if whole && span == top.root {
            Some(d)
        } else {
            None
        };
        Some(top.sample(d))
    }

    fn lookup(&mut self, n: &Ident, scope: &Scope) -> Option<Value> {
        let mut frame = Some(scope);
        while let Some(f) = frame {
            if let Some(v) = f.vars.get(&n.name) {
                if matches!(v, Value::Str(s) if s == POISON) {
                    return None;
                }
                return Some(v.clone());
            }
            frame = f.parent.as_ref();
        }
        if self.params.contains(&n.name) {
            return self.param(n);
        }
        if let Some((_, v, d)) = CONSTANTS.iter().find(|(c, _, _)| *c == n.name) {
            return Some(Value::Scalar(*v, *d));
        }
        let mut names: Vec<String> = self.params.names().map(String::from).collect();
        let mut frame = Some(scope);
        while let Some(f) = frame {
            names.extend(f.vars.keys().cloned());
            frame = f.parent.as_ref();
        }
        names.extend(CONSTANTS.iter().map(|(c, _, _)| c.to_string()));
        let help = if parse_unit(&n.name).is_ok() {
            format!("`{}` is a unit; write a unit right after its number without spaces, e.g. `10 N/{}`", n.name, n.name)
        } else {
            did_you_mean(&n.name, names.iter().map(|s| s.as_str()), || {
                "declare it with `param` at the top level, or `let` in this block".into()
            })
        };
        self.error(
            Diagnostic::new(
                Code::NameUnknown,
                n.span,
                format!("unknown name `{}`", n.name),
            )
            .label("not defined")
            .help(help),
        );
        None
    }

    fn call(&mut self, name: &Ident, args: &[CallArg], e: &Expr, scope: &Scope) -> Option<Value> {
        let f = name.name.as_str();
        if let Some(a) = args.iter().find_map(|a| a.name.as_ref()) {
            self.error(
                Diagnostic::new(
                    Code::ValueKind,
                    a.span,
                    format!("`{f}` takes no named arguments"),
                )
                .label("named argument")
                .help("pass the arguments in order"),
            );
            return None;
        }
        let arity = |n: usize| args.len() == n;
        let expect = match f {
            "sqrt" | "abs" | "sin" | "cos" | "tan" | "exp" | "ln" | "log10" | "floor" | "ceil"
            | "round" | "norm" => Some(1),
            "min" | "max" | "atan2" | "uniform" | "normal" => Some(2),
            "type" | "nearest" => {
                self.error(
                    Diagnostic::new(
                        Code::ValueKind,
                        e.span,
                        format!("`{f}(…)` selects particles; it has no numeric value"),
                    )
                    .label("a selection, not a value")
                    .help("use it where particles are chosen: `on`, `along`, `between`, `of`"),
                );
                return None;
            }
            _ => None,
        };
        let Some(n) = expect else {
            let help = did_you_mean(f, FUNCTIONS.iter().copied(), || {
                format!("the functions are {}", FUNCTIONS.join(", "))
            });
            self.error(
                Diagnostic::new(
                    Code::NameUnknown,
                    name.span,
                    format!("unknown function `{f}`"),
                )
                .label("not a function")
                .help(help),
            );
            return None;
        };
        if !arity(n) {
            self.error(
                Diagnostic::new(
                    Code::PropertyArity,
                    e.span,
                    format!("`{f}` takes {n} argument(s), found {}", args.len()),
                )
                .label("wrong number of arguments"),
            );
            return None;
        }
        if f == "norm" {
            let v = self.eval(&args[0].value, scope)?;
            return match v {
                Value::Vector(x, d) => Some(Value::Scalar(
                    x.iter().map(|c| c * c).sum::<f64>().sqrt(),
                    d,
                )),
                Value::Scalar(x, d) => Some(Value::Scalar(x.abs(), d)),
                other => {
                    self.error(Diagnostic::new(
                        Code::ValueKind,
                        args[0].value.span,
                        format!("`norm` takes a vector, not {}", other.describe()),
                    ));
                    None
                }
            };
        }
        let mut xs = Vec::with_capacity(n);
        for a in args {
            xs.push((self.eval_any_scalar(&a.value, scope)?, a.value.span));
        }
        let (x, dx) = xs[0].0;
        let dimensionless = |b: &mut Builder, i: usize| -> Option<()> {
            let ((_, d), span) = xs[i];
            if !d.is_none() {
                b.error(mismatch(
                    span,
                    Dimension::NONE,
                    d,
                    &format!("`{f}` takes a dimensionless number (angles are in rad or deg)"),
                ));
                return None;
            }
            Some(())
        };
        let same = |b: &mut Builder| -> Option<()> {
            let ((_, d1), span) = xs[1];
            if d1 != dx {
                b.error(mismatch(
                    span,
                    dx,
                    d1,
                    &format!("both arguments of `{f}` have the same dimension"),
                ));
                return None;
            }
            Some(())
        };
        let scalar = |v: f64, d: Dimension| Some(Value::Scalar(v, d));
        match f {
            "sqrt" => {
                if x < 0.0 {
                    self.error(
                        Diagnostic::new(Code::ValueRange, xs[0].1, "`sqrt` of a negative number")
                            .label("negative"),
                    );
                    return None;
                }
                match dx.root(2) {
                    Some(d) => scalar(x.sqrt(), d),
                    None => {
                        self.error(
                            Diagnostic::new(
                                Code::UnitPower,
                                xs[0].1,
                                format!("the square root of {dx} has no dimension"),
                            )
                            .label("odd exponent")
                            .help("every base-unit exponent must be even under `sqrt`"),
                        );
                        None
                    }
                }
            }
            "abs" => scalar(x.abs(), dx),
            "floor" | "ceil" | "round" => {
                // Rounding depends on the unit a value is written in, so it
                // takes plain numbers: `floor(w / 2 um)`.
                if !dx.is_none() {
                    self.error(
                        mismatch(xs[0].1, Dimension::NONE, dx, &format!("`{f}` takes a plain number; divide by a unit first, e.g. `{f}(w / 1 um)`")),
                    );
                    return None;
                }
                scalar(
                    match f {
                        "floor" => x.floor(),
                        "ceil" => x.ceil(),
                        _ => x.round(),
                    },
                    dx,
                )
            }
            "sin" | "cos" | "tan" | "exp" | "ln" | "log10" => {
                dimensionless(self, 0)?;
                let v = match f {
                    "sin" => x.sin(),
                    "cos" => x.cos(),
                    "tan" => x.tan(),
                    "exp" => x.exp(),
                    "ln" => x.ln(),
                    _ => x.log10(),
                };
                scalar(v, Dimension::NONE)
            }
            "min" | "max" => {
                same(self)?;
                let y = xs[1].0 .0;
                scalar(if f == "min" { x.min(y) } else { x.max(y) }, dx)
            }
            "atan2" => {
                same(self)?;
                scalar(x.atan2(xs[1].0 .0), Dimension::NONE)
            }
            "uniform" => {
                same(self)?;
                let hi = xs[1].0 .0;
                if hi < x {
                    self.error(
                        Diagnostic::new(Code::ValueRange, e.span, "`uniform(a, b)` needs a ≤ b")
                            .label("empty interval")
                            .help("swap the bounds"),
                    );
                    return None;
                }
                let v = self.draw(Distribution::Uniform { lo: x, hi }, e.span, true)?;
                scalar(v, dx)
            }
            "normal" => {
                same(self)?;
                let sd = xs[1].0 .0;
                if sd < 0.0 {
                    self.error(
                        Diagnostic::new(
                            Code::ValueRange,
                            xs[1].1,
                            "a standard deviation cannot be negative",
                        )
                        .label("negative"),
                    );
                    return None;
                }
                let v = self.draw(Distribution::Normal { mean: x, sd }, e.span, true)?;
                scalar(v, dx)
            }
            _ => unreachable!("every function is handled above"),
        }
    }

    /// A scalar of any dimension.
    pub(super) fn eval_any_scalar(&mut self, e: &Expr, scope: &Scope) -> Option<(f64, Dimension)> {
        match self.eval(e, scope)? {
            Value::Scalar(x, d) => Some((x, d)),
            other => {
                self.error(
                    Diagnostic::new(
                        Code::ValueKind,
                        e.span,
                        format!("expected a number, found {}", other.describe()),
                    )
                    .label("not a number"),
                );
                None
            }
        }
    }

    /// A scalar of the given dimension, in SI.
    pub(super) fn eval_scalar(&mut self, e: &Expr, dim: Dimension, scope: &Scope) -> Option<f64> {
        let (x, d) = self.eval_any_scalar(e, scope)?;
        if d != dim {
            self.error(mismatch(e.span, dim, d, ""));
            return None;
        }
        Some(x)
    }

    /// A vector of the scene's dimension with components of `dim`, padded to 3.
    pub(super) fn eval_vector(
        &mut self,
        e: &Expr,
        dim: Dimension,
        scope: &Scope,
    ) -> Option<[f64; 3]> {
        match self.eval(e, scope)? {
            Value::Vector(v, d) => {
                if v.len() != self.dim {
                    self.error(
                        Diagnostic::new(
                            Code::ValueKind,
                            e.span,
                            format!(
                                "expected a {}-vector in a {}-D scene, found a {}-vector",
                                self.dim,
                                self.dim,
                                v.len()
                            ),
                        )
                        .label("wrong number of components")
                        .help(if self.dim == 2 {
                            "write `(x, y)`"
                        } else {
                            "write `(x, y, z)`"
                        }),
                    );
                    return None;
                }
                if d != dim {
                    self.error(mismatch(e.span, dim, d, ""));
                    return None;
                }
                Some([v[0], v[1], v.get(2).copied().unwrap_or(0.0)])
            }
            other => {
                self.error(
                    Diagnostic::new(
                        Code::ValueKind,
                        e.span,
                        format!("expected a vector, found {}", other.describe()),
                    )
                    .label("not a vector")
                    .help(if self.dim == 2 {
                        "write `(x, y)`"
                    } else {
                        "write `(x, y, z)`"
                    }),
                );
                None
            }
        }
    }

    /// A whole dimensionless number.
    pub(super) fn eval_integer(&mut self, e: &Expr, scope: &Scope) -> Option<i64> {
        let (x, d) = self.eval_any_scalar(e, scope)?;
        if !d.is_none() {
            self.error(mismatch(
                e.span,
                Dimension::NONE,
                d,
                "counts and indices are plain numbers",
            ));
            return None;
        }
        if x.fract() != 0.0 || x.abs() > 9.0e15 {
            self.error(
                Diagnostic::new(
                    Code::ValueKind,
                    e.span,
                    format!("expected a whole number, found {x}"),
                )
                .label("not a whole number")
                .help("use `round(…)`, `floor(…)` or `ceil(…)`"),
            );
            return None;
        }
        Some(x as i64)
    }
}

/// A wrong-dimension diagnostic.
pub(super) fn mismatch(span: Span, expected: Dimension, found: Dimension, why: &str) -> Diagnostic {
    let help = if why.is_empty() {
        format!(
            "write the value in a unit of {expected}, e.g. `{}`",
            example(expected)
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

fn example(d: Dimension) -> String {
    match d.unit().as_str() {
        "1" => "2".into(),
        u => format!("1 {u}"),
    }
}
