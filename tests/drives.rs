//! Drives against analytic results: a force driven by the time, the same
//! drive in a rotated component (and one made from sensor readings, which
//! stays in the scene's frame), a bond whose rest length is driven under
//! overdamped dynamics, and the run errors of values out of range.
//! Run in release (`cargo test --release`); each test states its bound.

use dmp::engine::Simulation;
use dmp::model::{self, Model, Realization};

fn model(text: &str) -> Model {
    let src = match model::load_str("test.dmp", text) {
        Ok(s) => s,
        Err(e) => panic!("{}", e.0.sources.render(&e.1, false)),
    };
    src.build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

fn sim(m: &Model) -> Simulation {
    Simulation::new(m).unwrap_or_else(|e| panic!("{e}"))
}

/// x(t) of a particle of mass m at rest at 0 pushed by F0 sin(ωt):
/// F0/(mω) (t − sin(ωt)/ω).
fn pushed(t: f64, f0: f64, m: f64, w: f64) -> f64 {
    f0 / (m * w) * (t - (w * t).sin() / w)
}

const PUSH: &str = r#"
scene push {
  dimension 2
  timestep 0.5 us
  steps 4000
}
param F0 = 1e-11 N
param w = 2 * pi / 1 ms
type bead { mass 1e-11 kg }
"#;

#[test]
fn a_force_driven_by_the_time_moves_a_free_particle_as_the_integral_says() {
    let m = model(&format!(
        "{PUSH}
particle p {{ at (0 um, 0 um); type bead }}
fix force push on p {{ force (0 N, 0 N) }}
drive push.force = (F0 * sin(w * t), 0 N)
"
    ));
    let mut s = sim(&m);
    let w = 2.0 * std::f64::consts::PI / 1e-3;
    let mut worst = 0.0f64;
    s.run(|s| {
        let exact = pushed(s.time(), 1e-11, 1e-11, w);
        let scale = pushed(2e-3, 1e-11, 1e-11, w);
        worst = worst.max((s.state.pos[0][0] - exact).abs() / scale);
        assert_eq!(s.state.pos[0][1], 0.0);
    })
    .unwrap();
    eprintln!("driven force: largest error {worst:.2e} of the final displacement");
    assert!(worst < 1e-5, "x(t) departs from the integral by {worst:e}");
}

#[test]
fn a_smoothed_drive_follows_a_step_with_the_lag_of_its_time_constant() {
    // A constant force F0 switched on at t = 0 through `smooth tau`: the
    // force is F0 (1 − e^(−t/τ)), so a free particle at rest reaches
    // x(t) = F0/m (t²/2 − τ t + τ² (1 − e^(−t/τ))).
    let m = model(&format!(
        "{PUSH}
param tau = 0.2 ms
particle p {{ at (0 um, 0 um); type bead }}
fix force push on p {{ force (0 N, 0 N) }}
drive push.force = (F0, 0 N) smooth tau
"
    ));
    let mut s = sim(&m);
    let (f0, mass, tau) = (1e-11, 1e-11, 2e-4);
    let exact = |t: f64| f0 / mass * (t * t / 2.0 - tau * t + tau * tau * (1.0 - (-t / tau).exp()));
    let mut worst = 0.0f64;
    s.run(|s| {
        let t = s.time();
        worst = worst.max((s.state.pos[0][0] - exact(t)).abs() / exact(2e-3));
    })
    .unwrap();
    // Without the lag the particle would be ahead by F0/m (τ t − τ²), 22 %
    // of x at 2 ms; the discrete lag and the half-step kicks leave 1e-3.
    let unlagged = f0 / mass * 2e-3 * 2e-3 / 2.0;
    eprintln!(
        "smoothed step: largest error {worst:.2e} of x(2 ms); no lag would be {:.2}",
        (unlagged - exact(2e-3)) / exact(2e-3)
    );
    assert!(
        worst < 2e-3,
        "x(t) departs from the lagged integral by {worst:e}"
    );
}

#[test]
fn a_drive_in_a_rotated_component_turns_with_it() {
    let m = model(&format!(
        "{PUSH}
component pusher() {{
  particle p {{ at (0 um, 0 um); type bead }}
  fix force push on p {{ force (0 N, 0 N) }}
  drive push.force = (F0 * sin(w * t), 0 N)
}}
place pusher() as a rotate 90 deg
"
    ));
    let mut s = sim(&m);
    s.run(|_| {}).unwrap();
    let w = 2.0 * std::f64::consts::PI / 1e-3;
    let exact = pushed(s.time(), 1e-11, 1e-11, w);
    let [x, y, _] = s.state.pos[0];
    eprintln!("rotated drive: x {x:e}, y {y:e} against {exact:e}");
    assert!(x.abs() < 1e-12 * exact.abs().max(1.0) + 1e-20, "x = {x:e}");
    assert!((y - exact).abs() < 1e-5 * exact, "y = {y:e}, not {exact:e}");
}

#[test]
fn a_drive_made_from_sensor_readings_in_a_rotated_component_stays_in_the_scenes_frame() {
    // The component's particle lands at (0, 5 um) (the turn moves the
    // place too); the force F0 (here / here) is F0 along the scene's x
    // from the first frame on, whatever the turn: a constant force from
    // rest, x = F0 t² / 2m (one step late).
    let m = model(&format!(
        "{PUSH}
component pusher() {{
  particle p {{ at (0 um, 0 um); type bead }}
  sensor here {{ record position; of p; component y; every 0.5 us }}
  fix force push on p {{ force (0 N, 0 N) }}
  drive push.force = (F0 * here / here, 0 N)
}}
place pusher() as a at (5 um, 0 um) rotate 90 deg
"
    ));
    let mut s = sim(&m);
    s.run(|_| {}).unwrap();
    let t = s.time();
    let exact = 1e-11 * t * t / (2.0 * 1e-11);
    let [x, y, _] = s.state.pos[0];
    assert!(
        (y - 5e-6).abs() < 1e-18,
        "y = {y:e}: the force was turned with the component"
    );
    let moved = x;
    assert!(
        (moved - exact).abs() < 2e-3 * exact,
        "moved {moved:e}, not {exact:e}"
    );
}

#[test]
fn a_bond_whose_rest_length_is_driven_follows_it_with_the_lag_of_its_relaxation() {
    // Two beads with drag γ joined by a spring k: the length relaxes to r0
    // at 2k/γ (τ = γ/2k = 0.5 ms). Driving its length = 5 um + A sin(ωt) with
    // ωτ = 1, the length oscillates in steady state with amplitude
    // A/√(1 + (ωτ)²) and a lag of atan(ωτ) = 45°.
    let m = model(
        r#"
scene relax {
  dimension 2
  timestep 1 us
  steps 20000
  integrator overdamped
}
param A = 1 um
param w = 2000 / 1 s
type bead { mass 1e-11 kg }
particle a { at (0 um, 0 um); type bead }
particle b { at (5 um, 0 um); type bead }
fix drag on a + b { gamma 1e-6 kg/s }
bond harmonic spring along a, b { k 1e-3 N/m }
drive spring.length = 5 um + A * sin(w * t)
"#,
    );
    let mut s = sim(&m);
    let (w, tau, a) = (2000.0f64, 0.5e-3f64, 1e-6f64);
    let mut worst = 0.0f64;
    s.run(|s| {
        let t = s.time();
        // Past ten relaxation times, where the transient has died out.
        if t > 10.0 * tau {
            let lag = (w * tau).atan();
            let exact = 5e-6 + a / (1.0 + (w * tau).powi(2)).sqrt() * (w * t - lag).sin();
            let length = s.state.pos[1][0] - s.state.pos[0][0];
            worst = worst.max((length - exact).abs() / a);
        }
    })
    .unwrap();
    eprintln!("driven rest length: largest error {worst:.2e} of the drive's amplitude");
    assert!(
        worst < 1e-3,
        "the length departs from the steady state by {worst:e} A"
    );
}

#[test]
fn a_driven_value_out_of_the_parameters_range_stops_the_run_with_the_step() {
    let m = model(&format!(
        "{PUSH}
particle p {{ at (0 um, 0 um); type bead }}
particle q {{ at (1 um, 0 um); type bead }}
bond harmonic spring along p, q {{ k 1 N/m }}
drive spring.k = 1 N/m * (1 - t / 100 us)
"
    ));
    let mut s = sim(&m);
    let e = s.run(|_| {}).unwrap_err();
    assert_eq!(e.code(), "dmp::run::drive");
    // k reaches 0 at t = 100 us, step 200, which a positive stiffness refuses.
    assert_eq!(e.step(), Some(200), "{e}");
    assert!(e.to_string().contains("spring.k"), "{e}");
}

#[test]
fn a_drive_may_not_take_a_pair_potential_past_the_neighbour_lists_reach() {
    let m = model(&format!(
        "{PUSH}
particle p {{ at (0 um, 0 um); type bead }}
particle q {{ at (1 um, 0 um); type bead }}
pair soft push between all, all {{ A 1e-20 J; rc 2 um }}
drive push.rc = 2 um + 1 um * t / 1 ms
"
    ));
    let mut s = sim(&m);
    let e = s.run(|_| {}).unwrap_err();
    assert_eq!(e.code(), "dmp::run::drive");
    assert_eq!(e.step(), Some(1), "{e}");
}

#[test]
fn a_drive_that_reads_a_sensor_is_a_feedback_law() {
    // F = −K x from a position sensor recorded every step: a spring of
    // K = 0.01 N/m, T = 2π √(m/K) = 198.7 us, to the one-step delay of the
    // reading.
    let m = model(
        r#"
scene feedback {
  dimension 2
  timestep 0.05 us
  steps 40000
}
param K = 0.01 N/m
type bead { mass 1e-11 kg }
particle p { at (0.5 um, 0 um); type bead }
fix force push on p { force (0 N, 0 N) }
sensor probe { record position; of p; component x; every 0.05 us }
drive push.force = (-K * probe, 0 N)
"#,
    );
    let mut s = sim(&m);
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
    eprintln!("sensor feedback: period {measured:.6e} s against {period:.6e} s ({rel:.1e})");
    assert!(n >= 8);
    assert!(rel < 1e-4, "period off by {rel:e}");
}
