//! pest pairs → AST, and pest errors → diagnostics.

use pest::iterators::{Pair, Pairs};
use pest::pratt_parser::{Assoc, Op, PrattParser};
use pest::Parser;

use super::ast::*;
use super::{DmpParser, FileId, Span};
use crate::diagnostics::{Code, Diagnostic};

use super::Rule;
pub use crate::limit::{MAX_EXPR_DEPTH, MAX_NESTING};

/// Syntax errors reported from one file at most; past these the rest of
/// the file is not read.
pub const MAX_SYNTAX_ERRORS: usize = 10;

/// Items are parsed in chunks of about this many bytes, cut at top-level
/// separators, so that pest's token queue (some 80 bytes per token, a
/// dozen tokens for `1 um`) is held for one chunk at a time rather than for
/// the whole file: memory stays a small multiple of the text.
const CHUNK: usize = 1 << 16;

/// Parse one file's text. On syntax errors, returns their diagnostics: after
/// each, parsing resumes at the next top-level item, so that one reading
/// reports the errors of every item (up to [`MAX_SYNTAX_ERRORS`]). A bracket
/// error stops at once, since it leaves no item boundaries to trust.
pub fn parse(text: &str, file: FileId) -> Result<File, Vec<Diagnostic>> {
    parse_in_chunks(text, file, CHUNK)
}

/// [`parse`], with chunks of at least `size` bytes.
fn parse_in_chunks(text: &str, file: FileId, size: usize) -> Result<File, Vec<Diagnostic>> {
    check_brackets(text, file).map_err(|d| vec![d])?;
    let lower = Lower::new(file);
    let mut items = Vec::new();
    for (start, end) in chunks(text, 0, size) {
        let mut pairs = match DmpParser::parse(Rule::file, &text[start..end]) {
            Ok(p) => p,
            Err(e) => {
                let first = syntax_error(e, start, text, file);
                return Err(recover(first, text, file, size));
            }
        };
        let root = pairs.next().expect("the file rule always yields one pair");
        lower.base.set(start);
        items.extend(inner(root).map(|p| lower.item(p)));
    }
    lower.finish()?;
    Ok(File { items })
}

/// The rest of the text from `from`, in chunks of whole items: `(start,
/// end)` byte ranges, each ending just after a top-level separator (or at
/// the end of the text). A chunk parses as a file exactly when its items
/// parse, so parsing the chunks one by one is parsing the text.
fn chunks(text: &str, from: usize, size: usize) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = from;
    separators(text, |e, safe| {
        if safe && e >= start && e + 1 - start >= size {
            out.push((start, e + 1));
            start = e + 1;
        }
        true
    });
    if start < text.len() || out.is_empty() {
        out.push((start, text.len()));
    }
    out
}

/// After the first error, parse again from the item after the failing one
/// (as if the items before it were blanked), repeating until the rest
/// parses.
fn recover(first: Diagnostic, text: &str, file: FileId, size: usize) -> Vec<Diagnostic> {
    let mut errors = vec![first];
    'errors: while errors.len() < MAX_SYNTAX_ERRORS {
        let at = errors.last().map_or(0, |d| d.span.start as usize);
        // The end of the item that failed (an error at an item's end, such
        // as a missing value before the newline, belongs to that item).
        // Text that cannot start an item (a `{` on the next line, a stray
        // operator) is the failing item's tail: skip it too, or it would be
        // reported again as an error of its own.
        let starts_item = |e: usize| {
            text[e + 1..]
                .trim_start()
                .chars()
                .next()
                .is_none_or(|c| c.is_alphabetic() || c == '_' || c == '/')
        };
        let mut found = None;
        separators(text, |e, _| {
            if e >= at && starts_item(e) {
                found = Some(e);
                return false;
            }
            true
        });
        let Some(end) = found else {
            break;
        };
        for (start, stop) in chunks(text, end + 1, size) {
            if let Err(e) = DmpParser::parse(Rule::file, &text[start..stop]) {
                let d = syntax_error(e, start, text, file);
                if (d.span.start as usize) <= end {
                    break 'errors;
                }
                errors.push(d);
                continue 'errors;
            }
        }
        break;
    }
    errors
}

/// Byte offsets of the separators that end top-level items: a newline or
/// `;` outside every bracket, string and comment, and not continued by a
/// `\`. Assumes the brackets balance ([`check_brackets`] ran).
#[cfg(test)]
fn item_ends(text: &str) -> Vec<usize> {
    let mut ends = Vec::new();
    separators(text, |e, _| {
        ends.push(e);
        true
    });
    ends
}

/// Calls `f` with the byte offset of each separator that ends a top-level
/// item (see [`item_ends`]) and whether the text can be cut after it: not
/// when the last token before it is a `,`, which a clause's list continues
/// past a newline. Stops when `f` returns false.
fn separators(text: &str, mut f: impl FnMut(usize, bool) -> bool) {
    let mut depth = 0usize;
    let mut chars = text.char_indices().peekable();
    let mut continued = false;
    let mut comma = false;
    while let Some((i, c)) = chars.next() {
        match c {
            '"' => {
                while let Some((_, n)) = chars.next() {
                    match n {
                        '\\' => {
                            chars.next();
                        }
                        '"' | '\n' => break,
                        _ => {}
                    }
                }
            }
            '/' if chars.peek().is_some_and(|&(_, n)| n == '/') => {
                while chars.peek().is_some_and(|&(_, n)| n != '\n') {
                    chars.next();
                }
            }
            '/' if chars.peek().is_some_and(|&(_, n)| n == '*') => {
                chars.next();
                let mut prev = ' ';
                for (_, n) in chars.by_ref() {
                    if prev == '*' && n == '/' {
                        break;
                    }
                    prev = n;
                }
            }
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth = depth.saturating_sub(1),
            '\n' | ';' if depth == 0 && !continued && !f(i, !comma) => return,
            _ => {}
        }
        if !c.is_whitespace() || c == '\n' {
            continued = c == '\\';
        }
        // A comment is no token: a `,` before it still continues the list.
        let comment = c == '/' && matches!(text.as_bytes().get(i + 1), Some(b'/' | b'*'));
        if !c.is_whitespace() && !comment {
            comma = c == ',';
        }
    }
}

/// Parse a lone expression (a `--set` value).
pub fn parse_expr(text: &str, file: FileId) -> Result<Expr, Diagnostic> {
    check_brackets(text, file)?;
    let mut pairs =
        DmpParser::parse(Rule::expr_only, text).map_err(|e| syntax_error(e, 0, text, file))?;
    let root = pairs
        .next()
        .expect("the expr_only rule always yields one pair");
    let e = root
        .into_inner()
        .next()
        .expect("expr_only holds an expression");
    let lower = Lower::new(file);
    let e = lower.expr(e);
    lower.finish().map_err(|mut d| d.remove(0))?;
    Ok(e)
}

/// Bracket balance, string termination and nesting depth, checked before
/// pest runs: these errors read better named directly ("unclosed `{`") than
/// as pest's "expected …" at the end of the file, and the depth limit keeps
/// the recursive parser from exhausting the stack.
fn check_brackets(text: &str, file: FileId) -> Result<(), Diagnostic> {
    let mut stack: Vec<(char, usize)> = Vec::new();
    let mut chars = text.char_indices().peekable();
    let close_of = |c: char| match c {
        '(' => ')',
        '[' => ']',
        _ => '}',
    };
    while let Some((i, c)) = chars.next() {
        match c {
            '"' => {
                // A string ends at its closing quote; it cannot span lines.
                let mut closed = false;
                while let Some((_, n)) = chars.next() {
                    match n {
                        '\\' => {
                            chars.next();
                        }
                        '"' => {
                            closed = true;
                            break;
                        }
                        '\n' => break,
                        _ => {}
                    }
                }
                if !closed {
                    return Err(Diagnostic::new(
                        Code::Syntax,
                        Span::new(file, i, i + 1),
                        "unterminated string",
                    )
                    .label("this string has no closing quote")
                    .help("close it with `\"` on the same line"));
                }
            }
            '/' if chars.peek().is_some_and(|&(_, n)| n == '/') => {
                for (_, n) in chars.by_ref() {
                    if n == '\n' {
                        break;
                    }
                }
            }
            '/' if chars.peek().is_some_and(|&(_, n)| n == '*') => {
                chars.next();
                let mut prev = ' ';
                let mut closed = false;
                for (_, n) in chars.by_ref() {
                    if prev == '*' && n == '/' {
                        closed = true;
                        break;
                    }
                    prev = n;
                }
                if !closed {
                    return Err(Diagnostic::new(
                        Code::Syntax,
                        Span::new(file, i, i + 2),
                        "unterminated comment",
                    )
                    .label("this comment has no closing `*/`")
                    .help("close it with `*/`"));
                }
            }
            '(' | '[' | '{' => {
                stack.push((c, i));
                if stack.len() > MAX_NESTING {
                    return Err(Diagnostic::new(
                        Code::NestingTooDeep,
                        Span::new(file, i, i + 1),
                        format!("brackets nest more than {MAX_NESTING} deep"),
                    )
                    .label("too deep")
                    .help("split the expression with `let` bindings or parameters"));
                }
            }
            ')' | ']' | '}' => match stack.pop() {
                Some((open, _)) if close_of(open) == c => {}
                Some((open, at)) => {
                    return Err(Diagnostic::new(
                        Code::Syntax,
                        Span::new(file, i, i + 1),
                        format!("`{c}` does not close `{open}`"),
                    )
                    .label(format!("expected `{}`", close_of(open)))
                    .note(Span::new(file, at, at + 1), "opened here")
                    .help(format!(
                        "close the `{open}` with `{}` first",
                        close_of(open)
                    )));
                }
                None => {
                    return Err(Diagnostic::new(
                        Code::Syntax,
                        Span::new(file, i, i + 1),
                        format!("unmatched `{c}`"),
                    )
                    .label("nothing to close")
                    .help("remove it, or add the opening bracket it closes"));
                }
            },
            _ => {}
        }
    }
    if let Some((open, at)) = stack.pop() {
        return Err(Diagnostic::new(
            Code::Syntax,
            Span::new(file, at, at + 1),
            format!("unclosed `{open}`"),
        )
        .label("opened here and never closed")
        .help(format!("add the closing `{}`", close_of(open))));
    }
    Ok(())
}

/// Plain-English names for the grammar's rules, used in "expected …" lists.
fn rule_name(rule: Rule) -> Option<&'static str> {
    use Rule::*;
    Some(match rule {
        EOI => "end of file",
        sep => "the end of the line",
        name | word | path => "a name",
        number | quantity => "a number",
        unit | unit_atom | unit_factor => "a unit such as `um` or `N/m`",
        expr | vector | paren | call | boolean => "an expression",
        string => "a string in double quotes",
        body | stmt_body => "`{`",
        property | assignment | block => "a property such as `mass 1 ng`",
        arg | range => "a value",
        add | sub | mul | div | pow | plusminus => "an operator",
        call_arg => "an argument",
        comp_param => "a parameter name",
        at | translate | rotate | mirror => "a transform (`at`, `rotate`, `mirror`)",
        axis => "an axis (`x`, `y` or `z`)",
        clause | clause_kind => "`along`, `between` or `on`",
        switch_state => "`on` or `off`",
        switch_at | switch_when => "`at` or `when`",
        kw_from => "`from`",
        kw_to => "`to`",
        kw_when => "`when`",
        compare => "a comparison (`<`, `<=`, `>`, `>=`)",
        generator_kind => "a generator (`particle`, `line`, `ring`, …)",
        interaction_kind => "`bond`, `angle`, `dihedral`, `pair` or `fix`",
        kw_as => "`as`",
        kw_in => "`in`",
        _ => return None,
    })
}

/// The diagnostic for a pest error in the part of `text` that starts at
/// byte `base`.
fn syntax_error(e: pest::error::Error<Rule>, base: usize, text: &str, file: FileId) -> Diagnostic {
    use pest::error::{ErrorVariant, InputLocation};
    let (start, end) = match e.location {
        InputLocation::Pos(p) => (base + p, base + p),
        InputLocation::Span((a, b)) => (base + a, base + b),
    };
    let (message, label) = match &e.variant {
        ErrorVariant::ParsingError {
            positives,
            negatives,
        } => {
            let mut expected: Vec<&str> = positives.iter().filter_map(|r| rule_name(*r)).collect();
            expected.sort();
            expected.dedup();
            // The end of a line also ends the file.
            if expected.contains(&"the end of the line") {
                expected.retain(|e| *e != "end of file");
            }
            // "an expression" covers the names, numbers and strings it starts with.
            if expected.contains(&"an expression") {
                expected
                    .retain(|e| !matches!(*e, "a name" | "a number" | "a string in double quotes"));
            }
            let mut unexpected: Vec<&str> =
                negatives.iter().filter_map(|r| rule_name(*r)).collect();
            unexpected.dedup();
            let msg = if !expected.is_empty() {
                format!("expected {}", join_or(&expected))
            } else if !unexpected.is_empty() {
                format!("unexpected {}", join_or(&unexpected))
            } else {
                "unexpected input".to_string()
            };
            (msg, "here".to_string())
        }
        ErrorVariant::CustomError { message } => (message.clone(), "here".to_string()),
    };
    let found = text
        .get(start..)
        .map(|rest| rest.trim_start_matches([' ', '\t']))
        .map(|rest| {
            if rest.is_empty() {
                "the end of the file".to_string()
            } else if rest.starts_with(['\n', '\r']) {
                "the end of the line".to_string()
            } else {
                let t: String = rest
                    .split_whitespace()
                    .next()
                    .unwrap_or("")
                    .chars()
                    .take(20)
                    .collect();
                format!("`{t}`")
            }
        });
    let message = match found {
        Some(t) => format!("{message}, found {t}"),
        None => message,
    };
    // At least one character wide, ending on a character boundary.
    let mut width = if end > start { end } else { start + 1 };
    while width < text.len() && !text.is_char_boundary(width) {
        width += 1;
    }
    let width = width.min(text.len().max(start));
    Diagnostic::new(Code::Syntax, Span::new(file, start, width), message)
        .label(label)
        .help("see the language reference in grammar/README.md")
}

fn join_or(items: &[&str]) -> String {
    // "the end of the line" reads best last.
    let mut items: Vec<&str> = items.to_vec();
    if let Some(k) = items.iter().position(|i| *i == "the end of the line") {
        let e = items.remove(k);
        items.push(e);
    }
    let items = items.as_slice();
    match items {
        [] => String::new(),
        [a] => a.to_string(),
        [init @ .., last] => format!("{} or {}", init.join(", "), last),
    }
}

struct Lower {
    file: FileId,
    /// Where the text being lowered starts in the file.
    base: std::cell::Cell<usize>,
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
            | kw_type
            | kw_component
            | kw_let
            | kw_place
            | kw_as
            | kw_for
            | kw_in
            | kw_group
            | kw_switch
            | kw_sensor
            | kw_network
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

fn inner(p: Pair<'_, Rule>) -> impl Iterator<Item = Pair<'_, Rule>> {
    p.into_inner().filter(|p| !is_keyword(p.as_rule()))
}

impl Lower {
    fn new(file: FileId) -> Lower {
        Lower {
            file,
            base: Default::default(),
            errors: Default::default(),
            checked: Default::default(),
        }
    }

    /// The expressions refused while lowering, if any.
    fn finish(self) -> Result<(), Vec<Diagnostic>> {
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

    fn item(&self, p: Pair<'_, Rule>) -> Item {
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
            Rule::network => Stmt::Network(self.named(p)),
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

    fn path(&self, p: Pair<'_, Rule>) -> Path {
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

    fn expr(&self, p: Pair<'_, Rule>) -> Expr {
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

    fn pratt(&self, pairs: Pairs<'_, Rule>, pratt: &PrattParser<Rule>) -> Expr {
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

    fn primary(&self, p: Pair<'_, Rule>) -> Expr {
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

fn unescape(s: &str) -> String {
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

#[cfg(test)]
mod tests {
    use super::{item_ends, parse_in_chunks};
    use crate::syntax::FileId;

    /// Parsing in chunks cut at every separator that allows it reads the
    /// same items, and reports the same errors, as parsing the whole text
    /// at once: on every shipped and bad scene, and on text made to cut
    /// in the awkward places (a clause's list continued past a newline
    /// after its comma, comments, strings, `\r\n`, continued lines, an
    /// error after the first chunk).
    #[test]
    fn parsing_in_chunks_is_parsing_the_whole_text() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut texts = vec![];
        for dir in ["scenes", "tests/bad"] {
            let mut files: Vec<_> = std::fs::read_dir(root.join(dir))
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|x| x == "dmp"))
                .collect();
            files.sort();
            texts.extend(files.iter().map(|f| std::fs::read_to_string(f).unwrap()));
        }
        let awkward = "scene s { dimension 2; timestep 1 us; steps 10 }\r\n\
            type b { mass 1 kg }; type c { mass 2 kg }\n\n\n\
            line a { from (0 um, 0 um); to (1 um, 0 um); count 3; type b }\n\
            bond harmonic between a[0], // a comment after the comma\n\
            \n a[1] { k 1 N/m }\n\
            bond harmonic between a[1],\n a[2] { k 1 N/m } /* a ; \n comment */\n\
            param q = 1 um + \\\n 2 um; param r = \"x;\\\"y\"\n";
        assert!(parse_in_chunks(awkward, FileId(0), 1).is_ok());
        texts.push(awkward.into());
        texts.push(format!(
            "{awkward}param = 1\nparam t = 1 +\n{awkward}bond 2\n"
        ));
        texts.push(format!(
            "{awkward}bond harmonic between a[0],\n\nparam z = 1 um\n"
        ));
        for text in &texts {
            let whole = parse_in_chunks(text, FileId(0), usize::MAX);
            let cut = parse_in_chunks(text, FileId(0), 1);
            assert_eq!(format!("{whole:?}"), format!("{cut:?}"), "{text}");
        }
    }

    #[test]
    fn items_end_at_top_level_separators_only() {
        // Separators inside braces, strings (with an escaped quote) and
        // comments, and a continued line, end nothing.
        let text = "a { b; c\n d }\nimport \"x\\\";y\"; e \\\n f // g; h\n/* i;\n */ j\n";
        let at: Vec<&str> = item_ends(text).into_iter().map(|i| &text[i..=i]).collect();
        let ends: Vec<usize> = item_ends(text);
        // After `d }`, after the string, at the end of the continued line
        // (past its comment), and after `j` (past the block comment).
        assert_eq!(at, vec!["\n", ";", "\n", "\n"], "{ends:?}");
        assert!(text[ends[2]..].starts_with("\n/*"));
        assert_eq!(&text[ends[0] - 1..ends[0]], "}");
        assert_eq!(&text[ends[1] - 1..ends[1]], "\"");
    }
}
