//! Every size and count `dmp` accepts, in one place.
//!
//! A scene or a command line that asks for more than one of these is refused
//! with a message naming the limit (code `dmp::limit` in a scene, exit code 2
//! on the command line), before anything is allocated for it. The limits are
//! far above what any shipped scene needs; they exist so that a typo or a
//! hostile input ends in an error rather than an abort.
//!
//! The bottom of the crate: the syntax and the model read their limits
//! from here.

/// At most this many particles in one scene.
pub const MAX_PARTICLES: usize = 10_000_000;
/// At most this many loop iterations and placements in one scene.
pub const MAX_ITERATIONS: usize = 1_000_000;
/// Deepest nesting of component placements.
pub const MAX_COMPONENT_DEPTH: usize = 32;

/// At most this many time steps in one run.
pub const MAX_STEPS: u64 = 1_000_000_000_000;

/// Deepest bracket nesting accepted. pest parses recursively; a limit keeps a
/// pathological input from exhausting the stack.
pub const MAX_NESTING: usize = 64;

/// Deepest expression tree accepted, in operations: the operators of one
/// bracket level plus the deepest bracketed part inside it (`1 + 1 + … + 1`
/// with 300 terms is 300 deep). Every pass over an expression (evaluation,
/// selection, cloning, dropping) recurses along it, so this bound is what
/// keeps them within a thread's default 2 MiB stack whatever the input; a
/// deeper expression is a `dmp::limit` diagnostic at its span.
pub const MAX_EXPR_DEPTH: usize = 256;

/// Largest scene file read (each file, imports included), bytes. Checking
/// is linear in the size; this keeps one reading within memory.
pub const MAX_SOURCE_BYTES: u64 = 64 << 20;

/// Most pair kernels in one scene: a neighbour entry marks the kernels that
/// act on its pair in a 16-bit mask.
pub const MAX_PAIR_KERNELS: usize = 16;

/// Most runs in one ensemble (`--runs`, and the experiment's `runs`, which
/// the scene checks against the same number).
pub const MAX_RUNS: usize = 10_000_000;

/// Most worker threads (`--threads`, `--jobs`). Each costs a stack
/// ([`WORKER_STACK`]), so this also bounds the memory they take.
pub const MAX_THREADS: usize = 1024;

/// Deepest chain of `group x = …` selections that use each other (each
/// resolved while the one using it waits). Longer chains are a
/// `dmp::limit` diagnostic at the group where the chain passes the limit.
pub const MAX_GROUP_DEPTH: usize = 256;

/// Values (f64) a sensor reserves when a run starts. A sensor's buffer holds
/// all its frames; a run whose frames fit in this (every shipped scene) never
/// allocates in its time loop, and a longer recording grows as its frames
/// arrive instead of being sized from the duration. 1 Mi values = 8 MiB.
pub const SENSOR_RESERVE_VALUES: usize = 1 << 20;

/// Most values (f64) one sensor may hold: 2^28 values = 2 GiB. A run that
/// would record more stops with an error (its outputs kept), as it does when
/// the memory runs out earlier.
pub const MAX_SENSOR_VALUES: usize = 1 << 28;

/// Stack size of the threads that check, build and run scenes, bytes: the
/// command's own thread (`dmp check`, `dmp model`, …) and the workers of
/// `dmp run` and `dmp ensemble`. Expressions, brackets and chains of
/// selections are bounded in depth ([`MAX_EXPR_DEPTH`], [`MAX_NESTING`],
/// [`MAX_GROUP_DEPTH`]), and the deepest recursion within those bounds is
/// a chain of 256 selections each nesting the next 62 brackets deep, which
/// needs between 8 and 16 MiB (`tests/robust.rs`); this is four times that.
/// Only the pages used are memory.
pub const WORKER_STACK: usize = 64 << 20;

/// Whether `n` lies in `lo..=hi`; otherwise the message a user sees for
/// the option `what` (`--runs`, …).
pub fn count(what: &str, n: u64, lo: u64, hi: u64) -> Result<u64, String> {
    if n < lo {
        Err(format!("{what} must be at least {lo}, not {n}"))
    } else if n > hi {
        Err(format!("{what} is at most {hi}, not {n}"))
    } else {
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_outside_their_limits_are_refused_with_the_limit_named() {
        assert_eq!(count("--runs", 5, 1, 10), Ok(5));
        let low = count("--runs", 0, 1, 10).unwrap_err();
        assert!(low.contains("at least 1"), "{low}");
        let high = count("--runs", u64::MAX, 1, MAX_RUNS as u64).unwrap_err();
        assert!(high.contains("10000000"), "{high}");
    }

    #[test]
    fn the_sensor_reserve_lies_below_the_sensor_limit() {
        const { assert!(SENSOR_RESERVE_VALUES < MAX_SENSOR_VALUES) };
    }
}
