//! Atomic file writes.
//!
//! Every error names the file it concerns (`PATH: OS error`), so that a
//! caller can report it as it is; and no temporary file outlives a failed
//! or abandoned write.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written under a temporary name, renamed into place by
/// [`AtomicFile::commit`]. Dropped without a commit, the temporary file is
/// removed and the target is left as it was.
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Start writing `target`.
    pub fn create(target: &Path) -> io::Result<AtomicFile> {
        if let Some(dir) = target.parent() {
            if !dir.as_os_str().is_empty() {
                fs::create_dir_all(dir).map_err(|e| at(dir, e))?;
            }
        }
        let mut name = target.file_name().unwrap_or_default().to_os_string();
        name.push(format!(".tmp{}", std::process::id()));
        let temp = target.with_file_name(name);
        let file = File::create(&temp).map_err(|e| at(target, e))?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            temp,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// The file it will be once committed.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The temporary file it is written to until committed.
    pub fn temp(&self) -> &Path {
        &self.temp
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("present until commit")
    }

    /// Flush, sync and rename into place. On failure the temporary file is
    /// removed and the target left as it was.
    pub fn commit(mut self) -> io::Result<()> {
        let w = self.writer.take().expect("present until commit");
        let done = finish(w, &self.temp, &self.target);
        if done.is_err() {
            let _ = fs::remove_file(&self.temp);
        }
        done.map_err(|e| at(&self.target, e))
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = fs::remove_file(&self.temp);
        }
    }
}

fn finish(mut w: BufWriter<File>, temp: &Path, target: &Path) -> io::Result<()> {
    w.flush()?;
    w.get_ref().sync_all()?;
    drop(w);
    fs::rename(temp, target)
}

/// `e` with the path it concerns in its message (same kind).
pub fn at(path: &Path, e: io::Error) -> io::Error {
    io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

/// Write a whole file atomically.
pub fn write(target: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut f = AtomicFile::create(target)?;
    f.writer().write_all(bytes).map_err(|e| at(target, e))?;
    f.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_uncommitted_file_leaves_the_target_alone() {
        let dir = std::env::temp_dir().join(format!("dmp-atomic-{}", std::process::id()));
        let target = dir.join("a.txt");
        write(&target, b"first").unwrap();
        {
            let mut f = AtomicFile::create(&target).unwrap();
            f.writer().write_all(b"second, interrupted").unwrap();
            // dropped without commit
        }
        assert_eq!(fs::read(&target).unwrap(), b"first");
        assert_eq!(
            fs::read_dir(&dir).unwrap().count(),
            1,
            "the temporary file is gone"
        );
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_write_that_cannot_be_made_names_the_path_and_leaves_no_temporary_file() {
        let dir = std::env::temp_dir().join(format!("dmp-atomic-fail-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        // The target's folder is a regular file.
        let blocker = dir.join("out");
        fs::write(&blocker, b"a file").unwrap();
        let e = write(&blocker.join("summary.json"), b"{}").unwrap_err();
        assert!(e.to_string().contains("out"), "{e}");
        // The target is a folder: the rename fails after the temporary
        // file was written, and it is removed.
        let folder = dir.join("summary.json");
        fs::create_dir_all(folder.join("inside")).unwrap();
        let e = write(&folder, b"{}").unwrap_err();
        assert!(e.to_string().contains("summary.json"), "{e}");
        let left: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left.len(), 2, "only `out` and `summary.json`: {left:?}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
