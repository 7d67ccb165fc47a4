//! How the runs of an ensemble are handed to the worker threads.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use super::EnsembleError;
use crate::interrupt;

/// Run `f` on every index of `todo` on the worker threads, handing out the
/// indices in order, so that runs finish roughly in run-index order and the
/// trainer's stages can start while later runs still simulate (rayon's
/// `par_iter` would split the range in halves). The results come back in
/// no particular order; the first error stops the hand-out.
pub(super) fn in_order<T: Send>(
    todo: &[u64],
    f: impl Fn(u64) -> Result<T, EnsembleError> + Sync,
) -> Result<Vec<T>, EnsembleError> {
    let next = AtomicUsize::new(0);
    let out = Mutex::new(Vec::with_capacity(todo.len()));
    let failed: Mutex<Option<EnsembleError>> = Mutex::new(None);
    rayon::scope(|s| {
        for _ in 0..rayon::current_num_threads().min(todo.len()) {
            s.spawn(|_| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= todo.len() {
                    break;
                }
                if let Some(signal) = interrupt::requested() {
                    failed
                        .lock()
                        .expect("no worker panics")
                        .get_or_insert(EnsembleError::Interrupted { signal });
                    next.store(todo.len(), Ordering::Relaxed);
                    break;
                }
                match f(todo[k]) {
                    Ok(r) => out.lock().expect("no worker panics").push(r),
                    Err(e) => {
                        failed.lock().expect("no worker panics").get_or_insert(e);
                        // No more runs are handed out.
                        next.store(todo.len(), Ordering::Relaxed);
                        break;
                    }
                }
            });
        }
    });
    match failed.into_inner().expect("no worker panics") {
        Some(e) => Err(e),
        None => Ok(out.into_inner().expect("no worker panics")),
    }
}
