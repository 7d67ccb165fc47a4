//! Robustness (issue 11), one test or more for each class of defect: crashes
//! from the size of the input, failures reported as success, resumes that
//! mix runs, two writers in one folder, checking that grows faster than the
//! input, and blow-ups that pass in periodic boxes. Each fails on the code
//! before the fix (a signal, an exit 0, a mixed report, a hang).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn dmp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(args)
        .env("CI", "1")
        .output()
        .expect("dmp runs")
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(args)
        .env("CI", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("dmp starts")
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("dmp-robust-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Exited with a code (not a signal), and which.
fn code(o: &Output) -> i32 {
    o.status
        .code()
        .unwrap_or_else(|| panic!("ended by a signal: {}", text(&o.stderr)))
}

/// Wait at most `limit` for a child; kill it and fail if it takes longer.
fn wait_within(mut c: Child, limit: Duration) -> Output {
    let start = Instant::now();
    while c.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = c.kill();
            panic!("dmp did not end within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    c.wait_with_output().unwrap()
}

fn signal(c: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &c.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

const HEAD: &str = "scene s { dimension 2; timestep 1 us; steps 10 }\n";

fn write(dir: &Path, name: &str, body: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p.display().to_string()
}

fn files_named(dir: &Path, part: &str) -> Vec<PathBuf> {
    let mut found = vec![];
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else if p.file_name().unwrap().to_string_lossy().contains(part) {
                found.push(p);
            }
        }
    }
    found
}

// ─────────────────────────── 1. crashes from size ───────────────────────────

#[test]
fn a_20000_term_sum_is_a_located_limit_not_a_stack_overflow() {
    let d = tmp("sum");
    let body = format!("{HEAD}param p = {}\n", vec!["1"; 20_000].join(" + "));
    let f = write(&d, "sum.dmp", &body);
    let o = dmp(&["check", &f]);
    assert_eq!(code(&o), 1, "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(
        err.contains("dmp::limit") && err.contains("more than 256"),
        "{err}"
    );
    assert!(err.contains("sum.dmp:2:11"), "located: {err}");
    // So are chains of `^` and of unary minus, which the parser nests.
    for op in [" ^ ", " - - "] {
        let f = write(
            &d,
            "op.dmp",
            &format!("{HEAD}param p = {}\n", vec!["2"; 20_000].join(op)),
        );
        let o = dmp(&["check", &f]);
        assert_eq!(code(&o), 1, "{}", text(&o.stderr));
    }
}

#[test]
fn parameter_chains_of_any_length_and_order_check_and_a_long_cycle_is_reported() {
    let d = tmp("chain");
    let forward: String = (0..20_000)
        .map(|i| format!("param p{i} = p{} + 1 um\n", i + 1))
        .collect();
    let f = write(
        &d,
        "c.dmp",
        &format!("{HEAD}{forward}param p20000 = 1 um\n"),
    );
    let o = dmp(&["check", "-q", &f]);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let f = write(
        &d,
        "cyc.dmp",
        &format!("{HEAD}{forward}param p20000 = p0\n"),
    );
    let o = dmp(&["check", "-q", &f]);
    assert_eq!(code(&o), 1);
    let err = text(&o.stderr);
    assert!(
        err.contains("dmp::param::cycle") && err.contains("1 error"),
        "{err}"
    );
}

#[test]
fn a_long_chain_of_groups_is_a_limit_not_a_stack_overflow() {
    let d = tmp("groups");
    let mut body =
        format!("{HEAD}type b {{ mass 1 kg }}\nparticle g0 {{ at (0 um, 0 um); type b }}\n");
    for i in 1..5_000 {
        body.push_str(&format!("group g{i} = g{}\n", i + 1));
    }
    body.push_str("group g5000 = g0\n");
    let f = write(&d, "g.dmp", &body);
    let o = dmp(&["check", "-q", &f]);
    assert_eq!(code(&o), 1, "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("more than 256 selections"));
}

#[test]
fn the_deepest_chains_of_selections_within_the_limits_check_and_print_their_model() {
    // 255 selections each using the next (the chain just within 256),
    // each nesting it 62 brackets deep, or at the end of a union of 250
    // terms: more recursion than the main thread's 8 MiB of stack held.
    let d = tmp("deep_selections");
    let head = format!("{HEAD}type b {{ mass 1 kg }}\nparticle x {{ at (0 um, 0 um); type b }}\n");
    let nested: String = (0..255)
        .map(|i| {
            format!(
                "group g{i} = {}g{}{}\n",
                "x + (".repeat(62),
                i + 1,
                ")".repeat(62)
            )
        })
        .collect();
    let union: String = (0..255)
        .map(|i| format!("group g{i} = g{}{}\n", i + 1, " + x".repeat(250)))
        .collect();
    for (name, body) in [("nested.dmp", nested), ("union.dmp", union)] {
        let f = write(&d, name, &format!("{head}{body}group g255 = x\n"));
        let o = dmp(&["check", "-q", &f]);
        assert_eq!(code(&o), 0, "{name}: {}", text(&o.stderr));
        let o = dmp(&["model", &f]);
        assert_eq!(code(&o), 0, "{name}: {}", text(&o.stderr));
    }
}

#[test]
fn a_sensor_of_a_long_run_grows_as_frames_arrive_instead_of_being_sized_from_the_duration() {
    // 1e9 steps with a frame every step: 16 GB if sized from the duration.
    let text = "scene s { dimension 2; timestep 1 us; duration 1000 s }
type bead { mass 1e-11 kg }
particle p { at (0 um, 0 um); type bead; velocity (1 mm/s, 0 mm/s) }
sensor track { record position; of p; every 1 us }";
    let m = dmp::model::load_str("long.dmp", text)
        .unwrap()
        .nominal()
        .unwrap();
    let mut sim = dmp::engine::Simulation::new(&m).unwrap();
    let reserved = sim.signals().next().unwrap().values.capacity();
    assert!(
        reserved <= dmp::limit::SENSOR_RESERVE_VALUES + 2,
        "reserved {reserved} values"
    );
    // Past the reserve, recording goes on.
    let width = sim.signals().next().unwrap().channels.len();
    let steps = dmp::limit::SENSOR_RESERVE_VALUES / width + 1000;
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let s = sim.signals().next().unwrap();
    assert_eq!(s.frames(), steps + 1);
    assert_eq!(s.values.len(), width * (steps + 1));
}

#[test]
fn counts_outside_their_limits_are_refused_on_the_command_line() {
    for (args, limit) in [
        (
            vec![
                "ensemble",
                "scenes/xor.dmp",
                "--runs",
                "18446744073709551615",
            ],
            "10000000",
        ),
        (vec!["ensemble", "scenes/xor.dmp", "--runs", "0"], "1..="),
        (vec!["ensemble", "scenes/xor.dmp", "--jobs", "0"], "1..="),
        (vec!["run", "scenes/xor.dmp", "--threads", "100000"], "1024"),
        (
            vec!["run", "scenes/xor.dmp", "--steps", "10000000000000"],
            "1000000000000",
        ),
    ] {
        let o = dmp(&args);
        assert_eq!(code(&o), 2, "{args:?}: {}", text(&o.stderr));
        assert!(
            text(&o.stderr).contains(limit),
            "{args:?}: {}",
            text(&o.stderr)
        );
    }
}

#[test]
fn check_refuses_a_fifo_instead_of_blocking_on_it() {
    let d = tmp("fifo");
    let fifo = d.join("scene.dmp");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let c = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(["check", fifo.to_str().unwrap()])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let o = wait_within(c, Duration::from_secs(20));
    assert_eq!(code(&o), 2);
    assert!(
        text(&o.stderr).contains("not a regular file"),
        "{}",
        text(&o.stderr)
    );
}

// ───────────────────── 2. failures reported as success ──────────────────────

#[test]
fn a_run_whose_outputs_cannot_be_written_exits_2_naming_the_path() {
    let d = tmp("unwritable");
    let blocker = d.join("not-a-folder");
    std::fs::write(&blocker, "a file").unwrap();
    // xor writes no trajectory: the old code printed "outputs in …", exit 0.
    let o = dmp(&["run", "scenes/xor.dmp", "--out", blocker.to_str().unwrap()]);
    assert_eq!(code(&o), 2, "{}", text(&o.stdout));
    let err = text(&o.stderr);
    assert!(
        err.contains("not-a-folder") && err.contains("os error"),
        "{err}"
    );
    assert!(!text(&o.stdout).contains("outputs in"));
    assert!(files_named(&d, ".tmp").is_empty());
}

#[test]
fn sigint_stops_a_run_cleanly_with_an_interrupted_summary_and_no_temporary_file() {
    let d = tmp("sigint");
    let out = d.join("out");
    let c = spawn(&[
        "run",
        "scenes/chain_3d.dmp",
        "--steps",
        "100000000",
        "--out",
        out.to_str().unwrap(),
    ]);
    // Once the trajectory is being written, the time loop runs.
    let start = Instant::now();
    while files_named(&d, ".tmp").is_empty() && start.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    signal(&c, "-INT");
    let o = wait_within(c, Duration::from_secs(30));
    assert_eq!(code(&o), 130, "{}", text(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    assert!(summary["steps_done"].as_u64().unwrap() > 0);
    assert!(
        out.join("trajectory.xyz").is_file(),
        "what it computed is kept"
    );
    assert!(
        files_named(&d, ".tmp").is_empty(),
        "{:?}",
        files_named(&d, ".tmp")
    );
    assert!(!out.join(".dmp.lock").exists());
}

// ──────────────────────── 3. resumes that mix runs ──────────────────────────

fn ensemble(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["ensemble", "scenes/xor.dmp", "--no-figures", "--out"];
    args.push(out.to_str().unwrap());
    args.extend_from_slice(extra);
    dmp(&args)
}

#[test]
fn resume_refuses_a_log_of_another_scene_seed_or_override_naming_the_difference() {
    let d = tmp("foreign");
    let out = d.join("out");
    assert_eq!(code(&ensemble(&out, &[])), 0);
    let results = std::fs::read(out.join("results.json")).unwrap();
    let other = d.join("xor_edited.dmp");
    let edited = std::fs::read_to_string("scenes/xor.dmp").unwrap() + "\n// edited\n";
    std::fs::write(&other, edited).unwrap();
    let cases: [(Vec<&str>, &str); 2] = [
        (vec!["--resume", "--seed", "4"], "seed 3 (now 4)"),
        (vec!["--resume", "--set", "flip=1"], "--set overrides"),
    ];
    for (extra, why) in cases {
        let o = ensemble(&out, &extra);
        assert_eq!(code(&o), 2, "{extra:?}");
        assert!(
            text(&o.stderr).contains(why),
            "{extra:?}: {}",
            text(&o.stderr)
        );
    }
    let o = dmp(&[
        "ensemble",
        other.to_str().unwrap(),
        "--no-figures",
        "--resume",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 2);
    assert!(
        text(&o.stderr).contains("another scene"),
        "{}",
        text(&o.stderr)
    );
    // Nothing was touched by the refusals.
    assert_eq!(std::fs::read(out.join("results.json")).unwrap(), results);
    let row: serde_json::Value = serde_json::from_str(
        std::fs::read_to_string(out.join("runs.jsonl"))
            .unwrap()
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    assert_eq!(row["provenance"]["seed"], 3);
    assert_eq!(row["provenance"]["dmp_version"], env!("CARGO_PKG_VERSION"));
    let net: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("network.json")).unwrap()).unwrap();
    assert_eq!(net["provenance"], row["provenance"]);
}

#[test]
fn resume_redoes_unreadable_rows_says_which_and_keeps_the_rest() {
    let d = tmp("unreadable");
    let out = d.join("out");
    assert_eq!(code(&ensemble(&out, &[])), 0);
    let results = std::fs::read(out.join("results.json")).unwrap();
    let log = out.join("runs.jsonl");
    let mut lines: Vec<Vec<u8>> = std::fs::read(&log)
        .unwrap()
        .split(|&b| b == b'\n')
        .map(<[u8]>::to_vec)
        .collect();
    // A non-UTF-8 byte in line 5 and a broken row in line 10.
    lines[4].insert(20, 0xff);
    lines[9] = b"{\"run\": 9, cut".to_vec();
    std::fs::write(&log, lines.join(&b'\n')).unwrap();
    let o = ensemble(&out, &["--resume"]);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(
        err.contains("2 rows") && err.contains("lines 5, 10"),
        "{err}"
    );
    assert!(
        text(&o.stdout).contains("2 runs simulated"),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(std::fs::read(out.join("results.json")).unwrap(), results);
    // The log holds every row, each readable.
    let log = std::fs::read_to_string(&log).unwrap();
    assert_eq!(log.lines().count(), 200);
    for l in log.lines() {
        serde_json::from_str::<serde_json::Value>(l).unwrap();
    }
}

// ──────────────────────── 4. two writers, one folder ────────────────────────

#[test]
fn a_second_writer_into_the_same_folder_is_refused_naming_the_holder() {
    let d = tmp("two");
    let out = d.join("out");
    let first = spawn(&[
        "run",
        "scenes/chain_3d.dmp",
        "--steps",
        "100000000",
        "--out",
        out.to_str().unwrap(),
    ]);
    let start = Instant::now();
    while !out.join(".dmp.lock").exists() && start.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(20));
    }
    let second = ensemble(&out, &[]);
    let run = dmp(&["run", "scenes/xor.dmp", "--out", out.to_str().unwrap()]);
    let holder = format!("pid {}", first.id());
    signal(&first, "-TERM");
    let o = wait_within(first, Duration::from_secs(30));
    assert_eq!(code(&o), 143);
    for second in [second, run] {
        assert_eq!(code(&second), 2);
        let err = text(&second.stderr);
        assert!(
            err.contains("another dmp") && err.contains(&holder),
            "{err}"
        );
    }
    assert!(
        !out.join("results.json").exists(),
        "the second wrote nothing"
    );
    // The holder is gone: the folder can be written again.
    assert_eq!(
        code(&dmp(&[
            "run",
            "scenes/xor.dmp",
            "--out",
            out.to_str().unwrap()
        ])),
        0
    );
}

// ─────────────────────────── 5. super-linear checking ───────────────────────

#[test]
fn nested_parentheses_and_vectors_parse_in_linear_time() {
    // Both were parsed once as a vector and again as a parenthesis, at
    // each level: 2^60 attempts at 60 levels, which never ended.
    let d = tmp("nested");
    let body = format!(
        "{HEAD}param p = {}1{}\n",
        "(".repeat(60),
        " + 1 um)".repeat(60)
    );
    let f = write(&d, "n.dmp", &body);
    let c = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(["check", "-q", &f])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let o = wait_within(c, Duration::from_secs(60));
    assert_eq!(code(&o), 1, "1 + 1 um is a unit error: {}", text(&o.stderr));
    assert!(text(&o.stderr).contains("dmp::unit::mismatch"));
}

// ───────────────────── 6. blow-ups that pass in periodic boxes ──────────────

#[test]
fn a_soft_disk_gas_at_400_times_its_time_step_stops_with_an_error() {
    let d = tmp("blowup");
    let scene = std::fs::read_to_string("scenes/soft_disks.dmp")
        .unwrap()
        .replace("timestep 0.5 us", "timestep 200 us");
    let f = write(&d, "fast.dmp", &scene);
    let out = d.join("out");
    let o = dmp(&["run", &f, "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 1, "{}", text(&o.stdout));
    let err = text(&o.stderr);
    assert!(
        err.contains("in one step") && err.contains("particle"),
        "{err}"
    );
    assert!(err.contains("smaller `timestep`"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert!(out.join("signals/energy.csv").is_file(), "outputs kept");
}
