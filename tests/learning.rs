//! Reinforcement learning end to end, on a bead that a policy learns to
//! steer to the origin (`tests/learning/center.dmp`) and on a reduced
//! peristaltic tube: the policy learns (PPO and REINFORCE), the result does
//! not depend on the number of jobs, and an interrupted experiment resumes
//! to the same result.

use std::path::{Path, PathBuf};

use dmp::experiment::learning::{self, Learned};
use dmp::experiment::EnsembleOptions;
use dmp::model;

fn source(path: &Path) -> model::SceneSource {
    match model::load(path) {
        Ok(s) => s,
        Err(model::LoadError::Invalid(src, d)) => {
            panic!("{}", src.sources.render(&d, false))
        }
        Err(e) => panic!("{}: {e:?}", path.display()),
    }
}

fn out(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("dmp-learning-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn learn(
    src: &model::SceneSource,
    dir: &Path,
    episodes: Option<usize>,
    evaluate: Option<usize>,
    jobs: usize,
    resume: bool,
) -> Learned {
    let opts = EnsembleOptions {
        runs: episodes,
        out: dir.to_path_buf(),
        resume,
        evaluate,
        ..EnsembleOptions::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .unwrap();
    pool.install(|| learning::run(src, &opts, |_, _| {}))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn mean_of(l: &Learned, controller: &str) -> f64 {
    l.report
        .evaluation
        .iter()
        .find(|e| e.controller == controller)
        .unwrap_or_else(|| panic!("no {controller}"))
        .mean
}

#[test]
fn a_policy_learns_to_steer_a_bead_to_the_origin() {
    for method in ["ppo", "reinforce"] {
        let text = std::fs::read_to_string("tests/learning/center.dmp").unwrap();
        let text = text.replace("method ppo", &format!("method {method}"));
        let dir = out(&format!("center-{method}"));
        std::fs::create_dir_all(&dir).unwrap();
        let scene = dir.join("center.dmp");
        std::fs::write(&scene, text).unwrap();
        let src = source(&scene);
        let l = learn(&src, &dir.join("out"), None, Some(16), 2, false);
        let (policy, random, ideal) = (
            mean_of(&l, "policy"),
            mean_of(&l, "baseline random"),
            mean_of(&l, "baseline ideal"),
        );
        let first = l.report.curve.first().unwrap().mean_return;
        let last = l.report.curve.last().unwrap().mean_return;
        eprintln!(
            "{method}: batch return {first:e} -> {last:e}; evaluation: policy {policy:e}, random {random:e}, ideal {ideal:e} m"
        );
        // The hand-written steering gains about 1.5 um of the 2 um an
        // episode allows (the start is sometimes within reach of the
        // origin); the learnt one comes within 15 % of it, and random
        // pushes gain a few percent of it.
        assert!(ideal > 1.2e-6, "{method}: ideal {ideal}");
        assert!(
            policy > 0.85 * ideal,
            "{method}: policy {policy} vs ideal {ideal}"
        );
        assert!(
            policy > 5.0 * random.max(0.0),
            "{method}: policy {policy} vs random {random}"
        );
        assert!(last > first, "{method}: the batches' return fell");
    }
}

#[test]
fn a_recurrent_policy_learns_the_same_steering_through_time() {
    // The hidden layer reads its own last fire: the policy is trained by
    // backpropagation through each episode.
    let text = std::fs::read_to_string("tests/learning/center.dmp").unwrap();
    let text = text.replace(
        "layer hidden { size 8; activation tanh }",
        "layer hidden { size 8; activation tanh; recurrent }",
    );
    assert!(text.contains("recurrent"));
    let dir = out("center-recurrent");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("center.dmp");
    std::fs::write(&scene, text).unwrap();
    let src = source(&scene);
    let l = learn(&src, &dir.join("out"), None, Some(16), 2, false);
    assert!(l.policy.mlp.is_recurrent());
    let (policy, ideal) = (mean_of(&l, "policy"), mean_of(&l, "baseline ideal"));
    eprintln!("recurrent: policy {policy:e}, ideal {ideal:e} m");
    assert!(policy > 0.85 * ideal, "policy {policy} vs ideal {ideal}");
}

/// The jobs and resume checks run on a reduced tube: 3 segments, 60 ms.
fn reduced_tube() -> String {
    let text = std::fs::read_to_string("scenes/peristalsis.dmp").unwrap();
    text.replace("duration 0.5 s", "duration 60 ms")
        .replace("param N = 10", "param N = 3")
        .replace(
            "layer input  { from bolus, walls }               // 1 + 10 channels",
            "layer input  { from bolus, walls }",
        )
        .replace(
            "layer output { size 10; activation logistic }    // one per segment",
            "layer output { size 3; activation logistic }",
        )
        .replace("episodes 200", "episodes 6")
        .replace("batch 8", "batch 3")
        .replace("evaluate 20", "evaluate 1")
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for f in [
        "results.json",
        "policy.json",
        "learning_curve.csv",
        "training_returns.csv",
    ] {
        out.push((f.to_string(), std::fs::read(dir.join(f)).unwrap()));
    }
    // The log's rows come in the order they finished: compared as a set.
    let log = std::fs::read_to_string(dir.join("episodes.jsonl")).unwrap();
    let mut rows: Vec<&str> = log.lines().collect();
    rows.sort_unstable();
    out.push(("episodes.jsonl".into(), rows.join("\n").into_bytes()));
    out
}

/// The same checks on a reduced swarm: 4 agents with a network each, 2 s.
fn reduced_swarm() -> String {
    let mut text = std::fs::read_to_string("scenes/chemotaxis.dmp").unwrap();
    for (from, to) in [
        ("duration 30 s", "duration 2 s"),
        ("param n = 16 ", "param n = 4 "),
        ("episodes 400", "episodes 6"),
        ("batch 4", "batch 3"),
        ("evaluate 20", "evaluate 1"),
    ] {
        assert!(text.contains(from), "scenes/chemotaxis.dmp has no `{from}`");
        text = text.replace(from, to);
    }
    text
}

fn scene_source(dir: &Path, text: &str) -> model::SceneSource {
    std::fs::create_dir_all(dir).unwrap();
    let scene = dir.join("scene.dmp");
    std::fs::write(&scene, text).unwrap();
    source(&scene)
}

fn jobs_do_not_matter(name: &str, text: &str) {
    let dir = out(name);
    let src = scene_source(&dir, text);
    let one = learn(&src, &dir.join("one"), None, None, 1, false);
    let two = learn(&src, &dir.join("two"), None, None, 2, false);
    assert_eq!(one.report, two.report);
    // 6 training episodes, then one evaluation episode per controller.
    assert_eq!(one.simulated, 6 + one.report.evaluation.len());
    for ((name, a), (_, b)) in files(&dir.join("one")).iter().zip(files(&dir.join("two"))) {
        assert!(*a == b, "{name} differs between --jobs 1 and --jobs 2");
    }
}

#[test]
fn one_job_and_two_give_the_same_log_policy_and_report() {
    jobs_do_not_matter("jobs", &reduced_tube());
}

#[test]
fn one_job_and_two_give_the_same_log_policy_and_report_with_agents() {
    jobs_do_not_matter("jobs-agents", &reduced_swarm());
}

fn resume_redoes_nothing(name: &str, text: &str) {
    let dir = out(name);
    let src = scene_source(&dir, text);
    let whole = learn(&src, &dir.join("whole"), None, None, 2, false);
    // What a kill leaves: the first four episodes and half of a fifth.
    let cut = dir.join("cut");
    std::fs::create_dir_all(&cut).unwrap();
    let log = std::fs::read_to_string(dir.join("whole/episodes.jsonl")).unwrap();
    let mut rows: Vec<&str> = log.lines().collect();
    rows.sort_by_key(|r| {
        let v: serde_json::Value = serde_json::from_str(r).unwrap();
        v["index"].as_u64().unwrap()
    });
    let mut kept = rows[..4].join("\n");
    kept.push('\n');
    kept.push_str(&rows[4][..rows[4].len() / 2]);
    std::fs::write(cut.join("episodes.jsonl"), kept).unwrap();
    let resumed = learn(&src, &cut, None, None, 2, true);
    assert_eq!(
        resumed.simulated,
        whole.simulated - 4,
        "the four logged episodes are kept"
    );
    assert_eq!(resumed.resumed.as_ref().unwrap().redone_lines, vec![5]);
    assert_eq!(resumed.report, whole.report);
    for ((name, a), (_, b)) in files(&dir.join("whole")).iter().zip(files(&cut)) {
        assert!(*a == b, "{name} differs after --resume");
    }
    // A second resume has nothing left to do.
    let again = learn(&src, &cut, None, None, 2, true);
    assert_eq!(again.simulated, 0);
    assert_eq!(again.report, whole.report);
}

#[test]
fn an_interrupted_experiment_resumes_to_the_same_result_and_redoes_nothing() {
    resume_redoes_nothing("resume", &reduced_tube());
}

#[test]
fn an_interrupted_experiment_with_agents_resumes_to_the_same_result() {
    resume_redoes_nothing("resume-agents", &reduced_swarm());
}
