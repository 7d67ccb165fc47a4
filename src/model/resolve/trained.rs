//! `trained "…"` in a `network`: the file of its trained weights, resolved
//! against the folder of the file that names it. The file is not read here
//! (a model is built once per run of an ensemble, which writes such files):
//! `crate::io::network::scene_networks` reads and checks it for `dmp run`
//! and `dmp check`.

use std::path::Path;

use crate::syntax::ast;

use super::super::build::Builder;
use super::super::catalogue;
use super::super::types::TrainedFile;

impl<'a> Builder<'a> {
    /// The network's trained file from its `trained` clauses: none, or the
    /// first; a second clause and an empty path are errors.
    pub(in crate::model) fn trained_file(
        &mut self,
        clauses: &[ast::Trained],
    ) -> Option<TrainedFile> {
        let first = clauses.first()?;
        for again in &clauses[1..] {
            self.error(catalogue::duplicate_property(
                again.span, "trained", "network", first.span,
            ));
        }
        if first.path.trim().is_empty() {
            self.error(catalogue::trained_empty(first.path_span));
            return None;
        }
        let file = self.sources.get(first.path_span.file);
        let dir = |p: &Path| p.parent().map(Path::to_path_buf).unwrap_or_default();
        Some(TrainedFile {
            written: first.path.clone(),
            path: dir(&file.path).join(&first.path),
            shown: dir(Path::new(&file.name))
                .join(&first.path)
                .display()
                .to_string(),
            span: first.path_span,
        })
    }
}
