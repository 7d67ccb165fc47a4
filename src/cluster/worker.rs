//! A worker rank's side: phases until `Quit`, each a loop that keeps its
//! threads busy with tasks asked of rank 0.

use std::sync::mpsc;
use std::sync::Mutex;

use super::{recv, Finished, Link, ToRoot, ToWorker};

/// A phase's task function: index → its bytes, or why it failed.
pub type Task<'a> = Box<dyn Fn(u64) -> Result<Vec<u8>, String> + Send + Sync + 'a>;

/// Serve rank 0 until it says `Quit`: for each phase, `prepare` makes the
/// task function from the phase's context (an unreadable context gives a
/// function that fails every task, so rank 0 learns why), and `threads`
/// threads compute the tasks handed out. Only the calling thread talks to
/// the other ranks.
pub fn work<'a>(
    link: &dyn Link,
    threads: usize,
    stack: usize,
    mut prepare: impl FnMut(&[u8]) -> Task<'a>,
) {
    let threads = threads.max(1);
    loop {
        let (_, bytes) = recv(link);
        match ToWorker::decode(&bytes) {
            Ok(ToWorker::Phase(ctx)) => phase(link, threads, stack, &prepare(&ctx)),
            Ok(ToWorker::Quit) => return,
            // A task or `Done` outside a phase cannot come from this
            // protocol; nor can a garbled message: rank 0 is another dmp,
            // and there is nothing to serve.
            Ok(_) | Err(_) => return,
        }
    }
}

enum Reply {
    Task(u64),
    Done,
}

/// Send `msg` to rank 0 and wait for its answer.
fn ask(link: &dyn Link, f: Option<Finished>) -> Reply {
    link.send(0, &ToRoot::Ask(f).encode());
    loop {
        let (from, bytes) = recv(link);
        // Only rank 0 writes to a worker.
        if from != 0 {
            continue;
        }
        return match ToWorker::decode(&bytes) {
            Ok(ToWorker::Task(i)) => Reply::Task(i),
            _ => Reply::Done,
        };
    }
}

fn phase(link: &dyn Link, threads: usize, stack: usize, task: &Task<'_>) {
    let (task_tx, task_rx) = mpsc::channel::<u64>();
    let task_rx = Mutex::new(task_rx);
    let (done_tx, done_rx) = mpsc::channel::<Finished>();
    std::thread::scope(|s| {
        let mut started = 0;
        for _ in 0..threads {
            let done_tx = done_tx.clone();
            let task_rx = &task_rx;
            let spawned =
                std::thread::Builder::new()
                    .stack_size(stack)
                    .spawn_scoped(s, move || loop {
                        let Ok(Ok(i)) = task_rx.lock().map(|rx| rx.recv()) else {
                            return;
                        };
                        let outcome = task(i);
                        if done_tx.send(Finished { index: i, outcome }).is_err() {
                            return;
                        }
                    });
            // Fewer threads than asked if the system refuses some.
            started += usize::from(spawned.is_ok());
        }
        drop(done_tx);
        let mut in_flight = 0;
        let mut done = false;
        // A task finished on this thread (when no thread could start).
        let mut inline: Option<Finished> = None;
        loop {
            while !done && in_flight < started.max(1) {
                match ask(link, inline.take()) {
                    Reply::Task(i) if started == 0 => {
                        inline = Some(Finished {
                            index: i,
                            outcome: task(i),
                        })
                    }
                    Reply::Task(i) => {
                        in_flight += 1;
                        // The receiver lives as long as this scope.
                        let _ = task_tx.send(i);
                    }
                    Reply::Done => done = true,
                }
            }
            if let Some(f) = inline.take() {
                link.send(0, &ToRoot::Hand(f).encode());
            }
            if in_flight == 0 {
                break;
            }
            let Ok(f) = done_rx.recv() else { break };
            in_flight -= 1;
            if done {
                link.send(0, &ToRoot::Hand(f).encode());
            } else {
                match ask(link, Some(f)) {
                    Reply::Task(i) => {
                        in_flight += 1;
                        let _ = task_tx.send(i);
                    }
                    Reply::Done => done = true,
                }
            }
        }
        // The threads end when the task channel closes.
        drop(task_tx);
    });
}
