//! `dmp run --checkpoint-every` and `--restart`: a run stopped at a
//! checkpoint and continued from it ends bit for bit where an uninterrupted
//! run ends (its last checkpoint, every float of the state; its summary but
//! for the timing; its signals and trajectory files byte for byte), and a
//! checkpoint of another run is refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn dmp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(args)
        .env("CI", "1")
        .output()
        .expect("dmp runs")
}

fn ok(args: &[&str]) {
    let o = dmp(args);
    assert!(
        o.status.success(),
        "dmp {}: {:?}\n{}",
        args.join(" "),
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("dmp-restart-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn json(path: &Path) -> serde_json::Value {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_slice(&bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every file under `dir` but the checkpoint and the summary (compared as
/// values), relative to it, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap().map(Result::unwrap) {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.retain(|p| {
        let name = p.to_string_lossy();
        // A checkpoint being written when its run was killed leaves its
        // temporary file; the one in place is whole.
        name != "checkpoint.json"
            && name != "summary.json"
            && name != ".dmp.lock"
            && !name.starts_with("checkpoint.json.tmp")
    });
    out.sort();
    out
}

/// Run `scene` for `steps` steps at once into A, and into B for `first`
/// steps then restarted from its checkpoint to `steps`, checkpointing every
/// `every` (a time) and passing `extra` to every run; then compare.
fn same_as_uninterrupted(
    name: &str,
    scene: &str,
    first: u64,
    steps: u64,
    every: &str,
    extra: &[&str],
) -> serde_json::Value {
    let (a, b) = (tmp(&format!("{name}-a")), tmp(&format!("{name}-b")));
    let (a_s, b_s) = (a.to_str().unwrap(), b.to_str().unwrap());
    let (n1, n) = (first.to_string(), steps.to_string());
    let mut whole = vec!["run", scene, "--quiet", "--out", a_s, "--steps", &n];
    whole.extend(["--checkpoint-every", every]);
    whole.extend(extra);
    ok(&whole);
    let mut part = vec!["run", scene, "--quiet", "--out", b_s, "--steps", &n1];
    part.extend(["--checkpoint-every", every]);
    part.extend(extra);
    ok(&part);
    let stopped = json(&b.join("checkpoint.json"));
    assert_eq!(
        stopped["engine"]["step"], first,
        "{name}: the checkpoint is at the first run's end"
    );
    let ckpt = b.join("checkpoint.json");
    let mut rest = vec!["run", scene, "--quiet", "--out", b_s, "--steps", &n];
    rest.extend(["--checkpoint-every", every]);
    rest.extend(["--restart", ckpt.to_str().unwrap()]);
    rest.extend(extra);
    ok(&rest);
    compare(name, &a, &b, steps);
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
    stopped
}

/// Compare the outputs of the uninterrupted run in `a` with those of the
/// restarted one in `b`, both ended at `steps`.
fn compare(name: &str, a: &Path, b: &Path, steps: u64) {
    // The state at the last checkpoint, every float as its bits or as a
    // number that reads back exactly.
    let (ca, cb) = (
        json(&a.join("checkpoint.json")),
        json(&b.join("checkpoint.json")),
    );
    assert_eq!(
        ca["engine"]["step"], steps,
        "{name}: the last checkpoint is at the end"
    );
    assert!(
        ca["engine"] == cb["engine"],
        "{name}: the engine's state differs at step {steps}"
    );
    assert_eq!(ca["energy_initial"], cb["energy_initial"]);
    assert_eq!(ca["provenance"], cb["provenance"]);

    // The summary but for the timing.
    let strip = |mut v: serde_json::Value| {
        let o = v.as_object_mut().unwrap();
        for k in ["wall_seconds", "particle_steps_per_second"] {
            assert!(o.remove(k).is_some(), "{k}");
        }
        v
    };
    let (sa, sb) = (
        strip(json(&a.join("summary.json"))),
        strip(json(&b.join("summary.json"))),
    );
    assert_eq!(sa["steps_done"], steps);
    assert!(sa == sb, "{name}: the summaries differ:\n{sa:#}\n{sb:#}");

    // Signals and trajectories, byte for byte.
    let (fa, fb) = (files(a), files(b));
    assert_eq!(fa, fb, "{name}: the same files");
    assert!(!fa.is_empty());
    for f in &fa {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{name}: {} differs", f.display());
    }
    // No temporary file is left.
    assert!(
        fa.iter().all(|f| !f.to_string_lossy().contains(".tmp")),
        "{fa:?}"
    );
}

/// A chain in a Langevin bath: the noise is a function of the step, the
/// neighbour list is rebuilt as the chain moves, the end-to-end sensor
/// records; the first run ends between two trajectory frames.
#[test]
fn polymer_in_a_bath_restarts_bit_for_bit() {
    // 130 steps of 1.7 µs between checkpoints; frames every 100 steps (the
    // first run's last frame, at 1040, is not one of them: its .vtu file is
    // removed by the restart).
    same_as_uninterrupted(
        "polymer",
        "scenes/polymer.dmp",
        1040,
        2080,
        "221us",
        &["--format", "xyz,dump,vtu,csv,npy"],
    );
}

/// Tethered oscillators with drag: the first run stops before the switch
/// at 2 ms, the restarted one applies it; the sensors' frames continue.
#[test]
fn tether_switch_restarts_bit_for_bit_across_its_switch() {
    same_as_uninterrupted(
        "tether",
        "scenes/tether_switch.dmp",
        30_000,
        60_000,
        "1.5ms",
        &["--trajectory-every", "5000", "--format", "xyz,dump"],
    );
}

/// A capsule of rigid bonds pushed by the walls a trained policy drives
/// (its outputs held between fires, the drives reading them): restarted
/// between two fires of the policy.
#[test]
fn peristalsis_with_its_policy_restarts_bit_for_bit() {
    same_as_uninterrupted(
        "peristalsis",
        "scenes/peristalsis.dmp",
        6_000,
        12_000,
        "30ms",
        &["--trajectory-every", "2000"],
    );
}

/// Droplets freezing: particles change type (`transition`), moving into
/// other kernels and fixes and bonding to their neighbours, before and
/// after the checkpoint.
#[test]
fn freezing_droplet_restarts_bit_for_bit_across_its_transitions() {
    let stopped = same_as_uninterrupted(
        "freezing",
        "scenes/freezing_droplet.dmp",
        2_000,
        4_000,
        "100ms",
        &["--trajectory-every", "500", "--format", "xyz,dump,vtu"],
    );
    let done = stopped["engine"]["stats"]["transitions"].as_u64().unwrap();
    assert!(done > 0, "particles froze before the checkpoint");
}

/// A run restarted from the checkpoint of its last step runs no step and
/// writes the same files, the last trajectory frame (off the interval)
/// included.
#[test]
fn a_restart_at_the_last_step_writes_the_same_files() {
    let dir = tmp("last");
    let d = dir.to_str().unwrap();
    let args = [
        "run",
        "scenes/tether_switch.dmp",
        "--quiet",
        "--out",
        d,
        "--steps",
        "200",
    ];
    let more = [
        "--checkpoint-every",
        "5us",
        "--trajectory-every",
        "30",
        "--format",
        "xyz,dump",
    ];
    ok(&[&args[..], &more[..]].concat());
    let before: Vec<Vec<u8>> = ["trajectory.xyz", "trajectory.lammpstrj", "checkpoint.json"]
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    let ckpt = dir.join("checkpoint.json");
    let restart = ["--restart", ckpt.to_str().unwrap()];
    ok(&[&args[..], &more[..], &restart[..]].concat());
    for (f, b) in ["trajectory.xyz", "trajectory.lammpstrj", "checkpoint.json"]
        .iter()
        .zip(&before)
    {
        assert!(&std::fs::read(dir.join(f)).unwrap() == b, "{f} differs");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run killed (SIGKILL) after some checkpoints, restarted from the last
/// one it wrote: its trajectory goes on from the temporary files the
/// killed run left, and everything ends as in a run that was never killed.
#[test]
fn a_run_killed_midway_restarts_from_its_last_checkpoint() {
    let (a, k) = (tmp("killed-a"), tmp("killed-k"));
    let (a_s, k_s) = (a.to_str().unwrap(), k.to_str().unwrap());
    let fmt = ["--format", "xyz,dump", "--checkpoint-every", "170us"];
    let mut child = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args([
            "run",
            "scenes/polymer.dmp",
            "--quiet",
            "--out",
            k_s,
            "--steps",
            "100000000",
        ])
        .args(fmt)
        .env("CI", "1")
        .spawn()
        .expect("dmp runs");
    let ckpt = k.join("checkpoint.json");
    let start = std::time::Instant::now();
    loop {
        let step = std::fs::read(&ckpt)
            .ok()
            .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
            .and_then(|v| v["engine"]["step"].as_u64());
        if step.is_some_and(|s| s >= 300) {
            break;
        }
        assert!(
            start.elapsed().as_secs() < 120,
            "no checkpoint after 2 minutes"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be killed"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().expect("kill");
    child.wait().unwrap();
    let stopped = json(&ckpt)["engine"]["step"].as_u64().unwrap();
    assert_eq!(stopped % 100, 0);
    assert!(
        !k.join("trajectory.xyz").exists(),
        "the killed run renamed nothing"
    );
    let steps = stopped + 300;
    let n = steps.to_string();
    let mut whole = vec![
        "run",
        "scenes/polymer.dmp",
        "--quiet",
        "--out",
        a_s,
        "--steps",
        &n,
    ];
    whole.extend(fmt);
    ok(&whole);
    let mut rest = vec![
        "run",
        "scenes/polymer.dmp",
        "--quiet",
        "--out",
        k_s,
        "--steps",
        &n,
    ];
    rest.extend(fmt);
    rest.extend(["--restart", ckpt.to_str().unwrap()]);
    ok(&rest);
    compare("killed", &a, &k, steps);
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&k);
}

/// A checkpoint of another scene, or of the scene with other overrides, is
/// refused with exit code 2 before anything is written.
#[test]
fn a_checkpoint_of_another_run_is_refused() {
    let dir = tmp("refuse");
    let d = dir.to_str().unwrap();
    ok(&[
        "run",
        "scenes/tether_switch.dmp",
        "--quiet",
        "--out",
        d,
        "--steps",
        "200",
        "--checkpoint-every",
        "5us",
    ]);
    let ckpt = dir.join("checkpoint.json");
    let c = ckpt.to_str().unwrap();
    let other = tmp("refuse-other");
    let o = other.to_str().unwrap();
    let cases: [(&[&str], &str); 4] = [
        (
            &["run", "scenes/polymer.dmp", "--out", o, "--restart", c],
            "another run",
        ),
        (
            &[
                "run",
                "scenes/tether_switch.dmp",
                "--out",
                o,
                "--restart",
                c,
                "--set",
                "k=0.02 N/m",
            ],
            "other --set overrides",
        ),
        (
            &[
                "run",
                "scenes/tether_switch.dmp",
                "--out",
                o,
                "--restart",
                c,
                "--seed",
                "4",
            ],
            "seed",
        ),
        (
            &[
                "run",
                "scenes/tether_switch.dmp",
                "--out",
                o,
                "--restart",
                c,
                "--run-index",
                "1",
            ],
            "run index",
        ),
    ];
    for (args, why) in cases {
        let r = dmp(args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(why), "{args:?}: {err}");
        assert!(!other.exists(), "{args:?}: nothing is written");
    }
    // A checkpoint past the steps of the run.
    let r = dmp(&[
        "run",
        "scenes/tether_switch.dmp",
        "--out",
        d,
        "--steps",
        "100",
        "--restart",
        c,
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("past the 100 steps"));
    // Not a checkpoint at all.
    let r = dmp(&[
        "run",
        "scenes/tether_switch.dmp",
        "--out",
        o,
        "--restart",
        "scenes/tether_switch.dmp",
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("cannot read the checkpoint"));
    // An interval that is not a time.
    let r = dmp(&[
        "run",
        "scenes/tether_switch.dmp",
        "--out",
        o,
        "--checkpoint-every",
        "5um",
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("not a unit of time"));
    let _ = std::fs::remove_dir_all(&dir);
}
