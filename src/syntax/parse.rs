//! Reading a file's text: items parsed in chunks, recovery after an error
//! at the next top-level item, bracket checks, and pest's errors turned
//! into diagnostics.

use pest::Parser;

use super::ast::*;
use super::{DmpParser, FileId, Span};
use crate::diagnostics::{Code, Diagnostic};

use super::Rule;
pub use crate::limit::MAX_NESTING;

use super::lower::{inner, Lower};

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
        body | stmt_body | network_body => "`{`",
        trained | kw_trained => "`trained`",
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
        stop_decided | kw_decided => "`decided`",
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

    /// A word before a value reads as a call of the word on the value; the
    /// other forms of a property's values keep their meaning.
    #[test]
    fn a_word_before_a_value_is_a_call_of_it() {
        use crate::syntax::ast::{Arg, Entry, ExprKind, Item, Stmt};
        let text = "fix f { exclude bonded, types (a, b), (c, d); x a -b; y f(1, 2); z q 2 um }";
        let file = super::parse(text, FileId(0)).expect("parses");
        let Item::Stmt(Stmt::Interaction(i)) = &file.items[0] else {
            panic!("{:?}", file.items[0])
        };
        let props: Vec<_> = i
            .body
            .entries
            .iter()
            .map(|e| match e {
                Entry::Property(p) => p,
                _ => panic!("{e:?}"),
            })
            .collect();
        let kind = |p: usize, k: usize| match &props[p].args[k] {
            Arg::Expr(e) => &e.kind,
            a => panic!("{a:?}"),
        };
        assert_eq!(props[0].args.len(), 3);
        assert!(matches!(kind(0, 0), ExprKind::Path(_)));
        match kind(0, 1) {
            ExprKind::Call { name, args } => {
                assert_eq!(name.name, "types");
                assert_eq!(args.len(), 1);
                assert!(matches!(&args[0].value.kind, ExprKind::Vector(v) if v.len() == 2));
            }
            k => panic!("{k:?}"),
        }
        assert!(matches!(kind(0, 2), ExprKind::Vector(_)));
        assert!(
            matches!(kind(1, 0), ExprKind::Binary { .. }),
            "`a -b` is a difference"
        );
        assert!(matches!(kind(2, 0), ExprKind::Call { args, .. } if args.len() == 2));
        assert!(matches!(kind(3, 0), ExprKind::Call { name, .. } if name.name == "q"));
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
