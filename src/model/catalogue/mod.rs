//! The model's diagnostics, one function per kind.
//!
//! Every problem the model finds in a scene is built here: each function
//! takes the parts that vary (the span, the key, the names, the values
//! found) and returns the [`Diagnostic`] with its code, message, label and
//! help. Readers decide *that* something is wrong; this module decides how
//! it is said, so two readers that find the same kind of problem say it the
//! same way. The texts are what the bad-scene corpus (`tests/bad/*.report`)
//! asserts, byte for byte.
//!
//! # Adding a diagnostic
//!
//! 1. Look for a function here that already says it (an unknown name, a
//!    missing property, a value out of range …) and call it. Otherwise add
//!    one, in the section of its [`Code`], with a doc comment saying when it
//!    is raised; take the varying parts as arguments and keep the text in
//!    the function.
//! 2. If no existing [`Code`] fits, add a variant to `Code` in
//!    `src/diagnostics.rs` with its namespaced string in `Code::as_str`
//!    (existing codes never change: the corpus asserts them).
//! 3. Add a bad scene to `tests/bad/` that raises it, and write its
//!    expected report with `DMP_BLESS=1 cargo test --release --test corpus`;
//!    read the `.report` before committing it.

mod drives;
mod experiments;
mod interactions;
mod learning;
mod methods;
mod names;
mod networks;
mod outcomes;
mod placement;
mod properties;
mod scene;
mod selections;
pub mod trained;
mod transitions;
mod values;

pub(in crate::model) use drives::*;
pub(in crate::model) use experiments::*;
pub(in crate::model) use interactions::*;
pub(in crate::model) use learning::*;
pub(in crate::model) use methods::*;
pub(in crate::model) use names::*;
pub(in crate::model) use networks::*;
pub(in crate::model) use outcomes::*;
pub(in crate::model) use placement::*;
pub(in crate::model) use properties::*;
pub(in crate::model) use scene::*;
pub(in crate::model) use selections::*;
pub(in crate::model) use trained::*;
pub(in crate::model) use transitions::*;
pub(in crate::model) use values::*;
