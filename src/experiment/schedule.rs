//! How the runs of an ensemble are handed out: to this process's worker
//! threads and, in a job of several ranks, to the other ranks, from one
//! queue; and in which order.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::de::DeserializeOwned;

use super::ranks::{Failure, Work};
use super::EnsembleError;
use crate::cluster::{self, Finished, Link};
use crate::interrupt;

/// Run `compute` on every index of `todo`, on the worker threads and on the
/// other ranks of `ranks` (which compute the same function from `work`),
/// handing out the indices in the order of `todo` from one queue, and
/// `absorb` each result on this process as it comes (the log, the
/// trainer). The results come back in no particular order; the first error
/// stops the hand-out, and what was handed out still comes back before
/// this returns, so a phase never leaks into the next.
pub(super) fn spread<T: Send + DeserializeOwned>(
    ranks: Option<&dyn Link>,
    work: &Work,
    todo: &[u64],
    compute: impl Fn(u64) -> Result<T, EnsembleError> + Sync,
    absorb: impl Fn(&T) -> Result<(), EnsembleError> + Sync,
) -> Result<Vec<T>, EnsembleError> {
    let next = AtomicUsize::new(0);
    let out = Mutex::new(Vec::with_capacity(todo.len()));
    let failed: Mutex<Option<EnsembleError>> = Mutex::new(None);
    let fail = |e: EnsembleError| {
        failed.lock().expect("no worker panics").get_or_insert(e);
        // No more runs are handed out.
        next.store(todo.len(), Ordering::Relaxed);
    };
    let take = || {
        if let Some(signal) = interrupt::requested() {
            fail(EnsembleError::Interrupted { signal });
            return None;
        }
        let k = next.fetch_add(1, Ordering::Relaxed);
        todo.get(k).copied()
    };
    let keep = |r: Result<T, EnsembleError>| match r.and_then(|r| absorb(&r).map(|_| r)) {
        Ok(r) => out.lock().expect("no worker panics").push(r),
        Err(e) => fail(e),
    };
    let remote = ranks.filter(|l| l.size() > 1);
    std::thread::scope(|ts| {
        if let Some(link) = remote {
            let context = serde_json::to_vec(work).expect("a phase's context serialises");
            let (take, keep) = (&take, &keep);
            ts.spawn(move || cluster::serve(link, &context, take, |f: Finished| keep(received(f))));
        }
        rayon::scope(|s| {
            for _ in 0..rayon::current_num_threads().min(todo.len()) {
                s.spawn(|_| {
                    while let Some(i) = take() {
                        keep(compute(i));
                    }
                });
            }
        });
    });
    match failed.into_inner().expect("no worker panics") {
        Some(e) => Err(e),
        None => Ok(out.into_inner().expect("no worker panics")),
    }
}

/// A task another rank finished, as what rank 0 would have computed.
fn received<T: DeserializeOwned>(f: Finished) -> Result<T, EnsembleError> {
    match f.outcome {
        Ok(bytes) => serde_json::from_slice(&bytes).map_err(|e| EnsembleError::Run {
            run: f.index,
            message: format!("its record from another rank cannot be read: {e}"),
        }),
        Err(why) => Err(Failure::decode(&why)),
    }
}

/// Order `todo` for the hand-out: by `block`, then longest first by
/// `length` (steps, the run's declared duration), then by index. Within a
/// block the longest runs start first, so the block's last runs to finish
/// are short ones and the workers idle less at its end; the blocks keep
/// their order, so what waits for a block (a training stage, an update)
/// can start as early as it would in index order.
pub(super) fn longest_first(
    todo: &mut [u64],
    length: impl Fn(u64) -> u64 + Sync,
    block: impl Fn(u64) -> usize,
) {
    use rayon::prelude::*;
    let lengths: Vec<u64> = todo.par_iter().map(|&i| length(i)).collect();
    let mut keyed: Vec<(usize, std::cmp::Reverse<u64>, u64)> = todo
        .iter()
        .zip(lengths)
        .map(|(&i, l)| (block(i), std::cmp::Reverse(l), i))
        .collect();
    keyed.sort_unstable();
    for (slot, (_, _, i)) in todo.iter_mut().zip(keyed) {
        *slot = i;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_longest_runs_of_a_block_go_first_and_blocks_keep_their_order() {
        let mut todo: Vec<u64> = (0..8).collect();
        // Runs 2 and 5 are long, 6 is longest; blocks of four.
        let length = |i: u64| match i {
            2 | 5 => 300,
            6 => 500,
            _ => 100,
        };
        longest_first(&mut todo, length, |i| i as usize / 4);
        assert_eq!(todo, [2, 0, 1, 3, 6, 5, 4, 7]);
        // Equal lengths leave index order.
        let mut same: Vec<u64> = (0..8).rev().collect();
        longest_first(&mut same, |_| 7, |_| 0);
        assert_eq!(same, (0..8).collect::<Vec<_>>());
    }
}
