//! Ensembles end to end: a reduced Table 1 case separates the populations,
//! an interrupted ensemble resumes to the same report, and the report does
//! not depend on the number of simulations run at once.

use std::path::{Path, PathBuf};

use dmp::experiment::{self, EnsembleOptions, Report};
use dmp::model;

fn source() -> model::SceneSource {
    let Ok(src) = model::load(Path::new("scenes/sorter_case1.dmp")) else {
        panic!("the sorter loads")
    };
    src
}

fn out(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("dmp-ensemble-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn ensemble(runs: usize, dir: &Path, resume: bool, jobs: usize) -> Report {
    ensemble_with(runs, dir, resume, jobs, false)
}

fn ensemble_with(runs: usize, dir: &Path, resume: bool, jobs: usize, figures: bool) -> Report {
    let opts = EnsembleOptions {
        runs: Some(runs),
        out: dir.to_path_buf(),
        seed: None,
        resume,
        figures,
        ..EnsembleOptions::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .unwrap();
    let src = source();
    let e = pool
        .install(|| experiment::run(&src, &opts, |_, _| {}))
        .unwrap_or_else(|e| panic!("{e}"));
    if figures {
        dmp::figures::draw(&src, &opts, &e).unwrap_or_else(|e| panic!("{e}"));
    }
    e.report
}

fn predictions(r: &Report) -> Vec<(u64, f64, Option<String>)> {
    r.validation
        .iter()
        .map(|j| (j.run, j.predicted, j.region.clone()))
        .collect()
}

/// Width and height of a PNG file.
fn png_size(path: &Path) -> (u32, u32) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let info = reader.info();
    (info.width, info.height)
}

#[test]
fn a_reduced_case_1_separates_soft_from_rigid_cells() {
    let dir = out("case1");
    let r = ensemble_with(40, &dir, false, 2, true);
    let mean = |pop: &str| {
        let v: Vec<f64> = r
            .validation
            .iter()
            .filter(|j| j.population == pop)
            .map(|j| j.predicted)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    eprintln!(
        "40 runs of case 1: error {:.0} % by population, {:.0} % by true k*; mean output soft {:.3}, rigid {:.3}",
        100.0 * r.error_by_population,
        100.0 * r.error_by_true_target,
        mean("soft"),
        mean("rigid")
    );
    assert_eq!((r.train, r.validate), (20, 20));
    assert!(
        mean("rigid") - mean("soft") > 0.5,
        "the network does not separate the populations"
    );
    assert!(
        r.error_by_population <= 0.1,
        "validation error {:.0} %",
        100.0 * r.error_by_population
    );
    for f in [
        "runs.jsonl",
        "network.json",
        "results.json",
        "results.md",
        "timing.json",
    ] {
        assert!(dir.join(f).exists(), "{f} is written");
    }
    // Closed loop: every validation cell was sorted by the network in its
    // time loop. Where a cell ends up is physics, reported as measured; but
    // no cell may end in the chamber the network did not open.
    let g = r.routing.as_ref().expect("the case declares an outcome");
    eprintln!(
        "routing error {:.0} % ({} of 20; {} in no chamber), classification error {:.0} %",
        100.0 * g.error,
        g.wrong,
        g.unrouted,
        100.0 * r.error_by_population
    );
    for j in &r.validation {
        let sent = if j.predicted >= 0.5 { "rigid" } else { "soft" };
        assert!(
            j.region.as_deref().is_none_or(|c| c == sent),
            "run {}: sent to {sent}, ended in {:?}",
            j.run,
            j.region
        );
    }
    assert_eq!(g.against_decision, g.unrouted);
    assert_eq!(g.confusion.iter().flatten().sum::<usize>(), 20);
    // The issue: in closed loop, routing error equals classification error
    // within one cell. Every cell gets into the chamber it is sent to (the
    // chambers are deep enough for the largest rigid ring), so the only
    // routing errors are the network's.
    assert_eq!(g.unrouted, 0, "routing {:?}", g.confusion);
    let classified_wrong = (r.error_by_population * 20.0).round() as usize;
    assert!(
        g.wrong.abs_diff(classified_wrong) <= 1,
        "{} cells in the wrong chamber, {classified_wrong} misclassified",
        g.wrong
    );
    // The figures.
    let fig = dir.join("figures");
    for pop in ["soft", "rigid"] {
        assert_eq!(
            png_size(&fig.join(format!("fingerprint_{pop}.png"))),
            (800, 560)
        );
        // Its data: the time and 11 roots per frame, 15 frames.
        let csv = std::fs::read_to_string(fig.join(format!("fingerprint_{pop}.csv"))).unwrap();
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows.len(), 1 + 15, "{pop}");
        assert!(rows.iter().all(|r| r.split(',').count() == 12), "{pop}");
    }
    for f in ["fit_training.csv", "fit_validation.csv", "loss.csv"] {
        assert!(fig.join(f).is_file(), "{f} beside its figure");
    }
    for f in [
        "fit_training.png",
        "fit_validation.png",
        "loss.png",
        "device_soft.png",
        "device_rigid.png",
    ] {
        let (w, h) = png_size(&fig.join(f));
        assert!(w >= 600 && h >= 150, "{f}: {w} x {h}");
    }
    for f in ["passage_soft.gif", "passage_rigid.gif"] {
        let gif = std::fs::read(fig.join(f)).unwrap();
        assert!(gif.starts_with(b"GIF89a") && gif.len() > 10_000, "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_interrupted_ensemble_resumes_to_the_same_report() {
    let whole = out("whole");
    let a = ensemble(10, &whole, false, 2);
    // Keep five finished runs and half of a sixth, as a kill would leave them.
    let cut = out("cut");
    std::fs::create_dir_all(&cut).unwrap();
    let log = std::fs::read_to_string(whole.join("runs.jsonl")).unwrap();
    let lines: Vec<&str> = log.lines().collect();
    let mut partial = lines[..5].join("\n");
    partial.push('\n');
    partial.push_str(&lines[5][..lines[5].len() / 2]);
    std::fs::write(cut.join("runs.jsonl"), partial).unwrap();
    let b = ensemble(10, &cut, true, 2);
    assert_eq!(predictions(&a), predictions(&b));
    assert_eq!(a.error_by_population, b.error_by_population);
    // The cut row was dropped, not run into by the next one: every row of
    // the resumed log reads back.
    let log = std::fs::read_to_string(cut.join("runs.jsonl")).unwrap();
    assert_eq!(log.lines().count(), 10);
    for l in log.lines() {
        assert!(
            serde_json::from_str::<serde_json::Value>(l).is_ok(),
            "a broken row: {}",
            &l[..l.len().min(80)]
        );
    }
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&cut);
}

#[test]
fn the_report_does_not_depend_on_the_number_of_jobs() {
    let (d1, d2) = (out("j1"), out("j2"));
    let a = ensemble(8, &d1, false, 1);
    let b = ensemble(8, &d2, false, 2);
    assert_eq!(predictions(&a), predictions(&b));
    let _ = std::fs::remove_dir_all(&d1);
    let _ = std::fs::remove_dir_all(&d2);
}

#[test]
fn the_bayes_floor_of_the_overlapping_case_is_22_5_percent() {
    // Case 3: soft k uniform on [4.05, 4.95] fJ, rigid on [4.5, 5.5] fJ.
    let Ok(src) = model::load(Path::new("scenes/sorter_case3.dmp")) else {
        panic!("case 3 loads")
    };
    let pops = ["soft".to_string(), "rigid".to_string()];
    let floor =
        experiment::bayes_floor(&src, None, "k_cell", &pops).expect("both populations are uniform");
    assert!((floor - 0.225).abs() < 1e-9, "floor {floor}");
    // The rule itself: soft below the overlap and in it (where soft's
    // density 1/0.9 fJ⁻¹ beats rigid's 1/1.0), rigid above it.
    let rule = experiment::BayesRule::of(&src, None, "k_cell", &pops).expect("uniform");
    let decide = |k: f64| rule.decide(k * 1e-15);
    assert_eq!(
        (decide(4.2), decide(4.8), decide(4.96), decide(5.4)),
        (0, 0, 1, 1)
    );
    // Case 1's populations do not overlap.
    let Ok(src) = model::load(Path::new("scenes/sorter_case1.dmp")) else {
        panic!("case 1 loads")
    };
    assert_eq!(
        experiment::bayes_floor(&src, None, "k_cell", &pops),
        Some(0.0)
    );
}

#[test]
fn a_corrupt_row_in_the_log_is_redone_and_a_malformed_network_is_refused() {
    let dir = out("corrupt");
    let a = ensemble(4, &dir, false, 2);
    // Shorten run 0's fingerprint: resuming must redo it, not trust it.
    let log = std::fs::read_to_string(dir.join("runs.jsonl")).unwrap();
    let mut rows: Vec<serde_json::Value> = log
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for r in &mut rows {
        if r["run"] == 0 {
            r["fingerprint"] = serde_json::json!([1.0, 2.0, 3.0]);
        }
        // A validation row made by another network: redone, not trusted.
        if r["run"] == 3 {
            r["closed_loop"]["network"] = serde_json::json!("another");
            r["closed_loop"]["region"] = serde_json::json!("nowhere");
        }
    }
    let text: String = rows.iter().map(|r| r.to_string() + "\n").collect();
    std::fs::write(dir.join("runs.jsonl"), text).unwrap();
    let b = ensemble(4, &dir, true, 2);
    assert_eq!(predictions(&a), predictions(&b));
    // A network file whose arrays do not fit its layers is refused on load.
    let mut net: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("network.json")).unwrap()).unwrap();
    net["mlp"]["biases"][1] = serde_json::json!([]);
    std::fs::write(dir.join("bad.json"), net.to_string()).unwrap();
    assert!(dmp::io::network::load(&dir.join("bad.json")).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_network_without_physics_learns_xor_in_the_same_machinery() {
    let Ok(src) = model::load(Path::new("scenes/xor.dmp")) else {
        panic!("xor loads")
    };
    let dir = out("xor");
    let opts = EnsembleOptions {
        runs: None,
        out: dir.clone(),
        seed: None,
        resume: false,
        figures: false,
        ..EnsembleOptions::default()
    };
    let r = experiment::run(&src, &opts, |_, _| {})
        .unwrap_or_else(|e| panic!("{e}"))
        .report;
    assert_eq!((r.train, r.validate), (100, 100));
    assert_eq!(
        r.error_by_population, 0.0,
        "XOR misclassified: {:?}",
        r.confusion
    );
    let _ = std::fs::remove_dir_all(&dir);
}
