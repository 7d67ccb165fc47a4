//! Source text → abstract syntax tree.
//!
//! [`parse`] runs the pest grammar in `grammar/dmp.pest` and lowers its pairs into
//! the AST of [`ast`], in which every node carries a [`Span`]. Nothing here knows
//! about units, names or the physics: that is the job of [`crate::model`].

pub mod ast;
mod lower;
mod parse;

pub use crate::limit::{MAX_EXPR_DEPTH, MAX_NESTING};
pub use crate::source::{FileId, Span};
pub use parse::{parse, parse_expr};

pub(crate) use generated::{DmpParser, Rule};

#[allow(missing_docs)]
mod generated {
    /// The pest parser generated from `grammar/dmp.pest`.
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/dmp.pest"]
    pub struct DmpParser;
}
