#![allow(clippy::needless_range_loop)]
//! Golden outputs per shipped scene: each scene runs a short fixed number of
//! steps and its recorded signals, energies and final statistics are compared
//! with the reviewed file `tests/golden/<scene>.json`.
//!
//! Tolerance: 1e-9 relative, with an absolute floor of 1e-9 of the largest
//! value of the same signal or object (so a small energy term next to large
//! ones is not held to its own last digits), so that a change of rounding
//! passes and any change of the physics does not. To regenerate after an
//! intended change: `DMP_BLESS=1 cargo test --release --test golden`, then
//! review the diff.

use dmp::engine::Simulation;
use dmp::model::{self, Realization};
use serde_json::{json, Value};

/// Steps per scene: enough to exercise every interaction and record frames.
fn steps_for(name: &str, scene_steps: u64) -> u64 {
    match name {
        // Past the fingerprint's first two frames, means over (30, 48] ms
        // and (48, 66] ms (3 300 steps).
        n if n.starts_with("sorter_case") => 3_400,
        // Past its switch at 2 ms (40 000 steps); two particles are cheap.
        "tether_switch" => scene_steps,
        // 4 500 particles: enough to see the column start to fall.
        "dam_break" => 500,
        // 0.15 s: the hand-written wave's first squeezes reach the capsule.
        "peristalsis" => 30_000,
        // 1 s: every agent turns and swims 10 um (its body axis is
        // recorded every step, 32 channels: a longer run is megabytes).
        "chemotaxis" => 500,
        _ => scene_steps.min(5_000),
    }
}

fn run(path: &std::path::Path) -> Value {
    let src = model::load(path).unwrap_or_else(|_| panic!("{} loads", path.display()));
    let m = src.build(&Realization::default()).expect("valid");
    let name = path.file_stem().unwrap().to_string_lossy().to_string();
    let steps = steps_for(&name, m.scene.steps);
    let mut sim = Simulation::new(&m).unwrap_or_else(|e| panic!("{name}: {e}"));
    // A scene that learns a policy runs its first hand-written baseline
    // through the policy network (the network is otherwise untrained), on
    // every agent of an `each` network.
    if let Some(l) = m.learning.first() {
        attach_baseline(&m, l, &mut sim);
    }
    while sim.step_index() < steps {
        sim.step().unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let e = sim.energies();
    let mobile: Vec<usize> = (0..sim.state.len())
        .filter(|&i| !sim.state.frozen[i])
        .collect();
    let mut centroid = [0.0; 3];
    for &i in &mobile {
        for c in 0..3 {
            centroid[c] += sim.state.pos[i][c] / mobile.len().max(1) as f64;
        }
    }
    let signals: serde_json::Map<String, Value> = sim
        .signals()
        .map(|s| {
            (
                s.name.clone(),
                json!({ "channels": s.channels.len(), "times": s.times, "values": s.values }),
            )
        })
        .collect();
    let mut energy = json!({ "kinetic": e.kinetic, "pair": e.pair, "bond": e.bond, "angle": e.angle, "tether": e.tether });
    // Only scenes with dihedrals record their energy, so that the goldens
    // written before dihedrals existed stay as they were.
    if !m.dihedrals.is_empty() {
        energy["dihedral"] = json!(e.dihedral);
    }
    json!({
        "scene": name,
        "steps": steps,
        "energy": energy,
        "centroid": centroid,
        "signals": signals,
    })
}

/// Act with the experiment's first `baseline NAME { action … }` through its
/// policy network.
fn attach_baseline(m: &dmp::model::Model, l: &dmp::model::Learning, sim: &mut Simulation) {
    use dmp::engine::network::{Acting, ActionSource};
    use dmp::model::BaselineKind;
    let Some(actions) = l.baselines.iter().find_map(|b| match &b.kind {
        BaselineKind::Actions { actions } => Some(actions.clone()),
        _ => None,
    }) else {
        return;
    };
    let net = &m.networks[l.network as usize];
    let learner = dmp::neural::learner::Learner::new(net, &l.training, 1);
    let mut trained = learner.trained(&net.name, "");
    let dist = trained
        .policy
        .take()
        .expect("a learner's network is a policy");
    // One acting per agent (one for a network without `each`), each
    // with the baseline's actions read inside it.
    let actings = l
        .agents
        .iter()
        .zip(actions)
        .map(|(&n, a)| {
            let acting = Acting::with_source(dist.clone(), ActionSource::Exprs(a), 0, None);
            (n, acting)
        })
        .collect();
    sim.attach_policy(m, trained, actings)
        .unwrap_or_else(|e| panic!("{e}"));
}

/// Compare numbers with the stated tolerance; return the first difference.
fn compare(path: &str, a: &Value, b: &Value, scale: f64) -> Option<String> {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let tol = 1e-9 * x.abs().max(y.abs()).max(scale);
            ((x - y).abs() > tol).then(|| format!("{path}: {x:e} vs golden {y:e}"))
        }
        (Value::Array(xs), Value::Array(ys)) => {
            if xs.len() != ys.len() {
                return Some(format!(
                    "{path}: {} values vs golden {}",
                    xs.len(),
                    ys.len()
                ));
            }
            let scale = ys
                .iter()
                .filter_map(|v| v.as_f64())
                .fold(0.0, |m: f64, v| m.max(v.abs()));
            xs.iter()
                .zip(ys)
                .enumerate()
                .find_map(|(i, (x, y))| compare(&format!("{path}[{i}]"), x, y, scale))
        }
        (Value::Object(xs), Value::Object(ys)) => {
            if xs.keys().ne(ys.keys()) {
                return Some(format!(
                    "{path}: keys {:?} vs golden {:?}",
                    xs.keys().collect::<Vec<_>>(),
                    ys.keys().collect::<Vec<_>>()
                ));
            }
            // Numbers of one object (the energies) share a scale: a small
            // term next to large ones is held to the same absolute floor.
            let scale = ys
                .values()
                .filter_map(|v| v.as_f64())
                .fold(0.0, |m: f64, v| m.max(v.abs()));
            xs.iter()
                .find_map(|(k, x)| compare(&format!("{path}.{k}"), x, &ys[k], scale))
        }
        _ => (a != b).then(|| format!("{path}: {a} vs golden {b}")),
    }
}

#[test]
fn every_shipped_scene_matches_its_golden_output() {
    let bless = std::env::var_os("DMP_BLESS").is_some();
    let mut scenes: Vec<_> = std::fs::read_dir("scenes")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "dmp"))
        .collect();
    scenes.sort();
    let mut failures = Vec::new();
    for p in &scenes {
        let got = run(p);
        let name = got["scene"].as_str().unwrap().to_string();
        let golden = std::path::Path::new("tests/golden").join(format!("{name}.json"));
        let differs = match std::fs::read_to_string(&golden) {
            Ok(text) => {
                let want: Value = serde_json::from_str(&text).expect("golden file is JSON");
                compare(&name, &got, &want, 0.0)
            }
            Err(_) => Some(format!("no golden file {}", golden.display())),
        };
        // Blessing rewrites only what is out of tolerance, so that the diff
        // shows real changes.
        match differs {
            Some(_) if bless => {
                std::fs::write(&golden, serde_json::to_string_pretty(&got).unwrap() + "\n").unwrap()
            }
            Some(d) => failures.push(format!(
                "{name}: {d}\n  (if the change is intended: DMP_BLESS=1 cargo test --release --test golden, and review the diff)"
            )),
            None => {}
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
