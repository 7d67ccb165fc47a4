//! Trained networks on disk (`network.json`).

use std::path::Path;

use crate::neural::Trained;

/// Write a network as JSON, atomically.
pub fn save(trained: &Trained, path: &Path) -> std::io::Result<()> {
    let json = trained.to_json().map_err(std::io::Error::other)?;
    super::atomic::write(path, &json)
}

/// Read a network written by [`save`]; a file that is not a consistent
/// network is `InvalidData`.
pub fn load(path: &Path) -> std::io::Result<Trained> {
    let bytes = std::fs::read(path)?;
    Trained::from_json(&bytes).map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))
}
