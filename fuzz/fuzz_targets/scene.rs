//! Parse + build + a few steps of run on arbitrary text: nothing may
//! panic, abort or overflow the stack. Run from the repository's root:
//!
//! ```text
//! cargo +nightly fuzz run -O -s none scene fuzz/corpus/scene scenes tests/bad fuzz/seeds -- -max_len=16384 -timeout=30
//! ```
//!
//! Inputs are bounded so that each runs fast: text of at most 64 KiB
//! without imports (they would read files), models of at most 2000
//! particles, 5 steps. The slowest inputs are loops at the iteration
//! limit (1,000,000 iterations, about 2 s each build here), hence the
//! timeout.

#![no_main]

use dmp::engine::Simulation;
use dmp::model::{self, Realization};
use libfuzzer_sys::fuzz_target;

fn simulate(model: &dmp::model::Model) {
    if model.particles.len() > 2000 {
        return;
    }
    let Ok(mut sim) = Simulation::new(model) else {
        return;
    };
    for _ in 0..5 {
        if sim.step().is_err() {
            break;
        }
    }
}

/// On a thread with the stack `dmp`'s command runs on.
fn on_worker(text: String) {
    let w = std::thread::Builder::new()
        .stack_size(dmp::limit::WORKER_STACK)
        .spawn(move || check(&text))
        .expect("a thread starts");
    if let Err(p) = w.join() {
        std::panic::resume_unwind(p);
    }
}

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        on_worker(text.to_string());
    }
});

fn check(text: &str) {
    if text.len() > 64 << 10 || text.contains("import") {
        return;
    }
    let Ok(src) = model::load_str("fuzz.dmp", text) else {
        return;
    };
    if let Ok(m) = src.nominal() {
        simulate(&m);
    }
    // A sampled run, for the distributions.
    let run = Realization {
        seed: None,
        run_index: Some(3),
        population: None,
    };
    if let Ok(m) = src.build(&run) {
        simulate(&m);
    }
}
