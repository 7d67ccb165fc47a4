//! Controllers: networks that fire every interval on the latest frames of
//! their sensors and drive the physics through `drive`. A one-neuron
//! network that reads a particle's position and pushes it back is a spring:
//! the particle oscillates at √(K/m); a windowed input reads the latest
//! frames in time order.

use dmp::engine::Simulation;
use dmp::model::{self, Activation, Model, Realization};
use dmp::neural::{MinMax, Mlp, Trained};

fn model(text: &str) -> Model {
    let src = match model::load_str("test.dmp", text) {
        Ok(s) => s,
        Err(e) => panic!("{}", e.0.sources.render(&e.1, false)),
    };
    src.build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

/// A network of `inputs` linear inputs and one linear output with weights
/// `w` and no bias, its inputs scaled from [−1 um, 1 um] to [0, 1].
fn linear(name: &str, w: &[f64]) -> Trained {
    let inputs = w.len();
    let mut mlp = Mlp::new(&[inputs, 1], &[Activation::Linear], 1);
    mlp.weights[0] = w.to_vec();
    mlp.biases[0] = vec![0.0];
    Trained {
        name: name.into(),
        scene_hash: String::new(),
        mlp,
        inputs: MinMax {
            min: vec![-1e-6; inputs],
            max: vec![1e-6; inputs],
        },
        targets: MinMax::identity(1),
        loss_history: vec![],
        restart_losses: vec![],
        kept_start: 0,
        provenance: None,
    }
}

const SPRING: &str = r#"
scene spring {
  dimension 2
  timestep 0.05 us
  steps 40000
}
param F0 = 1e-8 N
type bead { mass 1e-11 kg }
particle p { at (0.5 um, 0 um); type bead }
fix force push on p { force (0 N, 0 N) }
sensor where { record position; of p; component x; every 0.5 us }
"#;

#[test]
fn a_controller_that_pushes_a_particle_back_makes_a_spring_of_stiffness_f0_per_um() {
    // y = (x + 1 um)/(2 um), so the force −F0 (2y − 1) = −(F0 / 1 um) x:
    // K = 0.01 N/m and T = 2π √(m/K) = 198.7 us, held over 0.5 us.
    let m = model(&format!(
        "{SPRING}
network ctl {{
  every 0.5 us
  layer input {{ from where }}
  layer out {{ size 1; activation linear }}
}}
drive push.force = (-F0 * (2 * ctl.out - 1), 0 N)
"
    ));
    let mut s = Simulation::new(&m).unwrap();
    s.attach(&m, linear("ctl", &[1.0])).unwrap();
    let mut crossings = Vec::new();
    let mut prev = (0.0, s.state.pos[0][0]);
    s.run(|s| {
        let x = s.state.pos[0][0];
        if prev.1 < 0.0 && x >= 0.0 {
            crossings.push(prev.0 + (s.time() - prev.0) * (-prev.1) / (x - prev.1));
        }
        prev = (s.time(), x);
    })
    .unwrap();
    let period = 2.0 * std::f64::consts::PI * (1e-11f64 / 0.01).sqrt();
    let n = crossings.len() - 1;
    let measured = (crossings[n] - crossings[0]) / n as f64;
    let rel = (measured - period).abs() / period;
    eprintln!("controller spring: period {measured:.5e} s against {period:.5e} s ({rel:.1e}), {n} periods, {} fires", s.networks[0].fires);
    assert!(n >= 8, "{n} periods");
    assert!(rel < 1e-3, "period off by {rel:e}");
    // It fired every 10 steps after the first interval.
    assert_eq!(s.networks[0].fires, m.scene.steps / 10);
}

#[test]
fn a_window_reads_each_sensors_latest_frames_in_time_order() {
    let m = model(&format!(
        "{SPRING}
sensor speed {{ record velocity; of p; component x; every 0.5 us }}
network ctl {{
  every 2 us
  layer input {{ from where, speed; window 3 }}
  layer out {{ size 1; activation linear }}
}}
"
    ));
    let mut s = Simulation::new(&m).unwrap();
    s.attach(&m, linear("ctl", &[0.0; 6])).unwrap();
    for _ in 0..1000 {
        s.step().unwrap();
    }
    // Fired last at step 1000: frames every 10 steps, the latest three of
    // each sensor, `where` first, each scaled as the network's inputs.
    let sig: Vec<_> = s.signals().collect();
    let last = |k: usize, back: usize| {
        let v = &sig[k].values;
        v[v.len() - 1 - back]
    };
    let want: Vec<f64> = [0, 1]
        .iter()
        .flat_map(|&k| (0..3).rev().map(move |b| (k, b)))
        .map(|(k, b)| (last(k, b) + 1e-6) / 2e-6)
        .collect();
    let got = &s.networks[0].activations().expect("fired")[0];
    assert_eq!(s.networks[0].fired_at, Some(1000));
    assert_eq!(got.len(), 6);
    for (g, w) in got.iter().zip(&want) {
        assert_eq!(g.to_bits(), w.to_bits(), "{got:?} against {want:?}");
    }
}
