//! Ranks as threads of one process: the [`Link`] of the tests, and a way to
//! run the protocol without MPI.

use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Mutex;

use super::Link;

/// A message as it waits in a rank's inbox: its sender and its bytes.
type Letter = (usize, Vec<u8>);

/// One rank's end of an in-process mesh: a channel from every rank.
#[derive(Debug)]
pub struct Mesh {
    rank: usize,
    to: Vec<Mutex<Sender<Letter>>>,
    inbox: Mutex<Receiver<Letter>>,
}

impl Mesh {
    /// `size` connected ranks, rank 0 first.
    pub fn new(size: usize) -> Vec<Mesh> {
        let (txs, rxs): (Vec<_>, Vec<_>) = (0..size).map(|_| channel()).unzip();
        rxs.into_iter()
            .enumerate()
            .map(|(rank, rx)| Mesh {
                rank,
                to: txs.iter().map(|t| Mutex::new(t.clone())).collect(),
                inbox: Mutex::new(rx),
            })
            .collect()
    }
}

impl Link for Mesh {
    fn rank(&self) -> usize {
        self.rank
    }

    fn size(&self) -> usize {
        self.to.len()
    }

    fn send(&self, to: usize, bytes: &[u8]) {
        // A rank that has ended takes no more messages, as under MPI a
        // finished job does not.
        if let Ok(tx) = self.to[to].lock() {
            let _ = tx.send((self.rank, bytes.to_vec()));
        }
    }

    fn try_recv(&self) -> Option<(usize, Vec<u8>)> {
        self.inbox.lock().ok()?.try_recv().ok()
    }
}

#[cfg(test)]
mod tests {
    use super::super::{quit, serve, work, Finished};
    use super::*;
    use std::collections::BTreeMap;
    use std::sync::atomic::{AtomicU64, Ordering};

    /// Rank 0 hands out `n` tasks (no threads of its own) to `size − 1`
    /// workers of `threads` threads each, over `phases` phases.
    fn job(
        size: usize,
        threads: usize,
        n: u64,
        fail: Option<u64>,
    ) -> Vec<BTreeMap<u64, Result<Vec<u8>, String>>> {
        let mut ranks = Mesh::new(size).into_iter();
        let root = ranks.next().expect("rank 0");
        std::thread::scope(|s| {
            for w in ranks {
                s.spawn(move || {
                    work(&w, threads, 1 << 20, |ctx| {
                        let k = ctx[0] as u64;
                        Box::new(move |i| {
                            if Some(i) == fail {
                                return Err(format!("task {i} failed"));
                            }
                            // Uneven task lengths, so tasks finish out of
                            // order.
                            std::thread::sleep(std::time::Duration::from_micros((i * 37) % 500));
                            Ok((i * k).to_le_bytes().to_vec())
                        })
                    })
                });
            }
            let mut phases = Vec::new();
            for k in 1..=3u8 {
                let next = AtomicU64::new(0);
                let failed = std::sync::atomic::AtomicBool::new(false);
                let mut got = BTreeMap::new();
                serve(
                    &root,
                    &[k],
                    || {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        (i < n && !failed.load(Ordering::Relaxed)).then_some(i)
                    },
                    |f: Finished| {
                        if f.outcome.is_err() {
                            failed.store(true, Ordering::Relaxed);
                        }
                        assert!(
                            got.insert(f.index, f.outcome).is_none(),
                            "task {} came twice",
                            f.index
                        );
                    },
                );
                phases.push(got);
            }
            quit(&root);
            phases
        })
    }

    #[test]
    fn every_task_comes_back_once_whatever_the_ranks_and_threads() {
        for (size, threads) in [(2, 1), (3, 2), (5, 3)] {
            let phases = job(size, threads, 40, None);
            for (p, got) in phases.iter().enumerate() {
                let k = p as u64 + 1;
                assert_eq!(got.len(), 40, "{size} ranks, {threads} threads, phase {k}");
                for (i, r) in got {
                    assert_eq!(r.as_deref(), Ok(&(i * k).to_le_bytes()[..]));
                }
            }
        }
    }

    #[test]
    fn a_failed_task_stops_the_hand_out_and_the_phase_still_ends() {
        let phases = job(3, 2, 200, Some(5));
        for got in &phases {
            assert_eq!(got[&5], Err("task 5 failed".to_string()));
            // Tasks already handed out came back; not all 200 were.
            assert!(got.len() < 200, "{} tasks", got.len());
        }
    }

    #[test]
    fn one_rank_alone_serves_nothing() {
        let root = Mesh::new(1).remove(0);
        serve(
            &root,
            b"",
            || panic!("no worker asks"),
            |_| panic!("nothing finishes"),
        );
    }
}
