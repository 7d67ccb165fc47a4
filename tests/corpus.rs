//! The bad-scene corpus: every `tests/bad/*.dmp` must fail with exactly the
//! diagnostics its `// expect:` lines state, and its rendered report must
//! match the reviewed snapshot beside it (`NAME.report`).
//!
//! An expectation line reads
//!
//! ```text
//! // expect: dmp::unit::mismatch @ 5:12 "wrong dimension"
//! ```
//!
//! code, line:column of the primary span, and a substring of the message.
//! Snapshots are written by the code, never by hand: run
//! `DMP_BLESS=1 cargo test --test corpus` and review the diff.

use std::path::{Path, PathBuf};

use dmp::diagnostics::Diagnostic;
use dmp::model::{self, LoadError};

#[derive(Debug, PartialEq)]
struct Expect {
    code: String,
    line: usize,
    col: usize,
    message: String,
}

fn expectations(text: &str) -> Vec<Expect> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("// expect:"))
        .map(|rest| {
            let rest = rest.trim();
            let (code, rest) = rest
                .split_once(" @ ")
                .expect("expect line: CODE @ L:C \"message\"");
            let (pos, msg) = rest
                .split_once(' ')
                .expect("expect line: CODE @ L:C \"message\"");
            let (line, col) = pos.split_once(':').expect("position is LINE:COL");
            Expect {
                code: code.trim().to_string(),
                line: line.parse().expect("line number"),
                col: col.parse().expect("column number"),
                message: msg.trim().trim_matches('"').to_string(),
            }
        })
        .collect()
}

/// Load and build the nominal model, and read the trained networks it
/// names, as `dmp check` does; return the sources and diagnostics.
fn diagnose(path: &Path) -> (dmp::diagnostics::Sources, Vec<Diagnostic>) {
    match model::load(path) {
        Ok(src) => match src
            .nominal()
            .and_then(|m| dmp::io::network::scene_networks(&src, &m, &[]))
        {
            Ok(_) => (src.sources.clone(), vec![]),
            Err(d) => (src.sources.clone(), d),
        },
        Err(LoadError::Invalid(src, d)) => (src.sources.clone(), d),
        Err(LoadError::Io(p, e)) => panic!("cannot read {}: {e}", p.display()),
    }
}

fn bad_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir("tests/bad")
        .expect("tests/bad exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "dmp"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_bad_scene_reports_what_it_expects() {
    let files = bad_files();
    assert!(
        files.len() >= 40,
        "the corpus holds {} scenes; it should hold at least 40",
        files.len()
    );
    let bless = std::env::var_os("DMP_BLESS").is_some();
    let mut failures = Vec::new();
    let mut codes = std::collections::BTreeSet::new();
    for f in &files {
        let text = std::fs::read_to_string(f).expect("readable");
        let expected = expectations(&text);
        if expected.is_empty() {
            failures.push(format!("{}: no `// expect:` line", f.display()));
            continue;
        }
        let (sources, diags) = diagnose(f);
        let got: Vec<Expect> = diags
            .iter()
            .map(|d| {
                let (line, col) = sources.line_col(d.span.file, d.span.start);
                Expect {
                    code: d.code.as_str().to_string(),
                    line,
                    col,
                    message: d.message.clone(),
                }
            })
            .collect();
        codes.extend(got.iter().map(|g| g.code.clone()));
        let matches = got.len() == expected.len()
            && got.iter().zip(&expected).all(|(g, e)| {
                g.code == e.code
                    && g.line == e.line
                    && g.col == e.col
                    && g.message.contains(&e.message)
            });
        if !matches {
            let shown: Vec<String> = diags.iter().map(|d| sources.plain(d)).collect();
            failures.push(format!(
                "{}:\n  expected {:?}\n  got\n    {}",
                f.display(),
                expected,
                shown.join("\n    ")
            ));
        }
        // The rendered report, as a reviewed snapshot.
        let report = sources.render(&diags, false);
        let snap = f.with_extension("report");
        match std::fs::read_to_string(&snap) {
            Ok(old) if old == report => {}
            _ if bless => std::fs::write(&snap, &report).expect("write snapshot"),
            Ok(_) => failures.push(format!(
                "{}: the report differs from {} (run `DMP_BLESS=1 cargo test --test corpus` and review the diff)",
                f.display(),
                snap.display()
            )),
            Err(_) => failures.push(format!(
                "{}: no snapshot {} (run `DMP_BLESS=1 cargo test --test corpus` and review it)",
                f.display(),
                snap.display()
            )),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad scenes failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
    eprintln!(
        "{} bad scenes, {} diagnostic classes: {:?}",
        files.len(),
        codes.len(),
        codes
    );
}

#[test]
fn every_diagnostic_class_has_a_bad_scene() {
    // The classes the scene-language issue names, and the codes they carry.
    let required = [
        "dmp::syntax",
        "dmp::name::unknown",
        "dmp::name::duplicate",
        "dmp::unit::mismatch",
        "dmp::value::range",
        "dmp::import::missing",
        "dmp::import::cycle",
        "dmp::component::missing",
        "dmp::component::unknown",
        "dmp::shape::mismatch",
        "dmp::group::empty",
    ];
    let mut seen = std::collections::BTreeSet::new();
    for f in bad_files() {
        let text = std::fs::read_to_string(&f).expect("readable");
        for e in expectations(&text) {
            seen.insert(e.code);
        }
    }
    let missing: Vec<&str> = required
        .iter()
        .copied()
        .filter(|c| !seen.contains(*c))
        .collect();
    assert!(missing.is_empty(), "no bad scene expects {missing:?}");
}
