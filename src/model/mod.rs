//! The typed model and its builder.
//!
//! [`load`] reads a scene file and everything it imports into a
//! [`SceneSource`]; [`SceneSource::build`] turns it into a [`Model`] for one
//! [`Realization`]. Building is cheap, so an ensemble builds one model per
//! run from the same source.

mod build;
mod catalogue;
mod eval;
mod generators;
mod geometry;
mod groups;
mod params;
mod placement;
mod props;
mod readers;
mod resolve;
mod scene;
mod select;
mod types;
mod value;

use std::path::{Path, PathBuf};

use crate::diagnostics::{Diagnostic, Sources};
use crate::syntax::{self, ast, FileId, Span};

pub use crate::limit::{MAX_COMPONENT_DEPTH, MAX_ITERATIONS, MAX_PARTICLES, MAX_STEPS};
/// The diagnostics of a network's `trained "…"` file, raised where the file
/// is read ([`crate::io::network::scene_networks`]).
pub use catalogue::trained as trained_diagnostics;
pub use geometry::Transform;
pub use params::fnv1a;
pub use types::*;
pub use value::Value;

/// A scene's parsed files, ready to build.
#[derive(Debug, Clone)]
pub struct SceneSource {
    /// Text of every file read.
    pub sources: Sources,
    /// Parsed files, parallel to `sources`.
    files: Vec<Option<ast::File>>,
    /// File ids in the order their items are taken: each import before the
    /// file that imports it, every file once.
    order: Vec<FileId>,
    /// `--set NAME=VALUE` overrides, parsed.
    overrides: Vec<(ast::Ident, ast::Expr)>,
}

/// Why a scene could not be loaded.
#[derive(Debug)]
pub enum LoadError {
    /// The top-level file could not be read (an I/O error, exit code 2).
    Io(PathBuf, std::io::Error),
    /// The scene has errors; they are reported against `SceneSource::sources`.
    Invalid(Box<SceneSource>, Vec<Diagnostic>),
}

/// Read a scene file's text: a regular file (a FIFO or a device could block
/// or never end), at most [`crate::limit::MAX_SOURCE_BYTES`] long, in UTF-8.
fn read_source(path: &Path) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind};
    // `metadata` follows symbolic links and opens nothing, so a FIFO is
    // refused before a read could block on it.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a FIFO, socket or device)"
        };
        return Err(Error::new(ErrorKind::InvalidInput, format!("it is {what}")));
    }
    if meta.len() > crate::limit::MAX_SOURCE_BYTES {
        return Err(Error::new(
            ErrorKind::FileTooLarge,
            format!(
                "it is {} bytes long; a scene file is at most {} bytes",
                meta.len(),
                crate::limit::MAX_SOURCE_BYTES
            ),
        ));
    }
    std::fs::read_to_string(path)
}

/// Read a scene file and its imports.
pub fn load(path: &Path) -> Result<SceneSource, LoadError> {
    let text = read_source(path).map_err(|e| LoadError::Io(path.to_path_buf(), e))?;
    let mut src = SceneSource {
        sources: Sources::new(),
        files: vec![],
        order: vec![],
        overrides: vec![],
    };
    let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    let id = src.sources.add(canonical, path.display().to_string(), text);
    src.files.push(None);
    let mut errors = Vec::new();
    src.read(id, &mut vec![id], &mut errors);
    if errors.is_empty() {
        Ok(src)
    } else {
        Err(LoadError::Invalid(Box::new(src), errors))
    }
}

/// Parse a scene from text (for tests and the library API); imports are
/// resolved relative to the working directory.
pub fn load_str(
    name: &str,
    text: &str,
) -> Result<SceneSource, Box<(SceneSource, Vec<Diagnostic>)>> {
    load_text(name, text, None)
}

/// A scene whose files are built into the binary (`include_str!`), as
/// `dmp bench` carries the scenes it times: `path` is the top file's path
/// as in the repository (`scenes/sorter_case1.dmp`), and `files` every
/// file it may import, by the same kind of path. An import resolves as on
/// disk (against the folder of the file that imports it) but to the text
/// in `files`, never to a file of the working directory, so the scene is
/// the same text wherever the command runs; an import not in `files` is
/// `dmp::import::missing`.
pub fn load_builtin(
    path: &str,
    text: &str,
    files: &[(&str, &str)],
) -> Result<SceneSource, Box<(SceneSource, Vec<Diagnostic>)>> {
    load_text(path, text, Some(files))
}

/// A scene from the text of its top file, named `name`; its imports read
/// from disk, or from `files` only when given.
fn load_text(
    name: &str,
    text: &str,
    files: Option<&[(&str, &str)]>,
) -> Result<SceneSource, Box<(SceneSource, Vec<Diagnostic>)>> {
    let mut src = SceneSource {
        sources: Sources::new(),
        files: vec![],
        order: vec![],
        overrides: vec![],
    };
    let id = src.sources.add(PathBuf::from(name), name.to_string(), text);
    src.files.push(None);
    let mut errors = Vec::new();
    src.read_from(id, &mut vec![id], &mut errors, files);
    if errors.is_empty() {
        Ok(src)
    } else {
        Err(Box::new((src, errors)))
    }
}

/// A relative path with its `.` and `dir/..` steps taken out
/// (`scenes/./include/../x.dmp` is `scenes/x.dmp`), to compare the paths of
/// built-in files, which have no file system to canonicalize them.
fn normalize(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if out.file_name().is_some() => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

impl SceneSource {
    fn read(&mut self, id: FileId, stack: &mut Vec<FileId>, errors: &mut Vec<Diagnostic>) {
        self.read_from(id, stack, errors, None);
    }

    /// Read file `id`'s imports, recursively: from disk, or with `builtin`
    /// from those texts alone ([`load_builtin`]).
    fn read_from(
        &mut self,
        id: FileId,
        stack: &mut Vec<FileId>,
        errors: &mut Vec<Diagnostic>,
        builtin: Option<&[(&str, &str)]>,
    ) {
        let text = self.sources.get(id).text.clone();
        let file = match syntax::parse(&text, id) {
            Ok(f) => f,
            Err(d) => {
                errors.extend(d);
                return;
            }
        };
        let dir = self
            .sources
            .get(id)
            .path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        for item in &file.items {
            let ast::Item::Import(imp) = item else {
                continue;
            };
            let target = dir.join(&imp.path);
            // A built-in file is known by its path alone: a file of the same
            // path on disk must not stand in for it.
            let canonical = if builtin.is_some() {
                normalize(&target)
            } else {
                target.canonicalize().unwrap_or_else(|_| target.clone())
            };
            if let Some(existing) = self.sources.find(&canonical) {
                if stack.contains(&existing) {
                    let chain: Vec<String> = stack
                        .iter()
                        .map(|f| self.sources.get(*f).name.clone())
                        .chain(std::iter::once(imp.path.clone()))
                        .collect();
                    errors.push(catalogue::import_cycle(imp.span, &chain.join(" → ")));
                }
                // Already read: its items are taken once.
                continue;
            }
            let read = match builtin {
                Some(files) => files
                    .iter()
                    .find(|(p, _)| normalize(Path::new(p)) == canonical)
                    .map(|(_, t)| t.to_string())
                    .ok_or_else(|| std::io::Error::other("it is not a file built into dmp")),
                None => read_source(&target),
            };
            let text = match read {
                Ok(t) => t,
                Err(e) => {
                    let why = match e.kind() {
                        std::io::ErrorKind::NotFound => "no such file".to_string(),
                        std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
                        std::io::ErrorKind::InvalidData => "it is not UTF-8 text".to_string(),
                        // Not a regular file, or too large: the message says which.
                        _ => e.to_string(),
                    };
                    errors.push(catalogue::import_missing(imp.span, &imp.path, &why));
                    continue;
                }
            };
            let name = self.sources.get(id).name.clone();
            let shown = Path::new(&name)
                .parent()
                .map(|p| p.join(&imp.path).display().to_string())
                .unwrap_or_else(|| imp.path.clone());
            let child = self.sources.add(canonical, shown, text);
            self.files.push(None);
            stack.push(child);
            self.read_from(child, stack, errors, builtin);
            stack.pop();
        }
        self.files[id.0 as usize] = Some(file);
        self.order.push(id);
    }

    /// Override parameters: `(name, expression text)` pairs, as `--set` gives
    /// them. Each text is parsed as an expression.
    pub fn set_overrides(&mut self, sets: &[(String, String)]) -> Result<(), Vec<Diagnostic>> {
        let mut errors = Vec::new();
        self.overrides.clear();
        for (name, value) in sets {
            let label = format!("--set {name}");
            let id = self
                .sources
                .add(PathBuf::from(&label), label.clone(), value.clone());
            self.files.push(None);
            match syntax::parse_expr(value, id) {
                Ok(expr) => self.overrides.push((
                    ast::Ident {
                        name: name.clone(),
                        span: Span::new(id, 0, value.len()),
                    },
                    expr,
                )),
                Err(d) => errors.push(d),
            }
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }

    /// The name the scene's own file was given by (its path as typed, or
    /// `<stdin>`).
    pub fn root_name(&self) -> &str {
        // Imports come before the files that import them: the root is last.
        self.order
            .last()
            .map_or("", |&id| self.sources.get(id).name.as_str())
    }

    /// The `--set` overrides as given, `NAME=VALUE`.
    pub fn override_texts(&self) -> Vec<String> {
        self.overrides
            .iter()
            .map(|(n, e)| format!("{}={}", n.name, self.sources.get(e.span.file).text))
            .collect()
    }

    /// A hash of every file's text, in load order, and of the overrides.
    ///
    /// The bytes of every `trained "…"` clause (from `trained` to the
    /// closing quote, as the parsed files' spans give them, and the whole
    /// line when the clause stands alone on one) are left out: a network
    /// records the hash of the scene it was trained on, and naming its file
    /// in that scene must not change the hash. So a scene hashes the same
    /// with the clause and without it, and the file a clause names may be
    /// moved or renamed without retraining; the text of a file that has no
    /// clause is hashed whole, as before clauses existed.
    pub fn hash(&self) -> String {
        let mut bytes = Vec::new();
        for id in &self.order {
            let text = self.sources.get(*id).text.as_bytes();
            let mut at = 0;
            if let Some(file) = &self.files[id.0 as usize] {
                for t in file.trained_clauses() {
                    let (start, end) = own_line(text, t.span.start as usize, t.span.end as usize);
                    if start >= at && end <= text.len() {
                        bytes.extend_from_slice(&text[at..start]);
                        at = end;
                    }
                }
            }
            bytes.extend_from_slice(&text[at..]);
            bytes.push(0);
        }
        for (n, e) in &self.overrides {
            bytes.extend_from_slice(n.name.as_bytes());
            bytes.extend_from_slice(format!("{e:?}").as_bytes());
        }
        format!("{:016x}", fnv1a(&bytes))
    }

    /// Build the model of one realization.
    pub fn build(&self, realization: &Realization) -> Result<Model, Vec<Diagnostic>> {
        let items: Vec<&ast::Item> = self
            .order
            .iter()
            .filter_map(|id| self.files[id.0 as usize].as_ref())
            .flat_map(|f| f.items.iter())
            .collect();
        let b = build::Builder::new(&self.sources, realization.clone());
        let mut model = b.build(&items, &self.overrides)?;
        model.scene.hash = self.hash();
        Ok(model)
    }

    /// The nominal model: every distribution at its mean.
    pub fn nominal(&self) -> Result<Model, Vec<Diagnostic>> {
        self.build(&Realization::default())
    }
}

/// The bytes `[start, end)` of a clause, widened to its whole line (the
/// indentation before it, the spaces after it and the newline) when
/// nothing else stands on that line: so that a clause written on a line of
/// its own leaves the text as it was without it.
fn own_line(text: &[u8], start: usize, end: usize) -> (usize, usize) {
    let blank = |b: &u8| *b == b' ' || *b == b'\t' || *b == b'\r';
    let line_start = text[..start]
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |k| k + 1);
    if !text[line_start..start].iter().all(blank) {
        return (start, end);
    }
    let rest = &text[end.min(text.len())..];
    match rest.iter().position(|b| !blank(b)) {
        Some(k) if rest[k] == b'\n' => (line_start, end + k + 1),
        None => (line_start, text.len()),
        _ => (start, end),
    }
}
