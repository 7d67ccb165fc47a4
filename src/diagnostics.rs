//! Diagnostics: what went wrong, where, and how to fix it.
//!
//! Every problem found in a scene becomes a [`Diagnostic`] with a namespaced
//! [`Code`], a primary span, a message, a label and usually a help line. A
//! [`Sources`] set owns the text of every file read, so a diagnostic can be
//! rendered by miette with its source line, or printed as one plain line
//! `file:line:col: error[code]: message` for tests and CI logs.

use std::fmt;
use std::sync::Arc;

use miette::{LabeledSpan, NamedSource, SourceCode};

use crate::source::Span;
pub use crate::source::{SourceFile, Sources};

/// The class of a diagnostic. Its [`Code::as_str`] is stable and is what the
/// bad-scene corpus asserts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Code {
    Syntax,
    NestingTooDeep,
    ImportMissing,
    ImportCycle,
    NameUnknown,
    NameDuplicate,
    NameReserved,
    UnitMismatch,
    UnitPower,
    ValueRange,
    ValueKind,
    ValueNonFinite,
    PropertyUnknown,
    PropertyMissing,
    PropertyDuplicate,
    PropertyConflict,
    PropertyArity,
    ParamCycle,
    RandomMisplaced,
    ComponentParamMissing,
    ComponentParamUnknown,
    ComponentRecursion,
    SelectorNotOne,
    GroupEmpty,
    GroupCycle,
    ShapeMismatch,
    SceneMissing,
    Limit,
    NetworkFile,
    NetworkMismatch,
    ExportUnsupported,
}

impl Code {
    /// The namespaced code, e.g. `dmp::unit::mismatch`.
    pub fn as_str(self) -> &'static str {
        match self {
            Code::Syntax => "dmp::syntax",
            Code::NestingTooDeep => "dmp::syntax::nesting",
            Code::ImportMissing => "dmp::import::missing",
            Code::ImportCycle => "dmp::import::cycle",
            Code::NameUnknown => "dmp::name::unknown",
            Code::NameDuplicate => "dmp::name::duplicate",
            Code::NameReserved => "dmp::name::reserved",
            Code::UnitMismatch => "dmp::unit::mismatch",
            Code::UnitPower => "dmp::unit::power",
            Code::ValueRange => "dmp::value::range",
            Code::ValueKind => "dmp::value::kind",
            Code::ValueNonFinite => "dmp::value::nonfinite",
            Code::PropertyUnknown => "dmp::property::unknown",
            Code::PropertyMissing => "dmp::property::missing",
            Code::PropertyDuplicate => "dmp::property::duplicate",
            Code::PropertyConflict => "dmp::property::conflict",
            Code::PropertyArity => "dmp::property::arity",
            Code::ParamCycle => "dmp::param::cycle",
            Code::RandomMisplaced => "dmp::random::misplaced",
            Code::ComponentParamMissing => "dmp::component::missing",
            Code::ComponentParamUnknown => "dmp::component::unknown",
            Code::ComponentRecursion => "dmp::component::recursion",
            Code::SelectorNotOne => "dmp::selector::count",
            Code::GroupEmpty => "dmp::group::empty",
            Code::GroupCycle => "dmp::group::cycle",
            Code::ShapeMismatch => "dmp::shape::mismatch",
            Code::SceneMissing => "dmp::scene::missing",
            Code::Limit => "dmp::limit",
            Code::NetworkFile => "dmp::network::file",
            Code::NetworkMismatch => "dmp::network::mismatch",
            Code::ExportUnsupported => "dmp::export::unsupported",
        }
    }
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One problem in a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// Its class.
    pub code: Code,
    /// One sentence: what is wrong.
    pub message: String,
    /// Where.
    pub span: Span,
    /// Short text under the span.
    pub label: String,
    /// How to fix it.
    pub help: Option<String>,
    /// Secondary locations (rendered when they lie in the same file).
    pub notes: Vec<(Span, String)>,
}

impl Diagnostic {
    /// A diagnostic whose label repeats nothing but points at the span.
    pub fn new(code: Code, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            message: message.into(),
            span,
            label: String::new(),
            help: None,
            notes: Vec::new(),
        }
    }

    /// Set the label under the span.
    pub fn label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = label.into();
        self
    }

    /// Set the help line.
    pub fn help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Add a secondary location.
    pub fn note(mut self, span: Span, text: impl Into<String>) -> Diagnostic {
        self.notes.push((span, text.into()));
        self
    }
}

impl Sources {
    /// `file:line:col: error[code]: message`, one line, for logs and tests.
    pub fn plain(&self, d: &Diagnostic) -> String {
        let (line, col) = self.line_col(d.span.file, d.span.start);
        format!(
            "{}:{}:{}: error[{}]: {}",
            self.get(d.span.file).name,
            line,
            col,
            d.code,
            d.message
        )
    }

    /// A miette report for `d`.
    pub fn report(&self, d: &Diagnostic) -> Rendered {
        let file = self.get(d.span.file);
        Rendered {
            diagnostic: d.clone(),
            source: NamedSource::new(file.name.clone(), file.text.clone()),
        }
    }

    /// Render all diagnostics with miette's graphical handler. `color` chooses
    /// ANSI colours; without them the output is stable and is what the corpus
    /// snapshots hold. Text is wrapped at 100 columns, except in a diagnostic
    /// whose help has several lines: its author laid them out (commands to
    /// copy, one a line), and they are printed as they are.
    pub fn render(&self, diagnostics: &[Diagnostic], color: bool) -> String {
        let theme = if color {
            miette::GraphicalTheme::unicode()
        } else {
            miette::GraphicalTheme::unicode_nocolor()
        };
        let handler = miette::GraphicalReportHandler::new_themed(theme).with_width(100);
        let verbatim = handler.clone().with_wrap_lines(false);
        let mut out = String::new();
        for d in diagnostics {
            let r = self.report(d);
            let laid_out = d.help.as_ref().is_some_and(|h| h.contains('\n'));
            // Writing into a String cannot fail.
            let _ = if laid_out { &verbatim } else { &handler }.render_report(&mut out, &r);
        }
        out
    }
}

/// A diagnostic bound to its source text, ready for miette.
#[derive(Debug)]
pub struct Rendered {
    diagnostic: Diagnostic,
    source: NamedSource<Arc<str>>,
}

impl fmt::Display for Rendered {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.diagnostic.message)
    }
}

impl std::error::Error for Rendered {}

impl miette::Diagnostic for Rendered {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.diagnostic.code))
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.diagnostic
            .help
            .as_ref()
            .map(|h| Box::new(h.as_str()) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn SourceCode> {
        Some(&self.source)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let d = &self.diagnostic;
        let primary = LabeledSpan::new_primary_with_span(
            (!d.label.is_empty()).then(|| d.label.clone()),
            (d.span.start as usize, d.span.len()),
        );
        let notes = d
            .notes
            .iter()
            .filter(|(s, _)| s.file == d.span.file)
            .map(|(s, t)| LabeledSpan::new_with_span(Some(t.clone()), (s.start as usize, s.len())));
        Some(Box::new(std::iter::once(primary).chain(notes)))
    }
}

/// Collects diagnostics while a pass goes on, so that all independent errors
/// of a file are reported together.
#[derive(Debug, Default)]
pub struct Sink {
    diagnostics: Vec<Diagnostic>,
    /// Every push, duplicates included.
    pushed: usize,
}

impl Sink {
    /// Record a diagnostic.
    pub fn push(&mut self, d: Diagnostic) {
        self.pushed += 1;
        // The same problem reached twice (e.g. through two instances of one
        // component) is reported once.
        if !self
            .diagnostics
            .iter()
            .any(|o| o.span == d.span && o.code == d.code && o.message == d.message)
        {
            self.diagnostics.push(d);
        }
    }

    /// Whether anything was recorded.
    pub fn is_empty(&self) -> bool {
        self.diagnostics.is_empty()
    }

    /// How many diagnostics were pushed so far, duplicates included: a
    /// reader compares two counts to know whether it reported anything.
    pub fn pushed(&self) -> usize {
        self.pushed
    }

    /// Number recorded.
    pub fn len(&self) -> usize {
        self.diagnostics.len()
    }

    /// Take everything recorded, sorted by file and position.
    pub fn into_sorted(mut self) -> Vec<Diagnostic> {
        self.diagnostics
            .sort_by_key(|d| (d.span.file.0, d.span.start, d.span.end));
        self.diagnostics
    }
}

/// The closest candidate to `name` by edit distance, if close enough to be a
/// plausible typo.
pub fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    // Edit distance only: a typo changes a few characters; names that merely
    // share a prefix (`k_wall`, `k_cell`) are not typos of each other.
    let lower = name.to_lowercase();
    let len = name.chars().count();
    let allowed = if len < 3 {
        0
    } else {
        (len.div_ceil(3)).clamp(1, 3)
    };
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        if c == name {
            continue;
        }
        // A difference of case alone (distance 0 here) is always a plausible typo.
        // Optimal string alignment: a swap of two letters is one edit.
        let d = strsim::osa_distance(&lower, &c.to_lowercase());
        if d <= allowed && best.is_none_or(|(b, _)| d < b) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// `did you mean `x`?` or a fallback text.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str> + Clone,
    fallback: impl FnOnce() -> String,
) -> String {
    match suggest(name, candidates) {
        Some(s) => format!("did you mean `{s}`?"),
        None => fallback(),
    }
}
