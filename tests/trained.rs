//! The trained networks the sorter scenes ship (`trained "…"` in
//! `scenes/sorter_caseN.dmp`, the files `scenes/sorter_caseN.network.json`):
//! each belongs to its scene (its recorded hash is the scene's), a reduced
//! retraining follows the procedure that made it, `dmp run` uses it and
//! sorts the nominal cells of case 1 into their chambers, and a file that
//! cannot be used is a diagnostic at the clause, never a silent fall-back.
//!
//! The shipped files are written by `scripts/retrain-networks` (the
//! ensemble of each scene, `OUT/network.json` copied over), never by hand;
//! when a test here says a file is stale, run that script and review the
//! diff.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use dmp::model::{self, SceneSource};
use dmp::neural::Trained;

fn dmp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(args)
        .env("CI", "1")
        .output()
        .expect("dmp runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("dmp-trained-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).expect("a temporary folder");
    p
}

fn load(path: &Path) -> SceneSource {
    match model::load(path) {
        Ok(s) => s,
        Err(_) => panic!("{} loads", path.display()),
    }
}

fn shipped(n: usize) -> Trained {
    let p = format!("scenes/sorter_case{n}.network.json");
    dmp::io::network::load(Path::new(&p)).unwrap_or_else(|e| panic!("{p}: {e}"))
}

fn summary(dir: &Path) -> serde_json::Value {
    let bytes = std::fs::read(dir.join("summary.json")).expect("summary.json written");
    serde_json::from_slice(&bytes).expect("summary.json is JSON")
}

/// The epochs a network trained by the scene's experiment on `train` runs
/// records: the sum over the trainer's stages.
fn epochs_for(m: &model::Model, train: usize) -> usize {
    let e = &m.experiments[0];
    dmp::neural::schedule(train, e.training.batch, e.training.epochs)
        .iter()
        .map(|s| s.epochs)
        .sum()
}

#[test]
fn each_shipped_network_was_trained_on_its_scene_as_it_is() {
    for n in 1..=3 {
        let scene = format!("scenes/sorter_case{n}.dmp");
        let src = load(Path::new(&scene));
        let m = src.nominal().expect("the scene builds");
        let t = shipped(n);
        let hint = "stale: run scripts/retrain-networks and review the diff";
        assert_eq!(t.scene_hash, src.hash(), "{scene}'s network is {hint}");
        let p = t
            .provenance
            .as_ref()
            .expect("the ensemble records provenance");
        assert_eq!(p.scene_hash, src.hash(), "{scene}: {hint}");
        assert_eq!(
            p.seed, m.scene.seed,
            "{scene}: trained with the scene's seed"
        );
        assert!(p.overrides.is_empty(), "{scene}: trained without --set");
        assert_eq!(
            p.dmp_version,
            env!("CARGO_PKG_VERSION"),
            "{scene}'s network was made by another dmp: {hint}"
        );
        // The file is the one the scene names, and `dmp check` accepts it.
        let net = &m.networks[0];
        let named = net.trained.as_ref().expect("the scene names its network");
        assert_eq!(named.shown, format!("scenes/sorter_case{n}.network.json"));
        assert_eq!(t.name, net.name);
        let used = dmp::io::network::scene_networks(&src, &m, &[])
            .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
        assert_eq!(used, vec![t.clone()]);
        // The procedure of the full experiment: every stage, every start.
        let e = &m.experiments[0];
        assert_eq!(t.loss_history.len(), epochs_for(&m, e.train), "{scene}");
        assert_eq!(t.restart_losses.len(), e.training.restarts, "{scene}");
        let out = dmp(&["check", "-q", &scene]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    }
}

#[test]
fn the_hash_leaves_out_the_trained_clauses_and_nothing_else() {
    let scene = "scene s { dimension 2; timestep 1 us; steps 10 }\n\
         type bead { mass 1 ng }\n\
         line roots { from (0 um, 0 um); to (10 um, 0 um); count 3; type bead }\n\
         fix tether { on roots; k 0.01 N/m }\n\
         sensor f { record tether_force; of roots; every 1 us; frames 2 }\n";
    let net = |extra: &str| {
        format!(
            "{scene}network n {{\n  layer input {{ from f }}\n  layer out {{ size 1 }}{extra}\n}}\n"
        )
    };
    let hash = |t: &str| match model::load_str("s.dmp", t) {
        Ok(s) => s.hash(),
        Err(e) => panic!("{}", e.0.sources.render(&e.1, false)),
    };
    let bare = hash(&net(""));
    // Without a clause, the hash is the one every scene had before clauses
    // existed: FNV-1a of the text and a NUL (so no other scene's changes).
    let text = net("");
    assert_eq!(
        bare,
        format!("{:016x}", model::fnv1a(format!("{text}\0").as_bytes()))
    );
    assert_eq!(
        hash(&net("\n  trained \"n.network.json\"")),
        bare,
        "a clause on a line of its own is left out with its line"
    );
    assert_eq!(
        hash(&net("; trained \"n.network.json\"")),
        hash(&net("; ")),
        "a clause beside other text: its bytes are left out"
    );
    assert_eq!(
        hash(&net("; trained \"n.network.json\"")),
        hash(&net("; trained \"elsewhere/other name.json\"")),
        "the file may be renamed"
    );
    assert_ne!(
        hash(&net("\n  trained \"n.network.json\" // a comment")),
        hash(&net("\n  trained \"n.network.json\"")),
        "only the clause is left out"
    );
    // A network in a component placed by a loop: its clause too.
    let nested = |clause: &str| {
        format!(
            "{scene}component brain() {{\n  network n {{ layer input {{ from f }}; layer out {{ size 1 }}{clause} }}\n}}\nfor i in 0..1 {{ place brain() as b[i] }}\n"
        )
    };
    assert_eq!(hash(&nested("; trained \"x.json\"")), hash(&nested("; ")));
}

#[test]
fn a_reduced_retraining_follows_the_procedure_of_the_shipped_network() {
    // The shipped network is the ensemble of the whole experiment (300 runs,
    // minutes); 10 runs (5 training, 5 validation in closed loop) take
    // seconds and go through the same code: the same scene, hash, seed and
    // dmp, the same architecture and activations, the same restarts, and
    // the trainer's schedule for their count of runs.
    for n in 1..=3 {
        let scene = format!("scenes/sorter_case{n}.dmp");
        let src = load(Path::new(&scene));
        let m = src.nominal().expect("the scene builds");
        let out = tmp(&format!("retrain{n}"));
        let o = dmp(&[
            "ensemble",
            &scene,
            "--runs",
            "10",
            "--no-figures",
            "-q",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let again = dmp::io::network::load(&out.join("network.json")).expect("network.json");
        let t = shipped(n);
        assert_eq!(again.name, t.name);
        assert_eq!(again.scene_hash, t.scene_hash, "{scene}: same scene hash");
        assert_eq!(again.provenance, t.provenance, "{scene}: same provenance");
        assert_eq!(again.mlp.sizes, t.mlp.sizes, "{scene}: same layers");
        assert_eq!(again.mlp.activations, t.mlp.activations, "{scene}");
        assert_eq!(again.inputs.min.len(), t.inputs.min.len());
        assert_eq!(again.targets.min.len(), t.targets.min.len());
        assert_eq!(again.restart_losses.len(), t.restart_losses.len());
        let results: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
        let train = results["train"].as_u64().expect("train") as usize;
        assert_eq!(train, 5);
        assert_eq!(again.loss_history.len(), epochs_for(&m, train));
        assert_eq!(t.loss_history.len(), epochs_for(&m, m.experiments[0].train));
        let _ = std::fs::remove_dir_all(&out);
    }
}

#[test]
fn dmp_run_sorts_the_nominal_cells_of_case_1_with_the_shipped_network() {
    for (pop, region, gate) in [
        (None, "soft", "gates.upper.hinge"),
        (Some("rigid"), "rigid", "gates.lower.hinge"),
    ] {
        let out = tmp(&format!("run-{region}"));
        let mut args = vec![
            "run",
            "scenes/sorter_case1.dmp",
            "--no-trajectory",
            "--out",
            out.to_str().unwrap(),
        ];
        if let Some(p) = pop {
            args.extend(["--population", p]);
        }
        let o = dmp(&args);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let said = text(&o.stdout);
        let s = summary(&out);
        assert_eq!(s["outcome"]["region"], region, "{said}");
        assert!(
            said.contains("network classifier (scenes/sorter_case1.network.json) fired at"),
            "{said}"
        );
        assert!(said.contains(&format!("switched off {gate}")), "{said}");
        assert!(
            said.contains(&format!("outcome: region `{region}`")),
            "{said}"
        );
        let fired = s["switches_fired"].as_array().expect("switches_fired");
        assert_eq!(fired.len(), 2, "the hinge and the latch of one gate");
        assert_eq!(fired[0]["targets"][0], gate);
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// A copy of case 1 in a folder of its own (its import too), with its
/// network unless `network` is false, and `edit` applied to the scene.
fn copy_of_case1(name: &str, network: bool, edit: impl Fn(String) -> String) -> PathBuf {
    let d = tmp(name);
    std::fs::create_dir_all(d.join("include")).unwrap();
    std::fs::copy(
        "scenes/include/sorter_device.dmp",
        d.join("include/sorter_device.dmp"),
    )
    .unwrap();
    let scene = std::fs::read_to_string("scenes/sorter_case1.dmp").unwrap();
    std::fs::write(d.join("sorter_case1.dmp"), edit(scene)).unwrap();
    if network {
        std::fs::copy(
            "scenes/sorter_case1.network.json",
            d.join("sorter_case1.network.json"),
        )
        .unwrap();
    }
    d
}

#[test]
fn a_network_file_that_cannot_be_used_is_an_error_at_its_clause() {
    let at_clause = |err: &str| {
        assert!(
            err.contains("trained \"sorter_case1.network.json\""),
            "the report shows the clause: {err}"
        );
        assert!(err.contains("dmp ensemble"), "how to regenerate: {err}");
        assert!(err.contains("--untrained"), "how to run without: {err}");
    };
    // Missing: `dmp run` and `dmp check` refuse the scene (exit 1).
    let d = copy_of_case1("missing", false, |s| s);
    let scene = d.join("sorter_case1.dmp");
    let scene = scene.to_str().unwrap();
    let out = d.join("out");
    let out = out.to_str().unwrap();
    for args in [
        vec!["run", scene, "--no-trajectory", "--out", out],
        vec!["check", scene],
    ] {
        let o = dmp(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = text(&o.stderr);
        assert!(err.contains("dmp::network::file"), "{err}");
        assert!(err.contains("no such file"), "{err}");
        at_clause(&err);
        assert!(
            err.contains(&format!("cp out/retrain/sorter_case1/network.json {}", {
                d.join("sorter_case1.network.json").display()
            })),
            "{err}"
        );
    }
    assert!(!d.join("out/summary.json").exists(), "nothing was run");
    // `--untrained` runs it: the switches wait, the cell ends in no region.
    let o = dmp(&["run", scene, "--untrained", "--steps", "2000", "--out", out]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let said = text(&o.stdout);
    assert!(said.contains("did not fire (--untrained)"), "{said}");
    assert!(summary(&d.join("out"))["network_outputs"]
        .as_array()
        .unwrap()
        .is_empty());
    let _ = std::fs::remove_dir_all(&d);

    // Trained on another version of the scene: an edited line.
    let d = copy_of_case1("edited", true, |s| {
        s.replace("  runs 300\n", "  runs 300   // edited\n")
    });
    let scene = d.join("sorter_case1.dmp");
    let scene = scene.to_str().unwrap();
    let out = d.join("out");
    let out = out.to_str().unwrap();
    for args in [
        vec!["run", scene, "--no-trajectory", "--out", out],
        vec!["check", scene],
    ] {
        let o = dmp(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = text(&o.stderr);
        assert!(err.contains("dmp::network::mismatch"), "{err}");
        assert!(err.contains("another version of this scene"), "{err}");
        at_clause(&err);
    }
    // `--network` takes the clause's place (a warning for its hash) ...
    let net = d.join("sorter_case1.network.json");
    let o = dmp(&[
        "run",
        scene,
        "--network",
        net.to_str().unwrap(),
        "--steps",
        "2000",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("warning"), "{}", text(&o.stderr));
    // ... and cannot be given with `--untrained`.
    let o = dmp(&[
        "run",
        scene,
        "--network",
        net.to_str().unwrap(),
        "--untrained",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&d);

    // The scene as shipped read with `--set`: trained without overrides.
    let o = dmp(&["check", "scenes/sorter_case1.dmp", "--set", "d_cell=30um"]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(err.contains("trained with no `--set` overrides"), "{err}");
    assert!(
        err.contains("--set d_cell=30um --out"),
        "the command keeps the set: {err}"
    );
    let o = dmp(&[
        "check",
        "-q",
        "--untrained",
        "scenes/sorter_case1.dmp",
        "--set",
        "d_cell=30um",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));

    // A file of another network.
    let d = copy_of_case1("other", false, |s| s);
    let mut v: serde_json::Value =
        serde_json::from_slice(&std::fs::read("scenes/sorter_case1.network.json").unwrap())
            .unwrap();
    v["name"] = "sorter".into();
    std::fs::write(
        d.join("sorter_case1.network.json"),
        serde_json::to_vec(&v).unwrap(),
    )
    .unwrap();
    let o = dmp(&["check", d.join("sorter_case1.dmp").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(
        err.contains("holds the trained network `sorter`, not `classifier`"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_shipped_policies_were_learnt_on_their_scenes_as_they_are() {
    for name in ["peristalsis", "chemotaxis"] {
        shipped_policy(name);
    }
}

fn shipped_policy(name: &str) {
    let scene = format!("scenes/{name}.dmp");
    let scene = scene.as_str();
    let src = load(Path::new(scene));
    let m = src.nominal().expect("the scene builds");
    let file = m.networks[0]
        .trained
        .as_ref()
        .expect("the scene names its policy");
    let t = dmp::io::network::load(&file.path).expect("the policy loads");
    let hint = format!("stale: run scripts/retrain-networks {name} and review the diff");
    assert_eq!(t.scene_hash, src.hash(), "{scene}'s policy is {hint}");
    assert!(t.policy.is_some(), "a policy records how it acts");
    let p = t
        .provenance
        .as_ref()
        .expect("the experiment records provenance");
    assert_eq!(p.scene_hash, src.hash(), "{hint}");
    assert!(p.overrides.is_empty(), "learnt without --set");
    let out = dmp(&["check", "-q", scene]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}
