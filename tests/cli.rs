//! The `dmp` command as a user meets it: exit codes, outputs on disk, and
//! bit-identical results whatever the thread count.

use std::path::{Path, PathBuf};
use std::process::Command;

fn dmp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(args)
        .env("CI", "1")
        .output()
        .expect("dmp runs")
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("dmp-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

#[test]
fn check_exit_codes_are_0_1_and_2() {
    assert_eq!(
        dmp(&["check", "scenes/soft_disks.dmp"]).status.code(),
        Some(0)
    );
    let bad = dmp(&["check", "tests/bad/unit_mismatch_timestep.dmp"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("dmp::unit::mismatch"));
    assert_eq!(dmp(&["check", "no/such/file.dmp"]).status.code(), Some(2));
    assert_eq!(dmp(&["check", "--no-such-flag"]).status.code(), Some(2));
}

fn read(dir: &Path, file: &str) -> Vec<u8> {
    std::fs::read(dir.join(file)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(file).display()))
}

#[test]
fn run_writes_its_outputs_and_does_not_depend_on_threads() {
    let (a, b) = (tmp("t1"), tmp("t2"));
    for (dir, threads) in [(&a, "1"), (&b, "2")] {
        let out = dmp(&[
            "run",
            "scenes/chain_3d.dmp",
            "--steps",
            "600",
            "--threads",
            threads,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for f in ["trajectory.xyz", "signals/tips.csv"] {
        assert_eq!(
            read(&a, f),
            read(&b, f),
            "{f} differs between 1 and 2 threads"
        );
    }
    let summary: serde_json::Value = serde_json::from_slice(&read(&a, "summary.json")).unwrap();
    assert_eq!(summary["status"], "ok");
    assert_eq!(summary["steps_done"], 600);
    let xyz = String::from_utf8(read(&a, "trajectory.xyz")).unwrap();
    // Frames at step 0, every 100 us (500 steps), and the last step (600).
    assert_eq!(
        xyz.lines()
            .filter(|l| l.contains("Properties=species"))
            .count(),
        3
    );
    // No temporary file is left behind.
    assert!(std::fs::read_dir(&a).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains(".tmp")));
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn a_failed_run_keeps_what_it_computed_and_says_why() {
    let dir = tmp("blowup");
    let scene = dir.with_extension("dmp");
    std::fs::write(
        &scene,
        r#"
scene blowup {
  dimension 2
  timestep 1 ms
  steps 1000
  trajectory 1 ms
}
type bead { mass 1e-15 kg }
line pair { from (0 um, 0 um); to (1 um, 0 um); count 2; type bead }
bond harmonic along pair { k 1 N/m }
particle other { at (0.2 um, 0.1 um); type bead }
pair soft push between all, all { A 1e-12 J; rc 2 um; exclude bonded }
"#,
    )
    .unwrap();
    let out = dmp(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("step") && err.contains("smaller `timestep`"),
        "{err}"
    );
    let summary: serde_json::Value = serde_json::from_slice(&read(&dir, "summary.json")).unwrap();
    assert_eq!(summary["status"], "failed");
    let done = summary["steps_done"].as_u64().unwrap();
    assert!(done < 1000);
    let xyz = String::from_utf8(read(&dir, "trajectory.xyz")).unwrap();
    assert!(
        xyz.lines()
            .filter(|l| l.contains("Properties=species"))
            .count() as u64
            >= done.max(1)
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&scene);
}

#[test]
fn an_ensemble_killed_midway_resumes_to_the_same_report() {
    // 12 runs of case 1 (6 train, 6 validate in closed loop), one job at a
    // time; the process is killed (SIGKILL) once some runs are logged.
    let args = |out: &Path| -> Vec<String> {
        [
            "ensemble",
            "scenes/sorter_case1.dmp",
            "--runs",
            "12",
            "--jobs",
            "1",
            "--no-figures",
            "-q",
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([out.display().to_string()])
        .collect()
    };
    let whole = tmp("ens-whole");
    let a = dmp(&args(&whole).iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));

    // Killed among the training runs (3 logged), then among the validation
    // runs (8 logged: these rows carry the trained network's hash).
    for (k, at) in [3usize, 8].into_iter().enumerate() {
        let cut = tmp(&format!("ens-cut{k}"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_dmp"))
            .args(args(&cut))
            .env("CI", "1")
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("dmp starts");
        // Whole rows only: a row cut by the kill is redone.
        let logged = || {
            std::fs::read_to_string(cut.join("runs.jsonl")).map_or(0, |s| s.matches('\n').count())
        };
        let start = std::time::Instant::now();
        while logged() < at {
            assert!(
                child.try_wait().expect("child state").is_none(),
                "the ensemble finished before it could be killed"
            );
            assert!(start.elapsed().as_secs() < 300, "no run was logged");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        child.kill().expect("kill");
        child.wait().expect("reaped");
        let kept = logged();
        assert!(
            (at..12).contains(&kept),
            "killed with {kept} runs logged, not midway"
        );
        assert!(
            !cut.join("results.json").exists(),
            "no report before the end"
        );

        let mut resumed = args(&cut);
        resumed.push("--resume".into());
        let b = dmp(&resumed.iter().map(|s| s.as_str()).collect::<Vec<_>>());
        assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
        // Quiet: nothing on standard output; the count is in timing.json.
        assert!(
            b.stdout.is_empty(),
            "-q printed {}",
            String::from_utf8_lossy(&b.stdout)
        );
        let timing: serde_json::Value =
            serde_json::from_slice(&read(&cut, "timing.json")).expect("timing.json");
        assert_eq!(
            timing["simulated"],
            12 - kept,
            "the resumed ensemble redid runs already logged ({kept} were)"
        );
        assert_eq!(read(&whole, "results.json"), read(&cut, "results.json"));
        assert_eq!(read(&whole, "network.json"), read(&cut, "network.json"));
        let _ = std::fs::remove_dir_all(&cut);
    }
    // The trained network sorts one new cell in closed loop, and the run
    // says which chamber (outcome region) the cell ended in.
    let one = tmp("ens-one");
    let net = whole.join("network.json");
    let r = dmp(&[
        "run",
        "scenes/sorter_case1.dmp",
        "--network",
        net.to_str().unwrap(),
        "--no-trajectory",
        "--out",
        one.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let said = String::from_utf8_lossy(&r.stdout);
    let summary: serde_json::Value = serde_json::from_slice(&read(&one, "summary.json")).unwrap();
    // The nominal cell is soft (k = 2 fJ): the network opens the upper gate.
    assert_eq!(summary["outcome"]["region"], "soft", "{said}");
    assert!(said.contains("outcome: region `soft`"), "{said}");
    let _ = std::fs::remove_dir_all(&one);
    let _ = std::fs::remove_dir_all(&whole);
}

#[test]
fn completions_and_manual_pages_come_from_the_commands_definitions() {
    for shell in ["bash", "zsh", "fish"] {
        let o = dmp(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{shell}");
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("ensemble") && text.contains("resume"),
            "{shell}: {text}"
        );
    }
    assert_eq!(dmp(&["completions", "tcsh"]).status.code(), Some(2));
    let dir = tmp("man");
    let o = dmp(&["man", "--out", dir.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for page in ["dmp.1", "dmp-run.1", "dmp-ensemble.1", "dmp-check.1"] {
        let text = String::from_utf8(read(&dir, page)).unwrap();
        assert!(
            text.starts_with(".ie") || text.contains(".TH"),
            "{page} is roff"
        );
    }
    let one = dmp(&["man"]);
    assert!(String::from_utf8_lossy(&one.stdout).contains(".TH dmp 1"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_reads_standard_input_and_speaks_json() {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(["check", "-"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("dmp runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(&std::fs::read("scenes/xor.dmp").unwrap())
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("scene `xor`"));

    let o = dmp(&[
        "check",
        "--json",
        "scenes/xor.dmp",
        "tests/bad/unit_mismatch_timestep.dmp",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON document");
    assert_eq!(v[0]["status"], "ok");
    assert_eq!(v[0]["scene"], "xor");
    assert_eq!(v[1]["status"], "errors");
    let d = &v[1]["diagnostics"][0];
    assert_eq!(d["code"], "dmp::unit::mismatch");
    assert!(d["line"].as_u64().unwrap() > 0 && d["column"].as_u64().unwrap() > 0);
    assert!(o.stderr.is_empty(), "JSON mode prints nothing else");
    let o = dmp(&["check", "--json", "no/such/file.dmp"]);
    assert_eq!(o.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v[0]["status"], "unreadable");
}

#[test]
fn output_into_a_closed_pipe_ends_quietly() {
    // `dmp model … | head -c 1`: the reader goes away early.
    let mut child = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(["model", "scenes/sorter_case1.dmp"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("dmp runs");
    let mut out = child.stdout.take().unwrap();
    let mut one = [0u8; 1];
    std::io::Read::read_exact(&mut out, &mut one).unwrap();
    drop(out);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn run_json_prints_the_summary_it_writes() {
    let dir = tmp("json-run");
    let o = dmp(&[
        "run",
        "scenes/tether_switch.dmp",
        "--steps",
        "200",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let printed: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    let written: serde_json::Value = serde_json::from_slice(&read(&dir, "summary.json")).unwrap();
    assert_eq!(printed, written);
    assert_eq!(printed["status"], "ok");
    assert_eq!(printed["steps_done"], 200);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bench_runs_from_any_folder_on_its_built_in_scenes() {
    // Away from the repository (current dir /tmp), the built-in sorter
    // and dam break are timed (its import resolved to the built-in
    // include), at their smallest: no soft disks, a 200-particle dam
    // break, one repetition.
    let dir = tmp("bench-away");
    std::fs::create_dir_all(&dir).unwrap();
    let bench = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_dmp"))
            .args(["bench", "--sizes", "0", "--repeats", "1"])
            .args(args)
            .current_dir(&dir)
            .output()
            .expect("dmp runs")
    };
    let o = bench(&["--sph-sizes", "200"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        out.contains("sorter") && out.contains("SPH dam break 200"),
        "{out}"
    );
    // Another scene is still named by its option; one that cannot be read
    // is exit 2 and says which.
    let o = bench(&["--sph-sizes", "0", "--sorter", "no/such.dmp"]);
    assert_eq!(o.status.code(), Some(2), "an unreadable file is exit 2");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no/such.dmp") && err.contains("--sorter"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
