//! Lowering of paths and expressions: precedence climbing over pest's
//! pairs, with the nesting bound checked before recursion.

use pest::iterators::{Pair, Pairs};
use pest::pratt_parser::{Assoc, Op, PrattParser};

use super::super::ast::*;
use super::super::Rule;
use super::{depth_bound, Lower, MAX_EXPR_DEPTH};
use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;

impl Lower {
    pub(super) fn path(&self, p: Pair<'_, Rule>) -> Path {
        let span = self.span(&p);
        let mut it = p.into_inner();
        let head = self.ident(it.next().expect("path has a head"));
        let segments = it
            .map(|s| {
                let sspan = self.span(&s);
                let rule = s.as_rule();
                let c = s.into_inner().next().expect("segment has content");
                match (rule, c.as_rule()) {
                    (Rule::path_field, Rule::star) => Segment::AnyField(sspan),
                    (Rule::path_field, _) => Segment::Field(self.ident(c)),
                    (_, Rule::star) => Segment::AnyIndex(sspan),
                    _ => Segment::Index(self.expr(c)),
                }
            })
            .collect();
        Path {
            head,
            segments,
            span,
        }
    }

    pub(in crate::syntax) fn expr(&self, p: Pair<'_, Rule>) -> Expr {
        debug_assert_eq!(p.as_rule(), Rule::expr);
        if !self.checked.get() {
            // Checked before the Pratt parser runs: it recurses along
            // chains of `^` and of prefix `-`, and the tree it builds is
            // as deep as the bound says.
            let depth = depth_bound(&p);
            if depth > MAX_EXPR_DEPTH {
                let span = self.span(&p);
                self.errors.borrow_mut().push(
                    Diagnostic::new(
                        Code::Limit,
                        span,
                        format!(
                            "this expression nests {depth} operations deep, more than {MAX_EXPR_DEPTH}"
                        ),
                    )
                    .label("too deep")
                    .help("split it: give its parts names with `param` or `let` and combine those"),
                );
                return Expr {
                    kind: ExprKind::Number {
                        value: 0.0,
                        unit: None,
                    },
                    span,
                };
            }
            self.checked.set(true);
            let e = self.expr(p);
            self.checked.set(false);
            return e;
        }
        let pratt = pratt();
        self.pratt(p.into_inner(), &pratt)
    }

    pub(super) fn pratt(&self, pairs: Pairs<'_, Rule>, pratt: &PrattParser<Rule>) -> Expr {
        pratt
            .map_primary(|p| self.primary(p))
            .map_prefix(|op, rhs| Expr {
                span: self.span(&op).to(rhs.span),
                kind: ExprKind::Neg(Box::new(rhs)),
            })
            .map_infix(|lhs, op, rhs| {
                let span = lhs.span.to(rhs.span);
                let kind = match op.as_rule() {
                    Rule::plusminus => ExprKind::PlusMinus {
                        center: Box::new(lhs),
                        spread: Box::new(rhs),
                    },
                    r => ExprKind::Binary {
                        op: match r {
                            Rule::add => BinOp::Add,
                            Rule::sub => BinOp::Sub,
                            Rule::mul => BinOp::Mul,
                            Rule::div => BinOp::Div,
                            _ => BinOp::Pow,
                        },
                        lhs: Box::new(lhs),
                        rhs: Box::new(rhs),
                    },
                };
                Expr { kind, span }
            })
            .parse(pairs)
    }

    pub(super) fn primary(&self, p: Pair<'_, Rule>) -> Expr {
        let span = self.span(&p);
        let kind = match p.as_rule() {
            Rule::quantity => {
                let mut it = p.into_inner();
                let n = it.next().expect("quantity has a number");
                // The grammar only admits digit strings that f64 parses.
                let value: f64 = n.as_str().parse().unwrap_or(f64::NAN);
                let unit = it.next().map(|u| (u.as_str().to_string(), self.span(&u)));
                // The rule's span includes the blank before an absent unit.
                let end = unit.as_ref().map_or(self.span(&n).end, |(_, s)| s.end);
                return Expr {
                    kind: ExprKind::Number { value, unit },
                    span: Span { end, ..span },
                };
            }
            Rule::boolean => ExprKind::Bool(p.as_str() == "true"),
            Rule::string => {
                ExprKind::Str(unescape(p.into_inner().next().map_or("", |i| i.as_str())))
            }
            Rule::call => {
                let mut it = p.into_inner();
                let name = self.ident(it.next().expect("call has a name"));
                let args = it.map(|a| self.call_arg(a)).collect();
                ExprKind::Call { name, args }
            }
            Rule::path => ExprKind::Path(self.path(p)),
            Rule::paren => {
                let mut it = p.into_inner();
                let first = self.expr(it.next().expect("parenthesis holds an expression"));
                match it.next() {
                    // A vector: its span is the parenthesised whole.
                    Some(rest) => ExprKind::Vector(
                        std::iter::once(first)
                            .chain(rest.into_inner().map(|e| self.expr(e)))
                            .collect(),
                    ),
                    None => {
                        // The span takes in the parentheses.
                        return Expr { span, ..first };
                    }
                }
            }
            Rule::expr => return self.expr(p),
            r => unreachable!("rule {r:?} is not a primary"),
        };
        Expr { kind, span }
    }
}

fn pratt() -> PrattParser<Rule> {
    PrattParser::new()
        .op(Op::infix(Rule::plusminus, Assoc::Left))
        .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
        .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
        .op(Op::prefix(Rule::neg))
        .op(Op::infix(Rule::pow, Assoc::Right))
}

pub(super) fn unescape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            match chars.next() {
                Some('n') => out.push('\n'),
                Some('t') => out.push('\t'),
                Some(o) => out.push(o),
                None => {}
            }
        } else {
            out.push(c);
        }
    }
    out
}
