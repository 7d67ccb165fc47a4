#![allow(clippy::needless_range_loop)]
//! The engine against analytic results: energy conservation, momentum,
//! drag decay, tether oscillation, rigid bonds, switches, determinism,
//! 3-D chains with angle and dihedral potentials, and the reaction force
//! frozen particles read.
//! Run in release (`cargo test --release`); each test states its bound.

use dmp::engine::Simulation;
use dmp::model::{self, Model, Realization};

fn model(text: &str) -> Model {
    let src = match model::load_str("test.dmp", text) {
        Ok(s) => s,
        Err(e) => panic!("{}", e.0.sources.render(&e.1, false)),
    };
    src.build(&Realization {
        seed: None,
        run_index: Some(0),
        population: None,
    })
    .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

fn sim(m: &Model) -> Simulation {
    Simulation::new(m).unwrap_or_else(|e| panic!("{e}"))
}

/// A periodic soft-disk gas with random velocities.
fn gas(n_side: usize, steps: u64, dt_us: f64) -> String {
    let l = 2.0 * n_side as f64;
    format!(
        r#"
scene gas {{
  dimension 2
  x 0 um .. {l} um, periodic
  y 0 um .. {l} um, periodic
  timestep {dt_us} us
  steps {steps}
  seed 4
}}
param vx = normal(0 mm/s, 1 mm/s)
type disk {{ mass 1e-11 kg }}
rect a {{ from (0.5 um, 0.5 um); to ({h} um, {top} um); spacing 2 um; type disk }}
rect b {{ from (1.5 um, 1.5 um); to ({h2} um, {top2} um); spacing 2 um; type disk; velocity (vx, 1 mm/s) }}
pair soft contact between all, all {{ A 5e-15 J; rc 2.2 um }}
"#,
        h = l - 1.0,
        top = l / 2.0 - 1.0,
        h2 = l - 1.0,
        top2 = l / 2.0,
    )
}

#[test]
fn nve_soft_disks_conserve_energy() {
    // 0.5 us steps; the contact's stiffest frequency is sqrt(k/m) with
    // k ≈ A π²/rc² = 1.0e-2 N/m, m = 1e-11 kg: ω dt ≈ 0.016.
    let m = model(&gas(10, 100_000, 0.5));
    let mut s = sim(&m);
    let e0 = s.energies().total();
    let mut series = Vec::new();
    s.run(|s| {
        if s.step_index() % 100 == 0 {
            series.push(s.energies().total());
        }
    })
    .unwrap();
    // Fluctuation: the largest excursion; drift: the mean of the last tenth
    // against the mean of the first tenth.
    let worst = series.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max) / e0.abs();
    let tenth = series.len() / 10;
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let drift = (mean(&series[series.len() - tenth..]) - mean(&series[..tenth])).abs() / e0.abs();
    eprintln!(
        "NVE: {} particles, 1e5 steps: max |E - E0|/E0 = {worst:.3e}, drift {drift:.3e}",
        m.particles.len()
    );
    assert!(worst < 1e-3, "energy fluctuates by {worst:e} (bound 1e-3)");
    assert!(
        drift < 1e-4,
        "energy drifts by {drift:e} over 1e5 steps (bound 1e-4)"
    );
}

#[test]
fn pair_forces_conserve_momentum() {
    let m = model(&gas(8, 5_000, 0.5));
    let mut s = sim(&m);
    let p = |s: &Simulation| {
        let mut p = [0.0f64; 3];
        for i in 0..s.state.len() {
            for c in 0..3 {
                p[c] += s.state.mass[i] * s.state.vel[i][c];
            }
        }
        p
    };
    let p0 = p(&s);
    let scale: f64 = (0..s.state.len())
        .map(|i| s.state.mass[i] * (s.state.vel[i][0].abs() + s.state.vel[i][1].abs()))
        .sum();
    s.run(|_| {}).unwrap();
    let p1 = p(&s);
    let err = ((p1[0] - p0[0]).abs() + (p1[1] - p0[1]).abs()) / scale;
    eprintln!("momentum: relative change {err:.3e} after 5000 steps");
    assert!(err < 1e-12, "momentum changed by {err:e} of its scale");
}

fn single(body: &str, dt: &str, steps: u64) -> Model {
    model(&format!(
        r#"
scene one {{
  dimension 2
  timestep {dt}
  steps {steps}
}}
type bead {{ mass 1e-11 kg }}
particle p {{ at (0 um, 0 um); type bead; velocity (1 mm/s, 0 mm/s) }}
{body}
"#
    ))
}

#[test]
fn drag_decays_as_exp_minus_gamma_t_over_m() {
    // m/γ = 0.5 ms; run to t = 2 m/γ with γ dt / m = 1e-3.
    let m = single("fix drag { on p; gamma 2e-8 kg/s }", "0.5 us", 2_000);
    let mut s = sim(&m);
    let mut worst = 0.0f64;
    s.run(|s| {
        let t = s.time();
        let exact = 1e-3 * (-t * 2e-8 / 1e-11f64).exp();
        worst = worst.max((s.state.vel[0][0] - exact).abs() / exact);
    })
    .unwrap();
    eprintln!("drag: max relative error {worst:.3e} over two decay times");
    assert!(
        worst < 2e-3,
        "velocity departs from exp(-γt/m) by {worst:e}"
    );
}

#[test]
fn tether_oscillates_with_period_two_pi_sqrt_m_over_k() {
    // T = 2π sqrt(1e-11 / 0.01) = 198.69 us; 2000 steps per period, 10 periods.
    let period = 2.0 * std::f64::consts::PI * (1e-11f64 / 0.01).sqrt();
    let dt = period / 2000.0;
    let m = single(
        "fix tether t { on p; k 0.01 N/m }",
        &format!("{dt} s"),
        20_000,
    );
    let mut s = sim(&m);
    // Upward zero crossings of x(t), interpolated.
    let mut crossings = Vec::new();
    let mut prev = (0.0, s.state.pos[0][0]);
    s.run(|s| {
        let x = s.state.pos[0][0];
        if prev.1 < 0.0 && x >= 0.0 {
            let t = prev.0 + (s.time() - prev.0) * (-prev.1) / (x - prev.1);
            crossings.push(t);
        }
        prev = (s.time(), x);
    })
    .unwrap();
    let n = crossings.len() - 1;
    let measured = (crossings[n] - crossings[0]) / n as f64;
    let rel = (measured - period).abs() / period;
    eprintln!("tether: period {measured:.6e} s against {period:.6e} s ({rel:.2e})");
    assert!(n >= 8);
    assert!(rel < 1e-5, "period off by {rel:e}");
}

#[test]
fn rigid_bonds_hold_along_a_fifty_particle_chain() {
    let m = model(
        r#"
scene chain {
  dimension 2
  timestep 1 us
  steps 20000
}
type bead { mass 1e-11 kg }
type post { mass 1e-11 kg; frozen }
particle anchor { at (0 um, 0 um); type post }
line links { from (2 um, 0 um); direction (1, 0); spacing 2 um; count 49; type bead }
bond rigid along anchor, links
angle harmonic along anchor, links { k 1e-15 J; theta0 180 deg }
fix accel gravity { on links; accel (0 m/s^2, -40 m/s^2) }
"#,
    );
    let mut s = sim(&m);
    let mut worst = 0.0f64;
    s.run(|s| worst = worst.max(s.max_rod_error())).unwrap();
    let tip = s.state.pos[49];
    eprintln!(
        "chain: max |r/d - 1| = {worst:.2e}, tip at {tip:?}, {} SHAKE iterations at most",
        s.stats.max_constraint_iterations
    );
    assert!(tip[1] < -10e-6, "the chain should have swung down");
    assert!(worst < 1e-10, "rigid bonds drift by {worst:e}");
}

#[test]
fn a_scheduled_switch_changes_the_trajectory_from_its_step_on() {
    let text = |switch: &str| {
        format!(
            r#"
scene sw {{
  dimension 2
  timestep 1 us
  steps 400
}}
type bead {{ mass 1e-11 kg }}
particle p {{ at (1 um, 0 um); type bead }}
particle q {{ at (0 um, 3 um); type bead; velocity (0 mm/s, 1 mm/s) }}
fix tether spring {{ on p, q; k 0.01 N/m }}
{switch}
"#
        )
    };
    let base = model(&text(""));
    let switched = model(&text("switch spring off at 200 us"));
    assert_eq!(switched.switches.len(), 1);
    let (mut a, mut b) = (sim(&base), sim(&switched));
    for step in 1..=400u64 {
        a.step().unwrap();
        b.step().unwrap();
        let same = a.state.pos == b.state.pos;
        if step <= 200 {
            assert!(
                same,
                "trajectories differ at step {step}, before the switch"
            );
        } else {
            assert!(!same, "trajectories agree at step {step}, after the switch");
        }
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let m = model(&gas(40, 300, 0.5));
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut s = sim(&m);
            s.run(|_| {}).unwrap();
            (s.state.pos.clone(), s.state.vel.clone(), s.energies())
        })
    };
    let one = run(1);
    let two = run(2);
    assert!(
        m.particles.len() > 1000,
        "enough particles for several chunks"
    );
    assert_eq!(one.0, two.0, "positions differ between 1 and 2 threads");
    assert_eq!(one.1, two.1, "velocities differ between 1 and 2 threads");
    assert_eq!(one.2, two.2, "energies differ between 1 and 2 threads");
}

#[test]
fn particles_placed_outside_a_periodic_box_are_wrapped_in() {
    let text = |x: &str| {
        format!(
            r#"
scene wrap {{
  dimension 2
  x 0 um .. 20 um, periodic
  y 0 um .. 20 um, periodic
  timestep 1 us
  steps 10
}}
type bead {{ mass 1e-11 kg }}
particle a {{ at (1 um, 5 um); type bead }}
particle b {{ at ({x}, 5 um); type bead }}
pair soft contact between all, all {{ A 5e-15 J; rc 2 um }}
"#
        )
    };
    // −60 µm is 0 µm three boxes away: 1 µm from a, across no boundary.
    let inside = model(&text("0 um"));
    let outside = model(&text("-60 um"));
    let (mut a, mut b) = (sim(&inside), sim(&outside));
    let (ea, eb) = (a.energies().pair, b.energies().pair);
    assert!(ea > 0.0);
    assert!((ea - eb).abs() <= 1e-12 * ea, "{ea:e} vs {eb:e}");
}

#[test]
fn a_mean_sensor_averages_the_steps_of_each_frame_interval() {
    // A free bead at 1 mm/s: x = v dt n at step n. An instant frame at step
    // m reads v dt m; a mean frame reads the mean over steps (m − 10, m],
    // v dt (m − 4.5), except the first (m = 5), which has only steps 0..=5.
    let m = single(
        "sensor now { record position; of p; component x; start 5 us; every 10 us; frames 5 }\n\
         sensor avg { record position; of p; component x; start 5 us; every 10 us; frames 5; sample mean }",
        "1 us",
        100,
    );
    let mut s = sim(&m);
    s.run(|_| {}).unwrap();
    let sig: Vec<_> = s.signals().collect();
    let (now, avg) = (&sig[0], &sig[1]);
    assert_eq!((now.frames(), avg.frames()), (5, 5));
    let step = 1e-3 * 1e-6; // v dt, m
    for f in 0..5 {
        let at = 5.0 + 10.0 * f as f64;
        let mean = if f == 0 { 2.5 } else { at - 4.5 };
        assert_eq!(now.times[f], avg.times[f]);
        assert!((now.values[f] - step * at).abs() < 1e-9 * step * at);
        assert!(
            (avg.values[f] - step * mean).abs() < 1e-9 * step * mean,
            "frame {f}: mean {} against {}",
            avg.values[f],
            step * mean
        );
    }
}

#[test]
fn displacement_is_the_tethers_offset_across_a_periodic_boundary() {
    // A bead tethered at x0 = 9.5 um in a 10 um periodic box, launched at
    // 1 mm/s: it oscillates as x − x0 = (v/ω) sin ωt, amplitude 3.16 um
    // (ω = sqrt(k/m) = 316 rad/s), so it crosses the boundary and comes
    // back while its position wraps. The displacement is the minimum
    // image, continuous through the crossing, and the tether's force is
    // exactly −k times it.
    let m = model(
        "scene s { dimension 2; x 0 um .. 10 um, periodic; y 0 um .. 10 um, periodic; timestep 1 us; steps 8000 }\n\
         type bead { mass 1e-11 kg }\n\
         particle p { at (9.5 um, 5 um); type bead; velocity (1 mm/s, 0 mm/s) }\n\
         fix tether t { on p; k 1e-6 N/m }\n\
         sensor d { record displacement; of p; component all; every 100 us }\n\
         sensor f { record tether_force; of p; component all; every 100 us }\n\
         sensor x { record position; of p; component x; every 100 us }",
    );
    let mut s = sim(&m);
    s.run(|_| {}).unwrap();
    let sig: Vec<_> = s.signals().collect();
    let (d, f, x) = (&sig[0], &sig[1], &sig[2]);
    assert_eq!(d.channels, ["p0.x", "p0.y"]);
    assert_eq!(d.frames(), 81);
    let omega = (1e-6f64 / 1e-11).sqrt();
    let mut wrapped = false;
    for k in 0..d.frames() {
        let (dx, dy) = (d.values[2 * k], d.values[2 * k + 1]);
        // Exactly (a recorded 0 is +0, the sum starting from it).
        assert_eq!(f.values[2 * k], -1e-6 * dx, "frame {k}");
        assert_eq!(f.values[2 * k + 1], -1e-6 * dy);
        let want = 1e-3 / omega * (omega * d.times[k]).sin();
        assert!(
            (dx - want).abs() < 1e-3 * 1e-3 / omega,
            "frame {k}: {dx:e} against {want:e}"
        );
        assert_eq!(dy, 0.0);
        wrapped |= x.values[k] < 5e-6;
    }
    assert!(wrapped, "the bead crossed the boundary");
}

/// A twisted 3-D chain of 16 beads with bonds, angles and both dihedral
/// styles, set moving.
fn twisted_chain(steps: u64, dt_us: f64) -> String {
    format!(
        r#"
scene twist {{
  dimension 3
  timestep {dt_us} us
  steps {steps}
}}
type bead {{ mass 1e-11 kg }}
component turn(t = 0) {{
  particle p {{
    at (1 um * cos(t), 1 um * sin(t), 0.5 um * t)
    velocity (3 mm/s * cos(3 * t), 3 mm/s * sin(5 * t), 3 mm/s * cos(7 * t))
    type bead
  }}
}}
for i in 0 .. 16 {{ place turn(t = 0.9 * i) as chain[i] }}
bond harmonic backbone along chain {{ k 2e-2 N/m }}
angle cosine bend along chain {{ k 1e-16 J }}
dihedral harmonic twist along chain {{ k 1e-16 J }}
dihedral cosine stagger along chain {{ k 5e-17 J; n 3 }}
"#
    )
}

#[test]
fn nve_twisted_chain_with_angles_and_dihedrals_conserves_energy() {
    // Bonds: ω = sqrt(2k/m) = 6.3e4 rad/s, 0.1 us steps: ω dt = 0.006;
    // 2e5 steps are 200 bond periods. Angles and dihedrals are softer
    // (k/b² ≈ 1e-4 N/m, ω ≈ 3e3 rad/s: some ten periods). The twist and
    // the bends are at rest at the start; the threefold torsion is not.
    let m = model(&twisted_chain(200_000, 0.1));
    assert_eq!(m.dihedrals.len(), 26);
    let mut s = sim(&m);
    let e = s.energies();
    let e0 = e.total();
    let mut series = Vec::new();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    s.run(|s| {
        if s.step_index() % 100 == 0 {
            let e = s.energies();
            lo = lo.min(e.dihedral);
            hi = hi.max(e.dihedral);
            series.push(e.total());
        }
    })
    .unwrap();
    let worst = series.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max) / e0;
    let tenth = series.len() / 10;
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let drift = (mean(&series[series.len() - tenth..]) - mean(&series[..tenth])).abs() / e0;
    eprintln!(
        "NVE chain: E0 = {e0:.3e} J (dihedral {:.3e} J, ranging {lo:.3e} to {hi:.3e}), \
         2e5 steps: max |E - E0|/E0 = {worst:.3e}, drift {drift:.3e}",
        e.dihedral
    );
    // The torsions do work: their energy swings by a good part of E0.
    assert!(hi - lo > 0.05 * e0, "the dihedrals hardly move");
    assert!(worst < 1e-4, "energy fluctuates by {worst:e} (bound 1e-4)");
    assert!(
        drift < 1e-6,
        "energy drifts by {drift:e} over 2e5 steps (bound 1e-6)"
    );
}

#[test]
fn torsion_oscillators_ring_at_their_analytic_frequencies() {
    // Three anchors fixed, the fourth bead held by two rods on a circle of
    // radius ρ = 1 um about the central bond: the torque −dE/dφ turns it, so
    // m ρ² φ̈ = −k (φ − φ0) (harmonic, ω = sqrt(k / m ρ²) = 100 rad/s) and
    // = −k n² (φ − φ_min) for small swings of the cosine (ω = 300 rad/s for
    // n = 3). Both start at their minimum φ = 60 deg with a swing of 0.01
    // rad; 2000 steps per period of the faster, 10 periods of the slower.
    let (omega_h, omega_c) = (100.0, 300.0);
    let dt = 2.0 * std::f64::consts::PI / omega_c / 2000.0;
    let steps = (10.0 * 2.0 * std::f64::consts::PI / omega_h / dt) as u64;
    let v = |omega: f64| 0.01 * 1e-6 * omega * 1e6; // um/s
    let m = model(&format!(
        r#"
scene torsion {{
  dimension 3
  timestep {dt} s
  steps {steps}
}}
type anchor {{ mass 1e-11 kg; frozen }}
type bead {{ mass 1e-11 kg }}
component oscillator(v = 0 um/s) {{
  particle i {{ at (1 um, 0 um, 0 um); type anchor }}
  particle j {{ at (0 um, 0 um, 0 um); type anchor }}
  particle k {{ at (0 um, 0 um, 1 um); type anchor }}
  particle l {{ at (0.5 um, sqrt(3) / 2 * 1 um, 2 um); type bead; velocity (-sqrt(3) / 2 * v, 0.5 * v, 0 um/s) }}
  // Two rods to the axis hold l on its circle (else it drifts outwards).
  bond rigid between j, l
  bond rigid between k, l
}}
place oscillator(v = {vh} um/s) as h
place oscillator(v = {vc} um/s) as c at (10 um, 0 um, 0 um)
dihedral harmonic spring between h.i, h.j, h.k, h.l {{ k 1e-19 J }}
dihedral cosine threefold between c.i, c.j, c.k, c.l {{ k 1e-19 J; n 3 }}
"#,
        vh = v(omega_h),
        vc = v(omega_c),
    ));
    let mut s = sim(&m);
    let phi = |s: &Simulation, o: usize| {
        let x = |p: usize| s.state.pos[4 * o + p];
        dmp::potentials::dihedral::dihedral(x(0), x(1), x(2), x(3)) - std::f64::consts::PI / 3.0
    };
    // Upward zero crossings of φ − 60°, interpolated, for each oscillator.
    let mut crossings = [Vec::new(), Vec::new()];
    let mut prev = [(0.0, 0.0); 2];
    s.run(|s| {
        for o in 0..2 {
            let y = phi(s, o);
            if prev[o].1 < 0.0 && y >= 0.0 {
                let t = prev[o].0 + (s.time() - prev[o].0) * (-prev[o].1) / (y - prev[o].1);
                crossings[o].push(t);
            }
            prev[o] = (s.time(), y);
        }
    })
    .unwrap();
    // The cosine is a pendulum in n φ: its swing of n × 0.01 rad lowers
    // the frequency by (0.03)²/16.
    let omega_c = omega_c * (1.0 - 0.03f64.powi(2) / 16.0);
    for (o, omega) in [(0, omega_h), (1, omega_c)] {
        let c = &crossings[o];
        let n = c.len() - 1;
        let measured = 2.0 * std::f64::consts::PI * n as f64 / (c[n] - c[0]);
        let rel = (measured - omega).abs() / omega;
        eprintln!(
            "torsion {}: ω = {measured:.6} rad/s against {omega} ({rel:.2e}, {n} periods)",
            ["harmonic", "cosine n = 3"][o]
        );
        assert!(n >= 9);
        assert!(rel < 1e-5, "frequency off by {rel:e}");
    }
}

#[test]
fn engine_setup_errors_are_typed_with_codes_and_hints() {
    use dmp::engine::{EngineError, SetupError};
    let build = |text: &str| {
        let src = dmp::model::load_str("setup.dmp", text).unwrap_or_else(|e| panic!("{:?}", e.1));
        src.build(&dmp::model::Realization::default())
            .expect("valid")
    };
    // A periodic box shorter than twice the cutoff plus the skin.
    let m = build(
        "scene s { dimension 2; x 0 um .. 5 um, periodic; y 0 um .. 50 um; timestep 1 us; steps 1 }
         type bead { mass 1e-12 kg }
         particle a { at (1 um, 1 um); type bead }
         pair soft r between all { A 1e-15 J; rc 2 um }",
    );
    let Err(e) = Simulation::new(&m) else {
        panic!("a 5 um periodic box with a 2 um cutoff runs");
    };
    assert!(
        matches!(
            e,
            EngineError::Setup(SetupError::PeriodicBoxTooShort { axis: "x", .. })
        ),
        "{e}"
    );
    assert_eq!(e.code(), "dmp::engine::periodic_box");
    assert!(e.hint().contains("periodic axis longer"));
    // Overdamped motion of a particle without drag.
    let m = build(
        "scene s { dimension 2; timestep 1 us; steps 1; integrator overdamped }
         type bead { mass 1e-12 kg }
         particle a { at (1 um, 1 um); type bead }",
    );
    let Err(e) = Simulation::new(&m) else {
        panic!("a particle without drag runs overdamped");
    };
    assert_eq!(e, EngineError::Setup(SetupError::NoDrag { particle: 0 }));
    assert_eq!(e.code(), "dmp::engine::drag");
}

/// The signals of a run of `m`, by sensor name.
fn run_signals(m: &Model) -> std::collections::HashMap<String, dmp::engine::Signal> {
    let mut s = sim(m);
    s.run(|_| {}).unwrap();
    s.signals().map(|g| (g.name.clone(), g.clone())).collect()
}

#[test]
fn a_frozen_anchor_reads_the_opposite_of_the_force_on_its_bead() {
    // A bead on a harmonic bond (rest 2 um) to a frozen anchor, set
    // swinging: the bond's force on the anchor is the reaction, exactly
    // −(force on the bead) at every frame. Recording it leaves the bead's
    // trajectory unchanged bit for bit.
    let scene = |sensors: &str| {
        model(&format!(
            "scene s {{ dimension 2; timestep 0.1 us; steps 3000 }}\n\
             type bead {{ mass 1e-11 kg }}\n\
             type post {{ mass 1e-11 kg; frozen }}\n\
             particle anchor {{ at (0 um, 0 um); type post }}\n\
             particle bead {{ at (2.5 um, 0.5 um); type bead; velocity (0 mm/s, 20 mm/s) }}\n\
             bond harmonic spring between anchor, bead {{ k 1e-2 N/m; length 2 um }}\n\
             sensor x {{ record position; of bead; component all; every 1 us }}\n{sensors}"
        ))
    };
    let with = run_signals(&scene(
        "sensor f { record force; of anchor, bead; component all; every 1 us }",
    ));
    let without = run_signals(&scene(
        "sensor f { record force; of bead; component all; every 1 us }",
    ));
    let f = &with["f"];
    assert_eq!(f.channels.len(), 4, "anchor x, y, then bead x, y");
    assert_eq!(f.frames(), 301);
    let mut largest = 0.0f64;
    for k in 0..f.frames() {
        let v = &f.values[4 * k..4 * k + 4];
        assert_eq!([v[0], v[1]], [-v[2], -v[3]], "frame {k}");
        assert_eq!(
            [v[2], v[3]],
            without["f"].values[2 * k..2 * k + 2],
            "frame {k}"
        );
        largest = largest.max(v[0].hypot(v[1]));
    }
    // The bond starts stretched by 0.55 um: 5.5e-9 N.
    assert!(
        largest > 3e-9,
        "the anchor reads the bond's pull: {largest:e} N"
    );
    assert_eq!(with["x"].values, without["x"].values);
}

#[test]
fn a_bead_pressed_on_a_frozen_wall_by_a_soft_pair_reads_equal_and_opposite() {
    // A bead thrown at a wall of frozen particles 1 um apart (closer than
    // the contact's reach, so pairs of two wall particles exist and stay
    // unevaluated: their force is internal to the wall). The sum of the
    // wall's forces is −(force on the bead) at every frame, to rounding.
    let m = model(
        "scene s { dimension 2; timestep 0.1 us; steps 4000 }\n\
         type bead { mass 1e-11 kg }\n\
         type brick { mass 1e-11 kg; frozen }\n\
         line wall { from (-5 um, 0 um); direction (1, 0); spacing 1 um; count 11; type brick }\n\
         particle bead { at (0.3 um, 3 um); type bead; velocity (0 mm/s, -10 mm/s) }\n\
         pair soft contact between wall, bead { A 5e-15 J; rc 2.2 um }\n\
         sensor wall_force { record force; of wall; component all; reduce sum; every 1 us }\n\
         sensor bead_force { record force; of bead; component all; every 1 us }\n\
         sensor brick { record force; of wall[0], wall[1]; component magnitude; reduce max; every 1 us }",
    );
    let sig = run_signals(&m);
    let (w, b) = (&sig["wall_force"], &sig["bead_force"]);
    let (mut contact, mut worst) = (0, 0.0f64);
    for k in 0..w.frames() {
        let (fw, fb) = (&w.values[2 * k..2 * k + 2], &b.values[2 * k..2 * k + 2]);
        let scale = fb[0].hypot(fb[1]);
        for c in 0..2 {
            if scale > 0.0 {
                worst = worst.max((fw[c] + fb[c]).abs() / scale);
            }
            assert!(
                (fw[c] + fb[c]).abs() <= 1e-12 * scale,
                "frame {k}: wall {fw:?}, bead {fb:?}"
            );
        }
        if fb[1] > 1e-12 {
            contact += 1;
        }
    }
    eprintln!("wall + bead: at most {worst:.1e} of the bead's force");
    assert!(contact > 10, "the bead touched the wall ({contact} frames)");
    // The far end of the wall never meets the bead: its neighbours in the
    // wall exert nothing on it.
    assert!(sig["brick"].values.iter().all(|&f| f == 0.0));
}

#[test]
fn forces_sum_to_zero_over_a_closed_system_with_frozen_particles() {
    // The twisted chain (bonds, angles, both dihedral styles) with a soft
    // contact, and three of its beads frozen, two of them bonded: the
    // total force over every particle, frozen ones included, is zero to
    // rounding at every frame, and the mobile beads move as when only
    // theirs is recorded.
    let scene = |of: &str| {
        model(&format!(
            "{}\ngroup posts = chain[0] + chain[1] + chain[9]\n\
             fix freeze hold {{ on posts }}\n\
             pair soft contact between chain, chain {{ A 1e-16 J; rc 1.5 um; exclude bonded }}\n\
             sensor total {{ record force; of {of}; component all; reduce sum; every 2 us }}\n\
             sensor largest {{ record force; of chain; component magnitude; reduce max; every 2 us }}\n\
             sensor x {{ record position; of chain; component all; every 2 us }}",
            twisted_chain(2000, 0.05)
        ))
    };
    let with = run_signals(&scene("chain"));
    let without = run_signals(&scene("chain - posts"));
    let (total, largest) = (&with["total"], &with["largest"]);
    assert_eq!(total.frames(), 51);
    let mut worst = 0.0f64;
    for k in 0..total.frames() {
        let scale = largest.values[k];
        assert!(scale > 0.0);
        for c in 0..3 {
            let sum = total.values[3 * k + c];
            worst = worst.max(sum.abs() / scale);
            assert!(
                sum.abs() <= 1e-12 * scale,
                "frame {k}: Σ F = {sum:e} of {scale:e} N"
            );
        }
    }
    eprintln!("closed chain: |Σ F| at most {worst:.1e} of the largest force");
    assert_eq!(with["x"].values, without["x"].values);
}
