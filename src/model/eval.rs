//! Expression evaluation with dimensions.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{BinOp, CallArg, Expr, ExprKind, Ident};
use crate::syntax::Span;
use crate::units::{offset_scale, parse_unit, Dimension, AVOGADRO, BOLTZMANN};

use super::build::{Builder, Scope, POISON};
use super::catalogue;
use super::types::Distribution;
use super::value::{self, OpError, Value};

/// Functions that stand in numeric expressions, for suggestions.
const FUNCTIONS: &[&str] = &[
    "sqrt", "abs", "sin", "cos", "tan", "exp", "ln", "log10", "min", "max", "floor", "ceil",
    "round", "step", "atan2", "norm", "uniform", "normal",
];

/// Constants visible everywhere, with their dimensions.
pub(super) const CONSTANTS: &[(&str, f64, Dimension)] = &[
    ("pi", std::f64::consts::PI, Dimension::NONE),
    ("k_B", BOLTZMANN, Dimension::HEAT_CAPACITY),
    ("N_A", AVOGADRO, Dimension::PER_AMOUNT),
];

impl<'a> Builder<'a> {
    /// Evaluate an expression; `None` after reporting why not.
    pub(super) fn eval(&mut self, e: &Expr, scope: &Scope) -> Option<Value> {
        let v = self.eval_inner(e, scope)?;
        if !v.is_finite() {
            self.error(catalogue::non_finite(e.span));
            return None;
        }
        Some(v)
    }

    fn eval_inner(&mut self, e: &Expr, scope: &Scope) -> Option<Value> {
        match &e.kind {
            ExprKind::Number { value, unit } => match unit {
                None => Some(Value::number(*value)),
                Some((u, span)) if offset_scale(u).is_some() => {
                    let scale = offset_scale(u).unwrap_or_default();
                    self.error(catalogue::offset_unit(*span, scale, *value, u == scale));
                    None
                }
                Some((u, span)) => match parse_unit(u) {
                    Ok(u) => Some(Value::Scalar(value * u.factor, u.dim)),
                    Err(msg) => {
                        // The grammar admits only known units; this guards the
                        // grammar and the unit table drifting apart.
                        self.error(catalogue::bad_unit(*span, msg));
                        None
                    }
                },
            },
            ExprKind::Bool(b) => Some(Value::Bool(*b)),
            ExprKind::Str(s) => Some(Value::Str(s.clone())),
            ExprKind::Path(p) => match p.as_name() {
                Some(n) => self.lookup(n, scope),
                None => {
                    self.error(catalogue::path_not_value(p.span));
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
                                    self.error(catalogue::wrong_dimension(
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
                            self.error(catalogue::component_not_number(it.span, &other.describe()));
                            return None;
                        }
                    }
                }
                if vals.len() > 3 {
                    self.error(catalogue::too_many_components(e.span, vals.len()));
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
                        self.error(catalogue::wrong_dimension(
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
                self.error(catalogue::wrong_dimension(
                    span,
                    a,
                    b,
                    "both sides of `+` and `-` must have the same dimension",
                ));
                None
            }
            Err(OpError::Kinds(msg)) => {
                self.error(catalogue::operand_kinds(span, msg));
                None
            }
            Err(OpError::Exponent(msg)) => {
                self.error(catalogue::exponent_not_plain(span, msg));
                None
            }
            Err(OpError::Power(msg)) => {
                self.error(catalogue::fractional_power(span, msg));
                None
            }
        }
    }

    /// Draw from a distribution inside a parameter definition.
    fn draw(&mut self, d: Distribution, span: Span, whole: bool) -> Option<f64> {
        let Some(top) = self.params.stack.last_mut() else {
            self.error(catalogue::random_misplaced(span));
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
        self.error(catalogue::unknown_name(
            n.span,
            "name",
            &n.name,
            "not defined",
            help,
        ));
        None
    }

    fn call(&mut self, name: &Ident, args: &[CallArg], e: &Expr, scope: &Scope) -> Option<Value> {
        let f = name.name.as_str();
        if let Some(a) = args.iter().find_map(|a| a.name.as_ref()) {
            self.error(catalogue::named_argument(a.span, f));
            return None;
        }
        let arity = |n: usize| args.len() == n;
        let expect = match f {
            "sqrt" | "abs" | "sin" | "cos" | "tan" | "exp" | "ln" | "log10" | "floor" | "ceil"
            | "round" | "step" | "norm" => Some(1),
            "min" | "max" | "atan2" | "uniform" | "normal" => Some(2),
            "type" | "nearest" => {
                self.error(catalogue::selector_as_value(e.span, f));
                return None;
            }
            _ => None,
        };
        let Some(n) = expect else {
            let help = did_you_mean(f, FUNCTIONS.iter().copied(), || {
                format!("the functions are {}", FUNCTIONS.join(", "))
            });
            self.error(catalogue::unknown_name(
                name.span,
                "function",
                f,
                "not a function",
                help,
            ));
            return None;
        };
        if !arity(n) {
            self.error(catalogue::function_arity(e.span, f, n, args.len()));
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
                    self.error(catalogue::norm_not_vector(
                        args[0].value.span,
                        &other.describe(),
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
                b.error(catalogue::wrong_dimension(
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
                b.error(catalogue::wrong_dimension(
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
                    self.error(catalogue::sqrt_negative(xs[0].1));
                    return None;
                }
                match dx.root(2) {
                    Some(d) => scalar(x.sqrt(), d),
                    None => {
                        self.error(catalogue::odd_root(xs[0].1, dx));
                        None
                    }
                }
            }
            "abs" => scalar(x.abs(), dx),
            // The unit step of a value of any dimension: an indicator.
            "step" => scalar(f64::from(x >= 0.0), Dimension::NONE),
            "floor" | "ceil" | "round" => {
                // Rounding depends on the unit a value is written in, so it
                // takes plain numbers: `floor(w / 2 um)`.
                if !dx.is_none() {
                    self.error(
                        catalogue::wrong_dimension(xs[0].1, Dimension::NONE, dx, &format!("`{f}` takes a plain number; divide by a unit first, e.g. `{f}(w / 1 um)`")),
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
                    self.error(catalogue::empty_interval(e.span));
                    return None;
                }
                let v = self.draw(Distribution::Uniform { lo: x, hi }, e.span, true)?;
                scalar(v, dx)
            }
            "normal" => {
                same(self)?;
                let sd = xs[1].0 .0;
                if sd < 0.0 {
                    self.error(catalogue::negative_deviation(xs[1].1));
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
                self.error(catalogue::not_a_number(e.span, &other.describe()));
                None
            }
        }
    }

    /// A scalar of the given dimension, in SI.
    pub(super) fn eval_scalar(&mut self, e: &Expr, dim: Dimension, scope: &Scope) -> Option<f64> {
        let (x, d) = self.eval_any_scalar(e, scope)?;
        if d != dim {
            self.error(catalogue::wrong_dimension(e.span, dim, d, ""));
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
                    self.error(catalogue::wrong_vector_size(e.span, self.dim, v.len()));
                    return None;
                }
                if d != dim {
                    self.error(catalogue::wrong_dimension(e.span, dim, d, ""));
                    return None;
                }
                Some([v[0], v[1], v.get(2).copied().unwrap_or(0.0)])
            }
            other => {
                self.error(catalogue::not_a_vector(e.span, &other.describe(), self.dim));
                None
            }
        }
    }

    /// A whole dimensionless number.
    pub(super) fn eval_integer(&mut self, e: &Expr, scope: &Scope) -> Option<i64> {
        let (x, d) = self.eval_any_scalar(e, scope)?;
        if !d.is_none() {
            self.error(catalogue::wrong_dimension(
                e.span,
                Dimension::NONE,
                d,
                "counts and indices are plain numbers",
            ));
            return None;
        }
        if x.fract() != 0.0 || x.abs() > 9.0e15 {
            self.error(catalogue::not_whole(e.span, x));
            return None;
        }
        Some(x as i64)
    }
}
