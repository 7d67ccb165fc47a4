//! What `dmp check` does (parse + build the nominal model) on two scenes
//! generated in memory: 64k distinct parameters (about 10 MB, each using
//! the one declared after it) and a chain of 20k groups, each the one
//! before. Issue 11 asks for under 5 s and under 200 MB on the first.
//!
//! `cargo bench --bench check` prints criterion's estimate and then the
//! median of the iterations it timed. It also writes both scenes to
//! `target/bench-scenes/`, so that the memory of the real command can be
//! measured on them (see the README, "Limits"):
//!
//! ```text
//! /usr/bin/time -f "%e s %M KB" target/release/dmp check -q target/bench-scenes/params64k.dmp
//! ```
//!
//! CI does not run it (CI runs `cargo test --release`).

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use criterion::Criterion;
use dmp::model;

const HEAD: &str = "scene ladder { dimension 2; timestep 1 us; steps 10 }\n";

/// 64k parameters, about 10 MB: each uses the one declared after it (so
/// every value waits on a dependency not evaluated yet) and carries a
/// comment, as a generated scene might.
fn parameters() -> String {
    const N: usize = 64_000;
    let mut s = String::with_capacity(N * 160);
    s.push_str(HEAD);
    for i in 0..N - 1 {
        s.push_str(&format!(
            "param cell_stiffness_{i:05} = cell_stiffness_{:05} * 1.0001 + {}.25 nN/m  \
             // stiffness of cell {i} of the ladder, a little above the stiffness of the next\n",
            i + 1,
            i % 97
        ));
    }
    s.push_str(&format!("param cell_stiffness_{:05} = 1 N/m\n", N - 1));
    s
}

/// 20k groups, each selecting the one before, over a line of particles.
fn groups() -> String {
    const N: usize = 20_000;
    let mut s = String::from(HEAD);
    s.push_str("type bead { mass 1 ng }\n");
    s.push_str("line g0 { from (0 um, 0 um); to (99 um, 0 um); count 100; type bead }\n");
    for i in 1..N {
        s.push_str(&format!("group g{i} = g{}\n", i - 1));
    }
    s
}

/// Parse and build, as `dmp check` does; panics if the scene is invalid.
fn check(name: &str, text: &str) {
    let src = match model::load_str(name, text) {
        Ok(s) => s,
        Err(_) => panic!("{name} does not parse"),
    };
    if src.nominal().is_err() {
        panic!("{name} does not build");
    }
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v.get(v.len() / 2).copied().unwrap_or_default()
}

fn main() {
    let scenes = [("params64k", parameters()), ("groups20k", groups())];
    let dir = std::path::Path::new("target/bench-scenes");
    if std::fs::create_dir_all(dir).is_ok() {
        for (name, text) in &scenes {
            if let Err(e) = std::fs::write(dir.join(format!("{name}.dmp")), text) {
                eprintln!("cannot write {name}.dmp: {e}");
            }
        }
    }
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10))
        .configure_from_args();
    let mut medians = vec![];
    for (name, text) in &scenes {
        let times = Arc::new(Mutex::new(Vec::new()));
        let t = times.clone();
        let label = format!("check {name} ({} bytes)", text.len());
        c.bench_function(&label, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let start = Instant::now();
                    check(name, text);
                    let d = start.elapsed();
                    total += d;
                    if let Ok(mut v) = t.lock() {
                        v.push(d);
                    }
                }
                total
            })
        });
        let v = times.lock().map(|v| v.clone()).unwrap_or_default();
        medians.push((label, v.len(), median(v)));
    }
    c.final_summary();
    for (label, n, m) in medians {
        println!("{label}: median {m:.2?} over {n} iterations");
    }
}
