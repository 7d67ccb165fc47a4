//! Rank 0's side of a phase.

use super::{recv, Finished, Link, ToRoot, ToWorker};

/// Serve one phase to the worker ranks: send them `context`, then answer
/// each ask with the task `next` gives (`None`: no more, for this worker)
/// and pass every finished task to `absorb`, until every worker has been
/// told `Done` and every task handed out has come back. `next` is shared
/// with rank 0's own threads (the same queue), so it may run dry or stop
/// early (a failure, a signal) at any ask.
///
/// A message that cannot be read (a rank of another dmp) is absorbed as a
/// failed task of index `u64::MAX`, after which nothing more is handed out.
pub fn serve(
    link: &dyn Link,
    context: &[u8],
    mut next: impl FnMut() -> Option<u64>,
    mut absorb: impl FnMut(Finished),
) {
    let workers = link.size().saturating_sub(1);
    if workers == 0 {
        return;
    }
    let phase = ToWorker::Phase(context.to_vec()).encode();
    for r in 1..link.size() {
        link.send(r, &phase);
    }
    let mut told_done = vec![false; link.size()];
    let mut done = 0;
    let mut out = 0u64;
    let mut garbled = false;
    while done < workers || out > 0 {
        let (from, bytes) = recv(link);
        let msg = match ToRoot::decode(&bytes) {
            Ok(m) => m,
            Err(e) => {
                garbled = true;
                absorb(Finished {
                    index: u64::MAX,
                    outcome: Err(format!("rank {from}: {e}")),
                });
                // Its sender waits for an answer: the end of the phase.
                ToRoot::Ask(None)
            }
        };
        let ask = match msg {
            ToRoot::Ask(f) => {
                if let Some(f) = f {
                    out = out.saturating_sub(1);
                    absorb(f);
                }
                true
            }
            ToRoot::Hand(f) => {
                out = out.saturating_sub(1);
                absorb(f);
                false
            }
        };
        if !ask {
            continue;
        }
        let task = if garbled || told_done[from] {
            None
        } else {
            next()
        };
        match task {
            Some(i) => {
                out += 1;
                link.send(from, &ToWorker::Task(i).encode());
            }
            None => {
                if !told_done[from] {
                    told_done[from] = true;
                    done += 1;
                }
                link.send(from, &ToWorker::Done.encode());
            }
        }
    }
}
