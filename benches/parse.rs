//! Parsing and building scenes: the sorter must load in well under 10 ms.
//!
//! `cargo bench --bench parse` prints the median per iteration.

use criterion::{criterion_group, criterion_main, Criterion};
use dmp::model::{self, Realization, SceneSource};

fn load(path: &std::path::Path) -> SceneSource {
    match model::load(path) {
        Ok(s) => s,
        Err(_) => panic!("{} is not a valid scene", path.display()),
    }
}

fn sorter(c: &mut Criterion) {
    let path = std::path::Path::new("scenes/sorter_case1.dmp");
    c.bench_function("sorter: read + parse (with import)", |b| {
        b.iter(|| load(path))
    });
    let src = load(path);
    c.bench_function("sorter: build nominal model", |b| {
        b.iter(|| src.nominal().expect("valid"))
    });
    c.bench_function("sorter: build run 7 (sampled)", |b| {
        b.iter(|| {
            src.build(&Realization {
                seed: None,
                run_index: Some(7),
                population: Some("rigid".into()),
            })
            .expect("valid")
        })
    });
    c.bench_function("sorter: parse + build", |b| {
        b.iter(|| load(path).nominal().expect("valid"))
    });
}

criterion_group!(benches, sorter);
criterion_main!(benches);
