//! pest pairs → AST.

use pest::iterators::Pair;

use super::ast::*;
use super::{FileId, Span};
use crate::diagnostics::Diagnostic;

use super::Rule;
pub use crate::limit::MAX_EXPR_DEPTH;

mod expr;
use expr::unescape;

pub(super) struct Lower {
    file: FileId,
    /// Where the text being lowered starts in the file.
    pub(super) base: std::cell::Cell<usize>,
    /// Expressions refused for their depth ([`MAX_EXPR_DEPTH`]).
    errors: std::cell::RefCell<Vec<Diagnostic>>,
    /// Whether an enclosing expression's depth was checked already (its
    /// bound covers every expression inside it).
    checked: std::cell::Cell<bool>,
}

/// An upper bound on the depth of the tree an `expr` pair lowers to:
/// its operators, plus the primary holding the deepest expression (a
/// primary is one level, plus what it holds). Walks the pairs without
/// building anything; it recurses only through brackets, which
/// [`MAX_NESTING`] bounds.
fn depth_bound(p: &Pair<'_, Rule>) -> usize {
    let mut ops = 0;
    let mut deepest = 0;
    for c in p.clone().into_inner() {
        match c.as_rule() {
            Rule::add
            | Rule::sub
            | Rule::mul
            | Rule::div
            | Rule::pow
            | Rule::plusminus
            | Rule::neg => ops += 1,
            _ => deepest = deepest.max(1 + inner_depth(&c)),
        }
    }
    ops + deepest
}

/// The depth of the deepest expression inside a pair (0 for none).
fn inner_depth(p: &Pair<'_, Rule>) -> usize {
    p.clone()
        .into_inner()
        .map(|c| match c.as_rule() {
            Rule::expr => depth_bound(&c),
            _ => inner_depth(&c),
        })
        .max()
        .unwrap_or(0)
}

/// Keyword tokens carry no information once the rule that holds them matched.
fn is_keyword(rule: Rule) -> bool {
    use Rule::*;
    matches!(
        rule,
        kw_import
            | kw_scene
            | kw_param
            | kw_field
            | kw_type
            | kw_component
            | kw_let
            | kw_place
            | kw_as
            | kw_for
            | kw_in
            | kw_group
            | kw_switch
            | kw_drive
            | kw_stop
            | kw_decided
            | kw_sensor
            | kw_network
            | kw_trained
            | kw_experiment
            | kw_at
            | kw_translate
            | kw_rotate
            | kw_about
            | kw_mirror
            | kw_when
            | kw_transition
            | kw_from
            | kw_to
            | sep
            | EOI
    )
}

pub(super) fn inner(p: Pair<'_, Rule>) -> impl Iterator<Item = Pair<'_, Rule>> {
    p.into_inner().filter(|p| !is_keyword(p.as_rule()))
}

impl Lower {
    pub(super) fn new(file: FileId) -> Lower {
        Lower {
            file,
            base: Default::default(),
            errors: Default::default(),
            checked: Default::default(),
        }
    }

    /// The expressions refused while lowering, if any.
    pub(super) fn finish(self) -> Result<(), Vec<Diagnostic>> {
        let errors = self.errors.into_inner();
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }

    fn span(&self, p: &Pair<'_, Rule>) -> Span {
        let s = p.as_span();
        let base = self.base.get();
        Span::new(self.file, base + s.start(), base + s.end())
    }

    fn ident(&self, p: Pair<'_, Rule>) -> Ident {
        Ident {
            name: p.as_str().to_string(),
            span: self.span(&p),
        }
    }

    pub(super) fn item(&self, p: Pair<'_, Rule>) -> Item {
        let span = self.span(&p);
        match p.as_rule() {
            Rule::import => {
                let s = inner(p).next().expect("import has a string");
                let sp = self.span(&s);
                Item::Import(Import {
                    path: unescape(s.into_inner().next().map_or("", |i| i.as_str())),
                    span: sp,
                })
            }
            Rule::scene => Item::Scene(self.named(p)),
            Rule::param => Item::Param(self.binding(p)),
            Rule::field => Item::Field(self.binding(p)),
            Rule::type_decl => {
                let mut it = inner(p);
                let name = self.ident(it.next().expect("type has a name"));
                let body = it.next().map(|b| self.body(b)).unwrap_or(Body {
                    entries: vec![],
                    span: name.span,
                });
                Item::Type(TypeDecl { name, body, span })
            }
            Rule::component => {
                let mut it = inner(p);
                let name = self.ident(it.next().expect("component has a name"));
                let params = it
                    .next()
                    .expect("component has parameters")
                    .into_inner()
                    .map(|cp| {
                        let mut c = cp.into_inner();
                        ComponentParam {
                            name: self.ident(c.next().expect("parameter has a name")),
                            default: c.next().map(|e| self.expr(e)),
                        }
                    })
                    .collect();
                let body = self.stmts(it.next().expect("component has a body"));
                Item::Component(Component {
                    name,
                    params,
                    body,
                    span,
                })
            }
            _ => Item::Stmt(self.stmt(p)),
        }
    }

    fn named(&self, p: Pair<'_, Rule>) -> Named {
        let span = self.span(&p);
        let mut it = inner(p);
        let name = self.ident(it.next().expect("block has a name"));
        let body = self.body(it.next().expect("block has a body"));
        Named { name, body, span }
    }

    /// `network name { … }`: its `trained` clauses apart from its entries.
    fn network(&self, p: Pair<'_, Rule>) -> Network {
        let span = self.span(&p);
        let mut it = inner(p);
        let name = self.ident(it.next().expect("network has a name"));
        let body = it.next().expect("network has a body");
        let body_span = self.span(&body);
        let mut entries = Vec::new();
        let mut trained = Vec::new();
        for e in inner(body) {
            if e.as_rule() == Rule::trained {
                let clause = self.span(&e);
                let s = inner(e).next().expect("`trained` has a string");
                trained.push(Trained {
                    path_span: self.span(&s),
                    path: unescape(s.into_inner().next().map_or("", |i| i.as_str())),
                    span: clause,
                });
            } else {
                entries.push(self.entry(e));
            }
        }
        Network {
            name,
            body: Body {
                entries,
                span: body_span,
            },
            trained,
            span,
        }
    }

    fn binding(&self, p: Pair<'_, Rule>) -> Binding {
        let span = self.span(&p);
        let mut it = inner(p);
        let name = self.ident(it.next().expect("binding has a name"));
        let value = self.expr(it.next().expect("binding has a value"));
        Binding { name, value, span }
    }

    fn stmts(&self, p: Pair<'_, Rule>) -> Vec<Stmt> {
        inner(p).map(|s| self.stmt(s)).collect()
    }

    fn stmt(&self, p: Pair<'_, Rule>) -> Stmt {
        let span = self.span(&p);
        match p.as_rule() {
            Rule::let_stmt => Stmt::Let(self.binding(p)),
            Rule::place => {
                let mut it = inner(p);
                let component = self.ident(it.next().expect("place names a component"));
                let args = self.call_args(it.next().expect("place has arguments"));
                let instance = self.path(it.next().expect("place has an instance path"));
                let transforms = it.map(|t| self.transform(t)).collect();
                Stmt::Place(Place {
                    component,
                    args,
                    instance,
                    transforms,
                    span,
                })
            }
            Rule::for_loop => {
                let mut it = inner(p);
                let var = self.ident(it.next().expect("for has a variable"));
                let start = self.expr(it.next().expect("for has a start"));
                let end = self.expr(it.next().expect("for has an end"));
                let body = self.stmts(it.next().expect("for has a body"));
                Stmt::For(ForLoop {
                    var,
                    start,
                    end,
                    body,
                    span,
                })
            }
            Rule::group => {
                let mut it = inner(p);
                let name = self.ident(it.next().expect("group has a name"));
                let c = it.next().expect("group has content");
                let content = if c.as_rule() == Rule::stmt_body {
                    GroupContent::Body(self.stmts(c))
                } else {
                    GroupContent::Select(self.expr(c))
                };
                Stmt::Group(GroupStmt {
                    name,
                    content,
                    span,
                })
            }
            Rule::generator => {
                let mut it = inner(p);
                let kind = self.ident(it.next().expect("generator has a kind"));
                let name = self.ident(it.next().expect("generator has a name"));
                let body = self.body(it.next().expect("generator has a body"));
                Stmt::Generator(Generator {
                    kind,
                    name,
                    body,
                    span,
                })
            }
            Rule::interaction => {
                let mut kind = None;
                let mut style = None;
                let mut name = None;
                let mut entries = Vec::new();
                let mut body_span = None;
                for c in inner(p) {
                    match c.as_rule() {
                        Rule::interaction_kind => kind = Some(self.ident(c)),
                        Rule::word => style = Some(self.ident(c)),
                        Rule::name => name = Some(self.ident(c)),
                        Rule::clause => {
                            let cspan = self.span(&c);
                            let mut ci = c.into_inner();
                            let key = self.ident(ci.next().expect("clause has a keyword"));
                            let args = ci.map(|a| self.arg(a)).collect();
                            entries.push(Entry::Property(Property {
                                key,
                                args,
                                span: cspan,
                            }));
                        }
                        Rule::body => {
                            let b = self.body(c);
                            body_span = Some(b.span);
                            entries.extend(b.entries);
                        }
                        _ => {}
                    }
                }
                let kind = kind.expect("interaction has a kind");
                let style = style.expect("interaction has a style");
                let body = Body {
                    entries,
                    span: body_span.unwrap_or(span),
                };
                Stmt::Interaction(Interaction {
                    kind,
                    style,
                    name,
                    body,
                    span,
                })
            }
            Rule::sensor => Stmt::Sensor(self.named(p)),
            Rule::network => Stmt::Network(self.network(p)),
            Rule::experiment => Stmt::Experiment(self.named(p)),
            Rule::switch => {
                let mut it = inner(p);
                let target = self.path(it.next().expect("switch has a target"));
                let on = it.next().expect("switch has a state").as_str() == "on";
                let t = it.next().expect("switch has a trigger");
                let trigger = match t.as_rule() {
                    Rule::switch_at => {
                        Trigger::At(self.expr(inner(t).next().expect("`at` has a time")))
                    }
                    _ => {
                        let mut w = inner(t);
                        let lhs = self.expr(w.next().expect("condition has a left side"));
                        let cmp = match w.next().expect("condition has an operator").as_str() {
                            "<" => Compare::Less,
                            "<=" => Compare::LessEq,
                            ">" => Compare::Greater,
                            _ => Compare::GreaterEq,
                        };
                        let rhs = self.expr(w.next().expect("condition has a right side"));
                        Trigger::When { lhs, cmp, rhs }
                    }
                };
                Stmt::Switch(Switch {
                    target,
                    on,
                    trigger,
                    span,
                })
            }
            Rule::stop => {
                let mut it = inner(p).peekable();
                let condition = if it.peek().is_some_and(|q| q.as_rule() == Rule::stop_decided) {
                    let d = it.next().expect("peeked");
                    // From the keyword to the name, without the space after.
                    let parts: Vec<Span> = d.clone().into_inner().map(|q| self.span(&q)).collect();
                    let whole = match (parts.first(), parts.last()) {
                        (Some(a), Some(b)) => a.to(*b),
                        _ => self.span(&d),
                    };
                    StopCondition::Decided {
                        span: whole,
                        experiment: inner(d)
                            .find(|q| q.as_rule() == Rule::name)
                            .map(|q| self.ident(q)),
                    }
                } else {
                    let lhs = self.expr(it.next().expect("stop has a left side"));
                    let cmp = match it.next().expect("stop has an operator").as_str() {
                        "<" => Compare::Less,
                        "<=" => Compare::LessEq,
                        ">" => Compare::Greater,
                        _ => Compare::GreaterEq,
                    };
                    let rhs = self.expr(it.next().expect("stop has a right side"));
                    StopCondition::Compare { lhs, cmp, rhs }
                };
                let hold = it
                    .next()
                    .map(|f| self.expr(inner(f).next().expect("`for` has a time")));
                Stmt::Stop(Stop {
                    condition,
                    hold,
                    span,
                })
            }
            Rule::drive => {
                let mut it = inner(p);
                let target = self.path(it.next().expect("drive has a target"));
                let value = self.expr(it.next().expect("drive has a value"));
                let smooth = it.find(|e| e.as_rule() == Rule::expr).map(|e| self.expr(e));
                Stmt::Drive(Drive {
                    target,
                    value,
                    smooth,
                    span,
                })
            }
            Rule::transition => {
                let mut it = inner(p);
                let name = self.ident(it.next().expect("transition has a name"));
                let from = self.ident(it.next().expect("transition has a from type"));
                let to = self.ident(it.next().expect("transition has a to type"));
                let lhs = self.expr(it.next().expect("condition has a left side"));
                let cmp = match it.next().expect("condition has an operator").as_str() {
                    "<" => Compare::Less,
                    "<=" => Compare::LessEq,
                    ">" => Compare::Greater,
                    _ => Compare::GreaterEq,
                };
                let rhs = self.expr(it.next().expect("condition has a right side"));
                let body = it.next().map(|b| self.body(b));
                Stmt::Transition(Box::new(Transition {
                    name,
                    from,
                    to,
                    lhs,
                    cmp,
                    rhs,
                    body,
                    span,
                }))
            }
            r => unreachable!("rule {r:?} is not a statement"),
        }
    }

    fn transform(&self, p: Pair<'_, Rule>) -> Transform {
        let span = self.span(&p);
        let rule = p.as_rule();
        let mut it = inner(p);
        match rule {
            Rule::at | Rule::translate => {
                Transform::Translate(self.expr(it.next().expect("translation has a vector")))
            }
            Rule::rotate => Transform::Rotate {
                angle: self.expr(it.next().expect("rotation has an angle")),
                axis: it.next().map(|a| self.expr(a)),
                span,
            },
            _ => {
                let axis = match it.next().expect("mirror has an axis").as_str() {
                    "x" => 0,
                    "y" => 1,
                    _ => 2,
                };
                Transform::Mirror { axis, span }
            }
        }
    }

    fn body(&self, p: Pair<'_, Rule>) -> Body {
        let span = self.span(&p);
        let entries = inner(p).map(|e| self.entry(e)).collect();
        Body { entries, span }
    }

    fn entry(&self, p: Pair<'_, Rule>) -> Entry {
        let span = self.span(&p);
        match p.as_rule() {
            Rule::block => {
                let mut kind = None;
                let mut name = None;
                let mut body = None;
                for c in p.into_inner() {
                    match c.as_rule() {
                        Rule::word => kind = Some(self.ident(c)),
                        Rule::name => name = Some(self.ident(c)),
                        _ => body = Some(self.body(c)),
                    }
                }
                Entry::Block(Block {
                    kind: kind.expect("block has a kind"),
                    name,
                    body: body.expect("block has a body"),
                    span,
                })
            }
            Rule::assignment => Entry::Assign(self.binding(p)),
            _ => {
                let mut it = p.into_inner();
                let key = self.ident(it.next().expect("property has a key"));
                let args = it.map(|a| self.arg(a)).collect();
                Entry::Property(Property { key, args, span })
            }
        }
    }

    fn arg(&self, p: Pair<'_, Rule>) -> Arg {
        let c = p.into_inner().next().expect("arg has content");
        if c.as_rule() == Rule::range {
            let span = self.span(&c);
            let mut it = c.into_inner();
            let a = self.expr(it.next().expect("range has a start"));
            let b = self.expr(it.next().expect("range has an end"));
            Arg::Range(a, b, span)
        } else if c.as_rule() == Rule::tagged {
            // `types (a, b)` is the call `types((a, b))` (see dmp.pest).
            let span = self.span(&c);
            let mut it = c.into_inner();
            let name = self.ident(it.next().expect("a tagged value has its word"));
            let value = self.expr(it.next().expect("a tagged value has its value"));
            Arg::Expr(Expr {
                kind: ExprKind::Call {
                    name,
                    args: vec![CallArg { name: None, value }],
                },
                span,
            })
        } else {
            Arg::Expr(self.expr(c))
        }
    }

    fn call_args(&self, p: Pair<'_, Rule>) -> Vec<CallArg> {
        p.into_inner().map(|a| self.call_arg(a)).collect()
    }

    fn call_arg(&self, p: Pair<'_, Rule>) -> CallArg {
        let mut name = None;
        let mut value = None;
        for c in p.into_inner() {
            match c.as_rule() {
                Rule::name => name = Some(self.ident(c)),
                _ => value = Some(self.expr(c)),
            }
        }
        CallArg {
            name,
            value: value.expect("argument has a value"),
        }
    }
}
