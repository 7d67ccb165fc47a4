//! `runs.jsonl`: the durable log of finished runs, appended and flushed
//! run by run, and read back by `--resume`.

use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::{EnsembleError, RunResult};
use crate::provenance::Provenance;

/// A row of a durable log: what made it, and its index.
pub(super) trait Row: Serialize + DeserializeOwned {
    /// What it was made from.
    fn provenance(&self) -> &Provenance;
    /// Its index (a run's, an episode's).
    fn index(&self) -> u64;
}

impl Row for RunResult {
    fn provenance(&self) -> &Provenance {
        &self.provenance
    }
    fn index(&self) -> u64 {
        self.run
    }
}

/// What `--resume` made of the log.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Resumed {
    /// Rows kept.
    pub kept: usize,
    /// 1-based lines that could not be read (not UTF-8, not a row, cut
    /// short) or do not fit this ensemble (a run index beyond it, another
    /// population, a fingerprint of another size): redone, and dropped from
    /// the log.
    pub redone_lines: Vec<usize>,
}

impl Resumed {
    /// One line for the user, if anything was redone.
    pub fn note(&self) -> Option<String> {
        (!self.redone_lines.is_empty()).then(|| {
            format!(
                "{} row{} of runs.jsonl could not be used and {} redone (line{} {}); {} kept",
                self.redone_lines.len(),
                if self.redone_lines.len() == 1 {
                    ""
                } else {
                    "s"
                },
                if self.redone_lines.len() == 1 {
                    "is"
                } else {
                    "are"
                },
                if self.redone_lines.len() == 1 {
                    ""
                } else {
                    "s"
                },
                lines(&self.redone_lines),
                self.kept
            )
        })
    }
}

/// `3, 9, 17` (the first ten, then how many more).
fn lines(ls: &[usize]) -> String {
    let mut s: Vec<String> = ls.iter().take(10).map(|l| l.to_string()).collect();
    if ls.len() > 10 {
        s.push(format!("and {} more", ls.len() - 10));
    }
    s.join(", ")
}

/// Read the log for `--resume`: the rows of this ensemble by run index, and
/// what was dropped. Rows of another provenance refuse the whole log; rows
/// that cannot be read or do not fit are redone. The log is rewritten with
/// the kept rows only, so that the next row starts on a line of its own and
/// the dropped ones are not met again.
pub(super) fn read_log<T: Row>(
    path: &Path,
    now: &Provenance,
    fits: impl Fn(&T) -> bool,
    needed: usize,
) -> Result<(Vec<Option<T>>, Resumed), EnsembleError> {
    let mut done: Vec<Option<T>> = (0..needed).map(|_| None).collect();
    let mut resumed = Resumed::default();
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((done, resumed)),
        Err(e) => return Err(crate::io::atomic::at(path, e).into()),
    };
    let mut kept_lines: Vec<&[u8]> = Vec::new();
    let mut foreign: Vec<usize> = Vec::new();
    let mut why = None;
    let mut segments = bytes.split(|&b| b == b'\n').peekable();
    let mut line = 0;
    while let Some(seg) = segments.next() {
        line += 1;
        // The text after the last newline: empty, or a row cut short.
        let last = segments.peek().is_none();
        if seg.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        let row = (!last)
            .then(|| std::str::from_utf8(seg).ok())
            .flatten()
            .and_then(|t| serde_json::from_str::<T>(t).ok());
        let Some(r) = row else {
            resumed.redone_lines.push(line);
            continue;
        };
        if let Some(d) = now.difference(r.provenance()) {
            foreign.push(line);
            why.get_or_insert(d);
            continue;
        }
        let k = r.index() as usize;
        if k < needed && fits(&r) {
            // A later row of the same run (a validation run redone with a
            // new network) replaces the earlier.
            done[k] = Some(r);
            kept_lines.push(seg);
        } else {
            resumed.redone_lines.push(line);
        }
    }
    if !foreign.is_empty() {
        return Err(EnsembleError::Foreign {
            log: path.to_path_buf(),
            why: format!(
                "{} row{} (line{} {}) {}; run without --resume to start over, or choose another --out",
                foreign.len(),
                if foreign.len() == 1 { "" } else { "s" },
                if foreign.len() == 1 { "" } else { "s" },
                lines(&foreign),
                why.unwrap_or_default()
                    .replacen("it was", if foreign.len() == 1 { "was" } else { "were" }, 1)
                    .replacen("it records", if foreign.len() == 1 { "records" } else { "record" }, 1)
            ),
        });
    }
    resumed.kept = done.iter().filter(|d| d.is_some()).count();
    if !resumed.redone_lines.is_empty() {
        let mut text = Vec::with_capacity(bytes.len());
        for l in kept_lines {
            text.extend_from_slice(l);
            text.push(b'\n');
        }
        crate::io::atomic::write(path, &text)?;
    }
    Ok((done, resumed))
}

/// The durable log of finished runs, shared by the workers.
pub(super) struct Log {
    pub file: Mutex<(std::fs::File, usize)>,
    pub total: usize,
}

impl Log {
    /// Open `path` to append to, holding `kept` rows of the `total` to come.
    pub fn open(path: &Path, kept: usize, total: usize) -> Result<Log, EnsembleError> {
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| crate::io::atomic::at(path, e))?;
        Ok(Log {
            file: Mutex::new((file, kept)),
            total,
        })
    }

    /// Rows in the log.
    pub fn logged(&self) -> usize {
        self.file.lock().map_or(0, |g| g.1)
    }

    pub fn append<T: Serialize>(
        &self,
        r: &T,
        progress: &(impl Fn(usize, usize) + Sync),
    ) -> std::io::Result<()> {
        let mut line = serde_json::to_string(r).map_err(std::io::Error::other)?;
        line.push('\n');
        let mut guard = self
            .file
            .lock()
            .expect("no thread panics while holding the log");
        guard.0.write_all(line.as_bytes())?;
        guard.0.sync_data()?;
        guard.1 += 1;
        progress(guard.1, self.total);
        Ok(())
    }
}
