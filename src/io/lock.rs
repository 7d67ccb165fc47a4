//! One writer per output folder: a lock file holding the writer's pid.
//!
//! The lock is created with `create_new`, so of two processes only one gets
//! it; the other is told the holder's pid. A lock whose process is gone (a
//! run killed with SIGKILL) is stale and is taken over. Liveness is read
//! from `/proc` (Linux); where there is none, every lock counts as held.

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The lock's file name inside the output folder.
pub const LOCK_FILE: &str = ".dmp.lock";

/// Why a folder could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another live process holds it.
    #[error("{} is being written by another dmp (pid {pid}, lock file {}); wait for it to end or choose another --out", .folder.display(), .file.display())]
    Held {
        /// The folder.
        folder: PathBuf,
        /// The lock file.
        file: PathBuf,
        /// The holder.
        pid: u32,
    },
    /// The folder cannot be made.
    #[error("cannot make the output folder {}: {source}", .path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
    /// The lock file cannot be written.
    #[error("cannot write the lock file {}: {source}", .path.display())]
    Io {
        /// What could not be written.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
}

/// A held lock; dropping it removes the lock file.
#[derive(Debug)]
pub struct FolderLock {
    file: PathBuf,
}

impl FolderLock {
    /// Lock `folder` (created if missing) for this process.
    pub fn acquire(folder: &Path) -> Result<FolderLock, LockError> {
        let io_at = |path: &Path| {
            let path = path.to_path_buf();
            move |source| LockError::Io { path, source }
        };
        fs::create_dir_all(folder).map_err(|source| LockError::Folder {
            path: folder.to_path_buf(),
            source,
        })?;
        let file = folder.join(LOCK_FILE);
        let me = std::process::id();
        // Twice at most: once, and once more after removing a stale lock.
        for _ in 0..2 {
            match OpenOptions::new().write(true).create_new(true).open(&file) {
                Ok(mut f) => {
                    writeln!(f, "{me}").map_err(io_at(&file))?;
                    return Ok(FolderLock { file });
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                    let holder = fs::read_to_string(&file)
                        .ok()
                        .and_then(|t| t.trim().parse::<u32>().ok());
                    match holder {
                        Some(pid) if alive(pid) => {
                            return Err(LockError::Held {
                                folder: folder.to_path_buf(),
                                file,
                                pid,
                            })
                        }
                        // Dead, or unreadable (a writer killed between
                        // creating the file and writing its pid).
                        _ => match fs::remove_file(&file) {
                            Ok(()) => {}
                            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                            Err(e) => return Err(io_at(&file)(e)),
                        },
                    }
                }
                Err(e) => return Err(io_at(&file)(e)),
            }
        }
        // Another process took the stale lock over between our two tries.
        let pid = fs::read_to_string(&file)
            .ok()
            .and_then(|t| t.trim().parse::<u32>().ok())
            .unwrap_or(0);
        Err(LockError::Held {
            folder: folder.to_path_buf(),
            file,
            pid,
        })
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        // Only our own lock is removed (a stale-lock takeover by another
        // process after ours vanished would leave its own pid there).
        let ours = fs::read_to_string(&self.file)
            .ok()
            .and_then(|t| t.trim().parse::<u32>().ok())
            == Some(std::process::id());
        if ours {
            let _ = fs::remove_file(&self.file);
        }
    }
}

/// Whether process `pid` is running (not gone, not a zombie).
fn alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    if !proc.is_dir() {
        return true;
    }
    match fs::read_to_string(proc.join(pid.to_string()).join("stat")) {
        // `pid (comm) S …`: the state follows the last `)`.
        Ok(stat) => stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().next())
            .is_some_and(|state| state != "Z" && state != "X"),
        Err(_) => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("dmp-lock-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_second_writer_is_refused_with_the_holders_pid() {
        let d = folder("held");
        let lock = FolderLock::acquire(&d).unwrap();
        match FolderLock::acquire(&d) {
            Err(LockError::Held { pid, .. }) => assert_eq!(pid, std::process::id()),
            other => panic!("expected Held, got {other:?}"),
        }
        drop(lock);
        assert!(!d.join(LOCK_FILE).exists(), "released on drop");
        let again = FolderLock::acquire(&d);
        assert!(again.is_ok(), "{again:?}");
        drop(again);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn the_lock_of_a_dead_process_is_taken_over() {
        let d = folder("stale");
        fs::create_dir_all(&d).unwrap();
        // A process that has ended (and been waited for) is not running.
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        fs::write(d.join(LOCK_FILE), format!("{dead}\n")).unwrap();
        let lock = FolderLock::acquire(&d).expect("a stale lock is taken over");
        assert_eq!(
            fs::read_to_string(d.join(LOCK_FILE)).unwrap().trim(),
            std::process::id().to_string()
        );
        drop(lock);
        fs::remove_dir_all(&d).unwrap();
    }
}
