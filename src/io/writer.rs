//! The writer thread of a trajectory: the time loop copies each frame into
//! a buffer of a small pool and hands it over; the thread formats and
//! writes it, then hands the buffer back. Once the pool is made, a frame
//! costs the time loop a copy of the state and allocates nothing.
//!
//! The thread stops (and gives its files back) when the trajectory asks
//! for them: at a checkpoint's mark, at the end of the run, and when the
//! trajectory is dropped, so every frame handed over is written first. A
//! write that fails stops the writing; the time loop learns of it at its
//! next frame, or at the end.

use std::io;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, SyncSender, TryRecvError};
use std::sync::Arc;
use std::thread::JoinHandle;

use super::frame::Frame;

/// Frames in flight at most: one being written, the rest queued. Enough to
/// ride out a slow write (a `.vtu` renamed into place) without holding
/// the time loop; when all are queued the loop waits for the writer.
pub const POOL: usize = 4;

/// What the thread writes frames into.
pub trait Sink: Send + 'static {
    /// Write one frame.
    fn write(&mut self, frame: &Frame) -> io::Result<()>;
}

/// A running writer thread over a sink `S`.
pub struct Worker<S: Sink> {
    jobs: SyncSender<Box<Frame>>,
    free: Receiver<Box<Frame>>,
    /// Buffers made so far (at most [`POOL`]).
    made: usize,
    /// Set by the thread when a write failed.
    failed: Arc<AtomicBool>,
    thread: JoinHandle<(S, io::Result<()>)>,
}

impl<S: Sink> Worker<S> {
    /// Start a thread writing into `sink`.
    pub fn start(mut sink: S) -> io::Result<Worker<S>> {
        let (jobs, inbox) = mpsc::sync_channel::<Box<Frame>>(POOL);
        let (back, free) = mpsc::sync_channel::<Box<Frame>>(POOL);
        let failed = Arc::new(AtomicBool::new(false));
        let flag = failed.clone();
        let thread = std::thread::Builder::new()
            .name("dmp-trajectory".into())
            .spawn(move || {
                let mut result = Ok(());
                for frame in inbox {
                    if result.is_ok() {
                        result = sink.write(&frame);
                        if result.is_err() {
                            flag.store(true, Ordering::Release);
                        }
                    }
                    // The time loop may have stopped taking buffers back.
                    let _ = back.try_send(frame);
                }
                (sink, result)
            })?;
        Ok(Worker {
            jobs,
            free,
            made: 0,
            failed,
            thread,
        })
    }

    /// Whether a write has failed (then [`Self::stop`] says how).
    pub fn failed(&self) -> bool {
        self.failed.load(Ordering::Acquire)
    }

    /// A buffer to copy the next frame into: a free one, a new one while
    /// the pool is not full, else the next the thread hands back. `None`
    /// if the thread has ended.
    pub fn buffer(&mut self) -> Option<Box<Frame>> {
        match self.free.try_recv() {
            Ok(f) => Some(f),
            Err(TryRecvError::Empty) if self.made < POOL => {
                self.made += 1;
                Some(Box::default())
            }
            Err(_) => self.free.recv().ok(),
        }
    }

    /// Hand a filled buffer to the thread; `false` if it has ended.
    pub fn send(&mut self, frame: Box<Frame>) -> bool {
        self.jobs.send(frame).is_ok()
    }

    /// Let the thread write what it was handed, and take the sink back
    /// with the first error of a write, if any.
    pub fn stop(self) -> (Option<S>, io::Result<()>) {
        drop(self.jobs);
        match self.thread.join() {
            Ok((sink, result)) => (Some(sink), result),
            Err(_) => (
                None,
                Err(io::Error::other("the trajectory writer thread panicked")),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records the steps it is handed; fails from the `fail_at`-th on.
    struct Steps {
        seen: Vec<u64>,
        fail_at: usize,
    }

    impl Sink for Steps {
        fn write(&mut self, frame: &Frame) -> io::Result<()> {
            if self.seen.len() >= self.fail_at {
                return Err(io::Error::new(io::ErrorKind::StorageFull, "no room"));
            }
            std::thread::sleep(std::time::Duration::from_micros(200));
            self.seen.push(frame.step);
            Ok(())
        }
    }

    fn send(w: &mut Worker<Steps>, step: u64) -> bool {
        match w.buffer() {
            Some(mut f) => {
                f.step = step;
                w.send(f)
            }
            None => false,
        }
    }

    #[test]
    fn every_frame_handed_over_is_written_in_order_with_a_pool_of_buffers() {
        let mut w = Worker::start(Steps {
            seen: Vec::new(),
            fail_at: usize::MAX,
        })
        .unwrap();
        for step in 0..100 {
            assert!(send(&mut w, step));
        }
        assert!(w.made <= POOL, "{} buffers", w.made);
        let (sink, result) = w.stop();
        result.unwrap();
        assert_eq!(sink.unwrap().seen, (0..100).collect::<Vec<_>>());
    }

    #[test]
    fn a_failed_write_is_reported_and_the_frames_before_it_are_kept() {
        let mut w = Worker::start(Steps {
            seen: Vec::new(),
            fail_at: 10,
        })
        .unwrap();
        let mut handed = 0;
        while handed < 100 && !w.failed() {
            // Never blocks for good: the thread drains the queue after
            // the failure too.
            assert!(send(&mut w, handed));
            handed += 1;
        }
        let (sink, result) = w.stop();
        let e = result.unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::StorageFull);
        assert_eq!(sink.unwrap().seen, (0..10).collect::<Vec<_>>());
        assert!(
            handed < 100,
            "the failure was seen while frames were handed over"
        );
    }
}
