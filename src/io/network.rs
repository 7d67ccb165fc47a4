//! Trained networks on disk (`network.json`), and the files a scene names
//! for its networks (`trained "…"`).

use std::path::Path;

use crate::diagnostics::Diagnostic;
use crate::model::{trained_diagnostics as diag, Model, SceneSource, TrainedFile};
use crate::neural::Trained;

/// A network file is small (the sorter's: 20 kB); anything past this is
/// not one, and is refused before it is read.
const MAX_NETWORK_BYTES: u64 = 256 << 20;

/// Write a network as JSON, atomically.
pub fn save(trained: &Trained, path: &Path) -> std::io::Result<()> {
    let json = trained.to_json().map_err(std::io::Error::other)?;
    super::atomic::write(path, &json)
}

/// Read a network written by [`save`]; a file that is not a consistent
/// network is `InvalidData`, one that is not a regular file (a folder, a
/// FIFO that could block) or is too large is `InvalidInput`.
pub fn load(path: &Path) -> std::io::Result<Trained> {
    use std::io::{Error, ErrorKind};
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a FIFO, socket or device)"
        };
        return Err(Error::new(ErrorKind::InvalidInput, format!("it is {what}")));
    }
    if meta.len() > MAX_NETWORK_BYTES {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!(
                "it is {} bytes long; a network file is at most {MAX_NETWORK_BYTES}",
                meta.len()
            ),
        ));
    }
    let bytes = std::fs::read(path)?;
    Trained::from_json(&bytes).map_err(|e| Error::new(ErrorKind::InvalidData, e))
}

/// The trained networks the scene names (`network NAME { … trained "…" }`),
/// read and checked, in the order of the model's networks; the networks
/// named in `except` (given with `--network`) are skipped. A file that
/// cannot be read, is not a network, holds another network or another
/// architecture, or was trained on another scene (its `scene_hash` is not
/// [`SceneSource::hash`], the overrides included) is a diagnostic at the
/// clause, saying how to regenerate it; there is no fall-back.
pub fn scene_networks(
    src: &SceneSource,
    model: &Model,
    except: &[String],
) -> Result<Vec<Trained>, Vec<Diagnostic>> {
    let mut found = Vec::new();
    let mut errors = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for (i, net) in model.networks.iter().enumerate() {
        let Some(file) = &net.trained else {
            continue;
        };
        // The copies of an `each` network share one file, read once.
        let family = net.family();
        if except.iter().any(|e| e == family) || seen.contains(&family) {
            continue;
        }
        seen.push(family);
        let cmd = regenerate(src, model, i, file);
        let cmd = cmd.as_deref();
        let t = match load(&file.path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::InvalidData => {
                errors.push(diag::trained_invalid(file, family, &e.to_string(), cmd));
                continue;
            }
            Err(e) => {
                let why = match e.kind() {
                    std::io::ErrorKind::NotFound => "no such file".to_string(),
                    std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
                    _ => e.to_string(),
                };
                errors.push(diag::trained_unreadable(file, family, &why, cmd));
                continue;
            }
        };
        if t.name != family {
            errors.push(diag::trained_other_network(file, family, &t.name, cmd));
            continue;
        }
        let hash = src.hash();
        if t.scene_hash != hash {
            let overrides = src.override_texts();
            let list = |o: &[String]| match o {
                [] => "no `--set` overrides".to_string(),
                o => format!("`--set {}`", o.join(" --set ")),
            };
            let how = match &t.provenance {
                Some(p) if p.overrides != overrides => format!(
                    "it was trained with {}, and this scene is read with {}",
                    list(&p.overrides),
                    list(&overrides)
                ),
                _ => format!(
                    "it records the scene hash {}, and the scene hashes to {hash} (a file of the scene changed since it was trained)",
                    t.scene_hash
                ),
            };
            errors.push(diag::trained_other_scene(file, family, &how, cmd));
            continue;
        }
        let shape = t
            .mlp
            .sizes
            .iter()
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
            .join("-");
        if shape != net.shape() {
            errors.push(diag::trained_other_shape(
                file,
                family,
                &shape,
                &net.shape(),
                cmd,
            ));
            continue;
        }
        found.push(t);
    }
    if errors.is_empty() {
        Ok(found)
    } else {
        Err(errors)
    }
}

/// The commands that write `file` anew, one a line, when the scene's
/// experiment (the first, the one `dmp ensemble` runs) trains network
/// `index`: the ensemble of the scene with its overrides, then its
/// `network.json` (or a policy's `policy.json`) copied over.
fn regenerate(
    src: &SceneSource,
    model: &Model,
    index: usize,
    file: &TrainedFile,
) -> Option<String> {
    // The experiment `dmp ensemble` runs: the supervised one, or else the
    // reinforcement-learning one, whose policy is `policy.json`.
    let (network, made) = match (model.experiments.first(), model.learning.first()) {
        (Some(x), _) => (x.network, "network.json"),
        (None, Some(l)) => (l.network, "policy.json"),
        (None, None) => return None,
    };
    if network as usize != index {
        return None;
    }
    let scene = &src.sources.files().first()?.name;
    let stem = Path::new(scene)
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let out = format!("out/retrain/{stem}");
    let sets: String = src
        .override_texts()
        .iter()
        .map(|s| format!(" --set {}", quote(s)))
        .collect();
    Some(format!(
        "  dmp ensemble {}{sets} --out {}\n  cp {}/{made} {}",
        quote(scene),
        quote(&out),
        quote(&out),
        quote(&file.shown)
    ))
}

/// A word as a POSIX shell reads it: as it is when it holds only safe
/// characters, else in single quotes.
fn quote(s: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "_-./=+:,@%".contains(c);
    if !s.is_empty() && s.chars().all(safe) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::quote;

    #[test]
    fn words_are_quoted_for_the_shell_only_when_needed() {
        assert_eq!(quote("scenes/sorter_case1.dmp"), "scenes/sorter_case1.dmp");
        assert_eq!(quote("d_cell=28um"), "d_cell=28um");
        assert_eq!(quote("d_cell=28 um"), "'d_cell=28 um'");
        assert_eq!(quote("it's"), r"'it'\''s'");
        assert_eq!(quote(""), "''");
    }
}
