//! Parsing and building scenes: the sorter must load in well under 10 ms.
//!
//! `cargo bench --bench parse` prints the median per iteration.

use criterion::{criterion_group, criterion_main, Criterion};
use dmp::model::{self, Realization};

fn sorter(c: &mut Criterion) {
    let path = std::path::Path::new("scenes/sorter_case1.dmp");
    c.bench_function("sorter: read + parse (with import)", |b| {
        b.iter(|| model::load(path).ok().expect("valid scene"))
    });
    let src = model::load(path).ok().expect("valid scene");
    c.bench_function("sorter: build nominal model", |b| b.iter(|| src.nominal().expect("valid")));
    c.bench_function("sorter: build run 7 (sampled)", |b| {
        b.iter(|| src.build(&Realization { seed: None, run_index: Some(7), population: Some("rigid".into()) }).expect("valid"))
    });
    c.bench_function("sorter: parse + build", |b| {
        b.iter(|| model::load(path).ok().expect("valid scene").nominal().expect("valid"))
    });
}

criterion_group!(benches, sorter);
criterion_main!(benches);
