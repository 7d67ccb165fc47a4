//! Fields and agents: a sensor reads a field where its particles are, at
//! the time of the frame; `each` makes one network per component instance,
//! each reading its own sensors and driving its own actuators, so that a
//! hand-written steering law read inside every agent gathers a swarm at a
//! source and no steering does not.
//! Run in release (`cargo test --release`).

use dmp::engine::Simulation;
use dmp::experiment::learning;
use dmp::experiment::EnsembleOptions;
use dmp::model::{self, Model, Realization};

fn source(name: &str, text: &str) -> model::SceneSource {
    match model::load_str(name, text) {
        Ok(s) => s,
        Err(e) => panic!("{}", e.0.sources.render(&e.1, false)),
    }
}

fn model(text: &str) -> Model {
    let src = source("test.dmp", text);
    src.build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

#[test]
fn a_sensor_reads_a_field_at_its_particles_at_the_time_of_each_frame() {
    // Two free particles at constant velocity: c(x, y, t) = x / 1 um +
    // 3 (y / 1 um)^2 + 2 t / 1 ms along their straight paths.
    let m = model(
        r#"
scene s { dimension 2; timestep 1 us; steps 1000 }
type bead { mass 1e-12 kg }
particle a { at (1 um, 2 um); type bead; velocity (1 mm/s, 0 mm/s) }
particle b { at (-3 um, 0.5 um); type bead; velocity (0 mm/s, -2 mm/s) }
field c = x / 1 um + 3 * (y / 1 um)^2 + 2 * t / 1 ms
sensor each_one { record c; of a + b; every 50 us }
sensor total { record c; of a + b; reduce sum; every 50 us }
"#,
    );
    let mut sim = Simulation::new(&m).unwrap_or_else(|e| panic!("{e}"));
    sim.run(|_| {}).unwrap();
    let c = |x: f64, y: f64, t: f64| x / 1e-6 + 3.0 * (y / 1e-6).powi(2) + 2.0 * t / 1e-3;
    let signals: Vec<_> = sim.signals().cloned().collect();
    let (each, total) = (&signals[0], &signals[1]);
    assert_eq!(each.frames(), 21, "frames at 0, 50 us, … 1 ms");
    for (f, &t) in each.times.iter().enumerate() {
        let a = c(1e-6 + 1e-3 * t, 2e-6, t);
        let b = c(-3e-6, 0.5e-6 - 2e-3 * t, t);
        for (got, want) in [(each.values[2 * f], a), (each.values[2 * f + 1], b)] {
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                "frame {f} at {t} s: {got} != {want}"
            );
        }
        assert!((total.values[f] - (a + b)).abs() <= 1e-9 * (a + b).abs().max(1.0));
    }
}

/// The shipped swarm, 8 agents for 20 s, whose baselines include a
/// hand-written steering law (turn towards the feeler that smells more).
fn swarm() -> String {
    let mut text = std::fs::read_to_string("scenes/chemotaxis.dmp").unwrap();
    for (from, to) in [
        ("duration 30 s", "duration 20 s"),
        ("param n = 16 ", "param n = 8 "),
        ("param r_start = 150 um", "param r_start = 100 um"),
    ] {
        assert!(text.contains(from), "scenes/chemotaxis.dmp has no `{from}`");
        text = text.replace(from, to);
    }
    text
}

#[test]
fn each_agent_carries_its_own_copy_of_the_network() {
    let m = model(&swarm());
    let brains: Vec<_> = m.networks.iter().filter(|n| n.agent.is_some()).collect();
    assert_eq!(brains.len(), 8);
    for (i, n) in brains.iter().enumerate() {
        let agent = n.agent.as_ref().unwrap();
        assert_eq!(n.name, format!("bots[{i}].brain"));
        assert_eq!((agent.family.as_str(), agent.index), ("brain", i));
        assert_eq!(agent.members.len(), 3, "tail and two feelers");
        let inputs: Vec<&str> = n.layers[0]
            .from
            .iter()
            .map(|&s| m.sensors[s as usize].name.as_str())
            .collect();
        assert_eq!(
            inputs,
            [
                format!("bots[{i}].feel_left"),
                format!("bots[{i}].feel_right")
            ]
        );
    }
}

#[test]
fn steering_read_inside_each_agent_gathers_the_swarm_and_no_steering_does_not() {
    let dir = std::env::temp_dir().join(format!("dmp-agents-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("swarm.dmp");
    std::fs::write(&scene, swarm()).unwrap();
    let src = model::load(&scene).unwrap_or_else(|e| panic!("{e:?}"));
    let opts = EnsembleOptions {
        runs: Some(0),
        evaluate: Some(3),
        out: dir.join("out"),
        ..EnsembleOptions::default()
    };
    let learned = learning::run(&src, &opts, |_, _| {}).unwrap_or_else(|e| panic!("{e}"));
    let score = |c: &str| {
        let e = learned
            .report
            .evaluation
            .iter()
            .find(|e| e.controller == c)
            .unwrap_or_else(|| panic!("no {c}"));
        assert_eq!(e.scores.len(), 3);
        e.score_mean.expect("the scene declares a score")
    };
    let (steer, none) = (score("baseline steer"), score("baseline none"));
    // Measured: steering gathers about 80 % of the agents within R of the
    // source; swimming straight about 5 %.
    assert!(steer >= 0.5, "steering gathered {steer}");
    assert!(none <= 0.25, "no steering gathered {none}");
}
