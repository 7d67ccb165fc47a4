//! Expressions and paths of the syntax tree.

use super::super::Span;
use super::Ident;

/// An expression.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Where it stands.
    pub span: Span,
}

/// Expression forms.
#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A number with an optional unit (`2 um`, `10%`).
    Number {
        /// The number as written.
        value: f64,
        /// The unit text and its span.
        unit: Option<(String, Span)>,
    },
    /// `true` or `false`.
    Bool(bool),
    /// A string literal.
    Str(String),
    /// A name or group path.
    Path(Path),
    /// `f(args)`.
    Call {
        /// Function name.
        name: Ident,
        /// Arguments.
        args: Vec<CallArg>,
    },
    /// `(a, b[, c])`.
    Vector(Vec<Expr>),
    /// `-a`.
    Neg(Box<Expr>),
    /// `a op b`.
    Binary {
        /// Operator.
        op: BinOp,
        /// Left operand.
        lhs: Box<Expr>,
        /// Right operand.
        rhs: Box<Expr>,
    },
    /// `a +- b`: uniform in `[a − b, a + b]`; with `b` a percentage,
    /// relative to `a`.
    PlusMinus {
        /// Centre.
        center: Box<Expr>,
        /// Half-width.
        spread: Box<Expr>,
    },
}

impl Expr {
    /// Whether the expression reads one of `names` as a plain name.
    pub fn mentions(&self, names: &[&str]) -> bool {
        match &self.kind {
            ExprKind::Number { .. } | ExprKind::Bool(_) | ExprKind::Str(_) => false,
            ExprKind::Path(p) => {
                p.as_name()
                    .is_some_and(|n| names.contains(&n.name.as_str()))
                    || p.segments.iter().any(|s| match s {
                        Segment::Index(e) => e.mentions(names),
                        _ => false,
                    })
            }
            ExprKind::Call { args, .. } => args.iter().any(|a| a.value.mentions(names)),
            ExprKind::Vector(v) => v.iter().any(|e| e.mentions(names)),
            ExprKind::Neg(e) => e.mentions(names),
            ExprKind::Binary { lhs, rhs, .. } => lhs.mentions(names) || rhs.mentions(names),
            ExprKind::PlusMinus { center, spread } => {
                center.mentions(names) || spread.mentions(names)
            }
        }
    }
}

/// A binary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

/// A call argument, positional or `name = expr`.
#[derive(Debug, Clone, PartialEq)]
pub struct CallArg {
    /// The keyword, for a named argument.
    pub name: Option<Ident>,
    /// The value.
    pub value: Expr,
}

/// A dotted, indexed path: `cilia.up[3].root`, `cilia.*.root`.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// First name.
    pub head: Ident,
    /// Further segments.
    pub segments: Vec<Segment>,
    /// The whole path.
    pub span: Span,
}

impl Path {
    /// The path if it is a single plain name.
    pub fn as_name(&self) -> Option<&Ident> {
        self.segments.is_empty().then_some(&self.head)
    }
}

/// One segment after the head of a [`Path`].
#[derive(Debug, Clone, PartialEq)]
pub enum Segment {
    /// `.name`
    Field(Ident),
    /// `.*`
    AnyField(Span),
    /// `[expr]`
    Index(Expr),
    /// `[*]`
    AnyIndex(Span),
}
