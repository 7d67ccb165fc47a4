//! Trained networks: the `trained "…"` clause of a network, and the file
//! it names.
//!
//! The clause's own errors are found while building the model. The file is
//! read above the model (`crate::io::network::scene_networks`, for `dmp run`
//! and `dmp check`), so the diagnostics of a file that cannot be used are
//! public: each points at the clause's string and says how to regenerate the
//! file, with the `dmp ensemble` command when an experiment of the scene
//! trains that network, or to run without it (`--untrained`).

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::Span;

use super::super::types::TrainedFile;

// ---------------------------------------------------------------------
// The clause (found while building).
// ---------------------------------------------------------------------

/// `trained ""`: the clause names no file.
pub(in crate::model) fn trained_empty(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "`trained` needs the name of a file",
    )
    .label("no file named")
    .help("write the network's file relative to this scene file, e.g. `trained \"scene.network.json\"`, or remove the clause")
}

// ---------------------------------------------------------------------
// The file (found where it is read, by `dmp run` and `dmp check`).
// ---------------------------------------------------------------------

/// How to get a usable file: `regenerate` is the shell commands that write
/// it (`dmp ensemble`, then a copy), one a line, when an experiment of the
/// scene trains `network`. The commands stand on lines of their own, so
/// that they are not wrapped and can be copied.
fn fix(network: &str, regenerate: Option<&str>) -> String {
    match regenerate {
        Some(cmds) => format!(
            "regenerate it by running the scene's experiment (minutes):\n{cmds}\nor pass `--untrained` to use no trained network"
        ),
        None => format!(
            "no experiment of this scene trains `{network}`, so `dmp ensemble` cannot write this file: name a file trained for this scene, or pass `--untrained` to use no trained network"
        ),
    }
}

/// The file the clause names cannot be read (`why`: no such file,
/// permission denied, a folder …).
pub fn trained_unreadable(
    file: &TrainedFile,
    network: &str,
    why: &str,
    regenerate: Option<&str>,
) -> Diagnostic {
    Diagnostic::new(
        Code::NetworkFile,
        file.span,
        format!("cannot read the trained network `{}`: {why}", file.shown),
    )
    .label(format!("the trained weights of `{network}`"))
    .help(fix(network, regenerate))
}

/// The file is not a trained network dmp can read (not JSON, a field
/// missing, weights that do not fit their layers): `why`.
pub fn trained_invalid(
    file: &TrainedFile,
    network: &str,
    why: &str,
    regenerate: Option<&str>,
) -> Diagnostic {
    Diagnostic::new(
        Code::NetworkFile,
        file.span,
        format!("`{}` is not a trained network: {why}", file.shown),
    )
    .label(format!("the trained weights of `{network}`"))
    .help(fix(network, regenerate))
}

/// The file holds the network `found`, not the `network` whose clause names
/// it.
pub fn trained_other_network(
    file: &TrainedFile,
    network: &str,
    found: &str,
    regenerate: Option<&str>,
) -> Diagnostic {
    Diagnostic::new(
        Code::NetworkMismatch,
        file.span,
        format!(
            "`{}` holds the trained network `{found}`, not `{network}`",
            file.shown
        ),
    )
    .label(format!("named for `{network}`"))
    .help(fix(network, regenerate))
}

/// The file's layers (`found`, e.g. `165-4-1`) are not the network's
/// (`shape`).
pub fn trained_other_shape(
    file: &TrainedFile,
    network: &str,
    found: &str,
    shape: &str,
    regenerate: Option<&str>,
) -> Diagnostic {
    Diagnostic::new(
        Code::NetworkMismatch,
        file.span,
        format!(
            "`{}` has layers {found}, but network `{network}` has {shape}",
            file.shown
        ),
    )
    .label(format!("named for `{network}`"))
    .help(fix(network, regenerate))
}

/// The file was trained on another scene: its recorded scene hash is not
/// the scene's; `how` says in what (other files, other `--set` overrides).
pub fn trained_other_scene(
    file: &TrainedFile,
    network: &str,
    how: &str,
    regenerate: Option<&str>,
) -> Diagnostic {
    Diagnostic::new(
        Code::NetworkMismatch,
        file.span,
        format!(
            "`{}` was trained on another version of this scene: {how}",
            file.shown
        ),
    )
    .label(format!("the trained weights of `{network}`"))
    .help(fix(network, regenerate))
}
