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
        policy: None,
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

/// The spring scene with a two-action policy network (Gaussian) acting
/// every 2 us on `where`, rewarded by the particle's distance from 0.
fn policy_run(seed: u64, explore: bool) -> (Simulation, dmp::neural::policy::Policy) {
    // The scene runs 400 of its steps here.
    use dmp::model::{LiveExpr, LiveOp};
    use dmp::neural::policy::{ActionDistribution, Policy};
    let m = model(&format!(
        "{SPRING}
network ctl {{
  every 2 us
  layer input {{ from where; window 2 }}
  layer hidden {{ size 3; activation tanh }}
  layer out {{ size 2; activation linear }}
}}
drive push.force = (-F0 * ctl.out[0], F0 * ctl.out[1])
"
    ));
    let net = Mlp::new(&[2, 3, 2], &[Activation::Tanh, Activation::Linear], 4);
    let dist = ActionDistribution::Gaussian {
        log_std: vec![-1.0, -2.0],
    };
    let mut t = linear("ctl", &[0.0, 0.0]);
    t.mlp = net.clone();
    t.targets = MinMax::identity(2);
    // The reward: the latest frame of sensor 0 (`where`, x), read as is.
    let reward = LiveExpr {
        ops: vec![LiveOp::Sensor {
            sensor: 0,
            channel: 0,
        }],
        depth: 1,
    };
    let acting = dmp::engine::network::Acting::new(dist.clone(), seed, explore, Some(reward));
    let mut m = m;
    m.scene.steps = 400;
    let mut s = Simulation::new(&m).unwrap();
    s.attach_policy(&m, t, vec![(0, acting)]).unwrap();
    s.run(|_| {}).unwrap();
    s.finish_episodes();
    (s, Policy { net, dist })
}

#[test]
fn a_policy_records_what_it_saw_did_and_earned_and_acts_through_the_drives() {
    let (s, policy) = policy_run(11, true);
    let a = s.networks[0].acting.as_ref().unwrap();
    let e = &a.episode;
    // Acts at steps 40, 80, …, 360 (not at the last, 400): nine control
    // steps, each rewarded (the last at the end).
    assert_eq!(e.len(), 9);
    assert_eq!(e.rewards.len(), 9);
    assert_eq!(e.steps, (1..=9).map(|k| 40 * k).collect::<Vec<u64>>());
    let mut acts = Vec::new();
    for k in 0..e.len() {
        // The log-probability recorded is the policy's, bit for bit.
        let lp = policy.log_prob(e.observation(k), &mut acts, e.action(k));
        assert_eq!(lp.to_bits(), e.logp[k].to_bits(), "step {k}");
    }
    // The action in force is the last one drawn, and it is what the
    // output layer shows the drive.
    let out = s.networks[0].output().unwrap();
    assert_eq!(out, e.action(e.len() - 1));
    // The last reward is the sensor's last frame, read at the end.
    let sig = s.signals().next().unwrap();
    assert_eq!(
        e.rewards[8].to_bits(),
        sig.values[sig.values.len() - 1].to_bits()
    );
    // Exploring draws differ from the mode.
    let mut mode = [0.0; 2];
    policy.mode(e.observation(3), &mut acts, &mut mode);
    assert_ne!(mode.as_slice(), e.action(3));
}

#[test]
fn the_same_seed_gives_the_same_episode_and_evaluation_takes_the_mode() {
    let (a, _) = policy_run(5, true);
    let (b, _) = policy_run(5, true);
    let (c, _) = policy_run(6, true);
    let ea = &a.networks[0].acting.as_ref().unwrap().episode;
    let eb = &b.networks[0].acting.as_ref().unwrap().episode;
    let ec = &c.networks[0].acting.as_ref().unwrap().episode;
    assert_eq!(ea, eb);
    assert_ne!(ea.actions, ec.actions);
    let (d, policy) = policy_run(5, false);
    let ed = &d.networks[0].acting.as_ref().unwrap().episode;
    let mut acts = Vec::new();
    for k in 0..ed.len() {
        let mut mode = [0.0; 2];
        policy.mode(ed.observation(k), &mut acts, &mut mode);
        assert_eq!(mode.as_slice(), ed.action(k));
    }
}
