//! `dmp bench --vs-lammps --quick`: with `lmp` (skipped without it, unless
//! DMP_REQUIRE_LAMMPS=1), both engines timed on the same steps and atoms,
//! with ratios, targets and memory; without it, dmp's side alone and a
//! note saying why.

use std::path::PathBuf;
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target/bench-vs-lammps-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch folder");
    d
}

fn lammps() -> bool {
    let ok = Command::new("lmp")
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("DMP_REQUIRE_LAMMPS").is_none_or(|v| v != "1"),
            "DMP_REQUIRE_LAMMPS=1 but `lmp` does not run (apt-get install lammps)"
        );
        println!("note: LAMMPS (`lmp`) is not installed: skipped");
    }
    ok
}

/// The quick comparison, one repeat, from a folder away from the
/// repository (the inputs are built in).
fn quick(dir: &std::path::Path, path: Option<&str>) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_dmp"));
    c.args(["bench", "--vs-lammps", "--quick", "--repeats", "1"])
        .args(["--sorter-steps", "500", "--steps", "100"])
        .arg("--json")
        .arg(dir.join("vs.json"))
        .arg("--csv")
        .arg(dir.join("vs.csv"))
        .current_dir(dir);
    if let Some(p) = path {
        c.env("PATH", p);
    }
    c.output().expect("dmp runs")
}

#[test]
fn quick_comparison_with_lammps() {
    if !lammps() {
        return;
    }
    let dir = scratch("with");
    let o = quick(&dir, None);
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("vs.json")).expect("json written"))
            .expect("json");
    assert!(doc["lammps"]["version"].as_str().is_some(), "{doc}");
    let rows = doc["rows"].as_array().expect("rows");
    // The sorter and the 1e4 gas, one core pinned, then all cores (on a
    // machine with more than one).
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert_eq!(rows.len(), if cores > 1 { 4 } else { 2 }, "{out}");
    for r in rows {
        let steps = r["steps"].as_u64().expect("steps");
        assert_eq!(steps, if r["work"] == "sorter" { 500 } else { 100 });
        let n = r["particles"].as_u64().expect("particles");
        assert_eq!(n, if r["work"] == "sorter" { 1018 } else { 10_000 });
        for engine in ["lammps", "dmp"] {
            let s = &r[engine];
            let t = s["loop_seconds"][0].as_f64().expect("a loop time");
            assert!(t > 0.0 && t < 60.0, "{engine}: {t}");
            // Each engine's process has its own peak memory: more than a
            // megabyte, less than a gigabyte for 10,000 particles.
            let rss = s["max_rss_bytes"][0].as_u64().expect("rss");
            assert!(rss > 1 << 20 && rss < 1 << 30, "{engine}: {rss}");
        }
        let sections = r["lammps"]["breakdown"][0].as_array().expect("breakdown");
        assert!(sections.iter().any(|s| s[0] == "Pair"), "{sections:?}");
    }
    for want in [
        "sorter (LAMMPS model)",
        "soft disks 1e4",
        "speed-up",
        "µs/step",
        "ns/particle-step",
        "dmp ≥ 5× LAMMPS per step, one core",
        "dmp ≥ 2× LAMMPS per particle-step, one core",
        "memory per particle beside LAMMPS's",
        // LAMMPS's own breakdown of its loop: the sorter spends in bonds
        // and angles too.
        "LAMMPS's loop, sorter (LAMMPS model), one core: Pair ",
        "Bond ",
    ] {
        assert!(out.contains(want), "{want}:\n{out}");
    }
    // A verdict for each comparison with LAMMPS, met or not.
    let verdicts = out
        .lines()
        .filter(|l| l.starts_with("[met]") || l.starts_with("[NOT met]"))
        .count();
    assert_eq!(verdicts, 2, "{out}");
    let csv = std::fs::read_to_string(dir.join("vs.csv")).expect("csv written");
    assert_eq!(csv.lines().count(), rows.len() + 1, "{csv}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_lammps_dmp_alone_with_a_note() {
    let dir = scratch("without");
    // A PATH without `lmp` (dmp's worker is its own executable, by path).
    let o = quick(&dir, Some("/nonexistent"));
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    assert!(
        err.contains("`lmp`") && err.contains("not on the PATH") && err.contains("--lmp"),
        "{err}"
    );
    assert!(out.contains("LAMMPS not run"), "{out}");
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("vs.json")).expect("json written"))
            .expect("json");
    assert!(doc["lammps"].is_null());
    for r in doc["rows"].as_array().expect("rows") {
        assert!(r["lammps"].is_null());
        assert!(r["dmp"]["loop_seconds"][0]
            .as_f64()
            .is_some_and(|t| t > 0.0));
    }
    // A named executable that is not there is a usage error.
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(["bench", "--vs-lammps", "--quick", "--lmp", "no/such/lmp"])
        .current_dir(&dir)
        .output()
        .expect("dmp runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no/such/lmp"));
    let _ = std::fs::remove_dir_all(&dir);
}
