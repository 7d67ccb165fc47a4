//! SIGINT and SIGTERM: a flag that the long loops poll between steps and
//! between runs, so that an interrupted run or ensemble stops at a clean
//! point, writes what it computed and says it was interrupted.
//!
//! A second signal while the first is being handled ends the process at
//! once (exit code 128 + signal), for a user who does not want to wait.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

struct Flags {
    /// Set by the first signal (for the second's immediate exit).
    any: Arc<AtomicBool>,
    /// The signal number received, 0 for none.
    which: Arc<AtomicUsize>,
}

static FLAGS: OnceLock<Flags> = OnceLock::new();

/// Catch SIGINT and SIGTERM from now on (idempotent). Without this,
/// [`requested`] is always `None`.
pub fn install() -> std::io::Result<()> {
    if FLAGS.get().is_some() {
        return Ok(());
    }
    let flags = Flags {
        any: Arc::new(AtomicBool::new(false)),
        which: Arc::new(AtomicUsize::new(0)),
    };
    #[cfg(unix)]
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // Registered first, so it sees the flag as the earlier signal left it.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, flags.any.clone())?;
        signal_hook::flag::register(sig, flags.any.clone())?;
        signal_hook::flag::register_usize(sig, flags.which.clone(), sig as usize)?;
    }
    let _ = FLAGS.set(flags);
    Ok(())
}

/// The signal received since [`install`], if any. One atomic load: cheap
/// enough for every step of the time loop.
#[inline]
pub fn requested() -> Option<i32> {
    let n = FLAGS.get()?.which.load(Ordering::Relaxed);
    (n != 0).then_some(n as i32)
}

/// The signal's name, for messages and summaries.
pub fn name(sig: i32) -> &'static str {
    match sig {
        2 => "SIGINT",
        15 => "SIGTERM",
        _ => "a signal",
    }
}
