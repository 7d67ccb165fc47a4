//! Ensembles and training across ranks give what one process gives: a
//! reduced sorter ensemble and a reduced reinforcement-learning training,
//! byte for byte (`results.json`, the network or policy, the log as a set
//! of rows) against one process with `--jobs 2`.
//!
//! Twice: with ranks as threads of this process (`cluster::Mesh`, always),
//! and under `mpirun` with the binary built with `--features mpi` (skipped
//! otherwise, required with `DMP_REQUIRE_MPI=1`, which CI sets), where a
//! rank is also killed mid-ensemble and `--resume` on 2 ranks ends where
//! the uninterrupted run did.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;

use dmp::cluster::{self, Link, Mesh};
use dmp::experiment::{self, EnsembleOptions};
use dmp::model;

fn out(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("dmp-mpi-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

/// The reduced tube of `tests/learning.rs`: 3 segments, 60 ms, 6 episodes
/// in batches of 3, one evaluation episode per controller.
fn reduced_tube() -> String {
    let text = std::fs::read_to_string("scenes/peristalsis.dmp").unwrap();
    let mut text = text;
    for (from, to) in [
        ("duration 0.5 s", "duration 60 ms"),
        ("param N = 10", "param N = 3"),
        (
            "layer input  { from bolus, walls }               // 1 + 10 channels",
            "layer input  { from bolus, walls }",
        ),
        (
            "layer output { size 10; activation logistic }    // one per segment",
            "layer output { size 3; activation logistic }",
        ),
        ("episodes 200", "episodes 6"),
        ("batch 8", "batch 3"),
        ("evaluate 20", "evaluate 1"),
    ] {
        assert!(
            text.contains(from),
            "scenes/peristalsis.dmp has no `{from}`"
        );
        text = text.replace(from, to);
    }
    text
}

/// The files that must be the same, the log's rows sorted (they are
/// written in the order runs finish).
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let (log, net) = if dir.join("episodes.jsonl").exists() {
        ("episodes.jsonl", "policy.json")
    } else {
        ("runs.jsonl", "network.json")
    };
    let mut out = Vec::new();
    for f in ["results.json", net] {
        let bytes =
            std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(f).display()));
        out.push((f.to_string(), bytes));
    }
    let text = std::fs::read_to_string(dir.join(log)).unwrap();
    let mut rows: Vec<&str> = text.lines().collect();
    rows.sort_unstable();
    out.push((log.to_string(), rows.join("\n").into_bytes()));
    out
}

fn same(a: &Path, b: &Path, what: &str) {
    for ((name, x), (_, y)) in files(a).iter().zip(files(b)) {
        assert!(*x == y, "{name} differs: {what}");
    }
}

/// Run the experiment of `src` on `ranks` ranks as threads (rank 0 with
/// `jobs` threads, the others one each), or alone with `ranks` = 1.
fn on_threads(src: &model::SceneSource, dir: &Path, runs: usize, ranks: usize, jobs: usize) {
    let mut mesh = Mesh::new(ranks).into_iter();
    let root: Arc<dyn Link> = Arc::new(mesh.next().expect("rank 0"));
    let learns = src
        .nominal()
        .map(|m| m.experiments.is_empty())
        .unwrap_or(false);
    let opts = EnsembleOptions {
        runs: Some(runs),
        out: dir.to_path_buf(),
        ranks: (ranks > 1).then(|| root.clone()),
        ..EnsembleOptions::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .unwrap();
    std::thread::scope(|s| {
        for w in mesh {
            s.spawn(move || experiment::ranks::serve(Ok(src), &w, 1));
        }
        let ran = pool.install(|| {
            if learns {
                experiment::learning::run(src, &opts, |_, _| {}).map(|_| ())
            } else {
                experiment::run(src, &opts, |_, _| {}).map(|_| ())
            }
        });
        cluster::quit(root.as_ref());
        ran.unwrap_or_else(|e| panic!("{e}"));
    });
}

fn sorter() -> model::SceneSource {
    model::load(Path::new("scenes/sorter_case1.dmp")).unwrap_or_else(|e| panic!("{e:?}"))
}

fn tube(dir: &Path) -> (PathBuf, model::SceneSource) {
    let scene = dir.join("tube.dmp");
    std::fs::write(&scene, reduced_tube()).unwrap();
    let src = model::load(&scene).unwrap_or_else(|e| panic!("{e:?}"));
    (scene, src)
}

#[test]
fn an_ensemble_on_three_ranks_as_threads_is_the_ensemble_of_one_process() {
    let dir = out("threads-sorter");
    let src = sorter();
    on_threads(&src, &dir.join("one"), 8, 1, 2);
    on_threads(&src, &dir.join("three"), 8, 3, 1);
    same(
        &dir.join("one"),
        &dir.join("three"),
        "3 ranks against --jobs 2",
    );
}

#[test]
fn a_training_on_three_ranks_as_threads_is_the_training_of_one_process() {
    let dir = out("threads-tube");
    let (_, src) = tube(&dir);
    on_threads(&src, &dir.join("one"), 6, 1, 2);
    on_threads(&src, &dir.join("three"), 6, 3, 1);
    same(
        &dir.join("one"),
        &dir.join("three"),
        "3 ranks against --jobs 2",
    );
}

/// `mpirun` and the dmp built with `--features mpi`, if this test was; a
/// skip (or with `DMP_REQUIRE_MPI=1`, a failure) otherwise.
fn mpirun() -> Option<PathBuf> {
    let required = std::env::var_os("DMP_REQUIRE_MPI").is_some();
    let found = Command::new("mpirun")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if cfg!(feature = "mpi") && found {
        return Some(PathBuf::from(env!("CARGO_BIN_EXE_dmp")));
    }
    let why = if found {
        "this test was built without --features mpi"
    } else {
        "no mpirun"
    };
    assert!(!required, "DMP_REQUIRE_MPI is set but {why}");
    eprintln!("skipped: {why} (cargo test --release --features mpi --test mpi runs it)");
    None
}

/// `dmp ensemble SCENE --out OUT ARGS` on `ranks` ranks (one process
/// without mpirun when `ranks` is 0).
fn launch(dmp: &Path, ranks: usize, scene: &Path, out: &Path, args: &[&str]) -> Command {
    let mut c = if ranks == 0 {
        Command::new(dmp)
    } else {
        let mut c = Command::new("mpirun");
        c.args([
            "--allow-run-as-root",
            "--oversubscribe",
            "-np",
            &ranks.to_string(),
        ])
        .arg(dmp);
        c
    };
    c.arg("ensemble")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .args(["--no-figures", "--quiet"])
        .args(args)
        // A marker by which a test finds the ranks of this job.
        .env("DMP_MPI_TEST", out);
    c
}

fn ok(mut c: Command) {
    let o = c.output().expect("the command starts");
    assert!(
        o.status.success(),
        "{c:?}: {}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn mpirun_on_three_ranks_gives_the_outputs_of_one_process() {
    let Some(dmp) = mpirun() else { return };
    let dir = out("mpirun");
    let sorter = Path::new("scenes/sorter_case1.dmp");
    ok(launch(
        &dmp,
        0,
        sorter,
        &dir.join("sorter-one"),
        &["--runs", "12", "--jobs", "2"],
    ));
    ok(launch(
        &dmp,
        3,
        sorter,
        &dir.join("sorter-three"),
        &["--runs", "12", "--jobs", "1"],
    ));
    same(
        &dir.join("sorter-one"),
        &dir.join("sorter-three"),
        "mpirun -np 3 against --jobs 2",
    );
    let (scene, _) = tube(&dir);
    ok(launch(
        &dmp,
        0,
        &scene,
        &dir.join("tube-one"),
        &["--jobs", "2"],
    ));
    ok(launch(
        &dmp,
        3,
        &scene,
        &dir.join("tube-three"),
        &["--jobs", "1"],
    ));
    same(
        &dir.join("tube-one"),
        &dir.join("tube-three"),
        "mpirun -np 3 against --jobs 2",
    );
}

/// The pid of rank `rank` of the job writing into `out`, from the
/// processes' environments.
fn rank_pid(out: &Path, rank: usize) -> Option<u32> {
    let marker = format!("DMP_MPI_TEST={}", out.display());
    let want = format!("OMPI_COMM_WORLD_RANK={rank}");
    std::fs::read_dir("/proc").ok()?.flatten().find_map(|e| {
        let pid: u32 = e.file_name().to_str()?.parse().ok()?;
        let env = std::fs::read(e.path().join("environ")).ok()?;
        let vars: Vec<&[u8]> = env.split(|&b| b == 0).collect();
        let has = |s: &str| vars.contains(&s.as_bytes());
        (has(&marker) && has(&want)).then_some(pid)
    })
}

/// Kill rank `victim` of a 2-rank ensemble once a few runs are logged,
/// then `--resume` on `ranks` ranks: the outputs of one process.
fn kill_then_resume(victim: usize, ranks: usize) {
    let Some(dmp) = mpirun() else { return };
    let dir = out(&format!("kill-{victim}"));
    let sorter = Path::new("scenes/sorter_case1.dmp");
    ok(launch(
        &dmp,
        0,
        sorter,
        &dir.join("one"),
        &["--runs", "12", "--jobs", "2"],
    ));
    let cut = dir.join("cut");
    let mut job = launch(&dmp, 2, sorter, &cut, &["--runs", "12", "--jobs", "1"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("mpirun starts");
    let logged =
        || std::fs::read_to_string(cut.join("runs.jsonl")).map_or(0, |t| t.lines().count());
    let start = std::time::Instant::now();
    while logged() < 3 {
        assert!(start.elapsed().as_secs() < 300, "no runs were logged");
        assert!(
            job.try_wait().unwrap().is_none(),
            "the job ended before it was killed"
        );
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let pid = rank_pid(&cut, victim).expect("the rank is running");
    let killed = Command::new("kill")
        .args(["-KILL", &pid.to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = job.wait().unwrap();
    assert!(!status.success(), "a dead rank ends the job with an error");
    let kept = logged();
    assert!(
        (3..12).contains(&kept),
        "{kept} runs were logged before the kill"
    );
    ok(launch(
        &dmp,
        ranks,
        sorter,
        &cut,
        &["--runs", "12", "--jobs", "1", "--resume"],
    ));
    same(
        &dir.join("one"),
        &cut,
        &format!("killed, then resumed on {ranks} ranks, against one process"),
    );
    let summary = std::fs::read_to_string(cut.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"ok\""), "{summary}");
}

#[test]
fn a_rank_killed_mid_ensemble_ends_the_job_and_resume_on_two_ranks_ends_as_one_process() {
    kill_then_resume(1, 2);
}

#[test]
fn rank_0_killed_ends_the_job_and_resume_on_three_ranks_ends_as_one_process() {
    // Its lock is left behind and taken over: its process is gone.
    kill_then_resume(0, 3);
}

#[test]
fn a_dmp_without_mpi_launched_on_several_ranks_refuses_to_start() {
    if cfg!(feature = "mpi") {
        return;
    }
    let dir = out("refused");
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(["ensemble", "scenes/sorter_case1.dmp", "--quiet", "--out"])
        .arg(dir.join("e"))
        .env("OMPI_COMM_WORLD_SIZE", "3")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("one of 3 ranks") && err.contains("--features mpi"),
        "{err}"
    );
    // Nothing was written: every rank would have run the whole ensemble.
    assert!(!dir.join("e").exists());
}
