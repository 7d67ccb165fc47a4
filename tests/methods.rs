#![allow(clippy::needless_range_loop)]
//! The particle methods beyond the lattice spring model against analytic
//! results: heat conduction, Langevin dynamics, DEM contacts and SPH flows.
//! Most run a shipped scene (`scenes/`), so the scenes themselves are what
//! is validated. Each test prints its measured error and states its bound.

use std::path::Path;

use dmp::engine::Simulation;
use dmp::model::{self, Model, Realization};

fn realization(run: u64) -> Realization {
    Realization {
        seed: None,
        run_index: Some(run),
        population: None,
    }
}

/// A shipped scene with `--set` overrides.
fn scene(name: &str, sets: &[(&str, &str)]) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    let mut src = model::load(&path).unwrap_or_else(|e| panic!("{name}: {e:?}"));
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    src.set_overrides(&sets)
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    src.build(&realization(0))
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

/// A scene written in the test, built for run 0.
fn built(name: &str, text: &str) -> Model {
    let src = model::load_str(name, text).unwrap_or_else(|e| panic!("{:?}", e.1));
    src.build(&realization(0))
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

fn run(m: &Model) -> Simulation {
    let mut s = Simulation::new(m).unwrap_or_else(|e| panic!("{e}"));
    s.run(|_| {}).unwrap_or_else(|e| panic!("{e}"));
    s
}

/// T(x, t) of a rod of length L at T0 whose end x = 0 is held at T1 from
/// t = 0 and whose end x = L stays at T0 (a sine series).
fn rod_analytic(x: f64, t: f64, l: f64, alpha: f64, t0: f64, t1: f64) -> f64 {
    let mut s = t1 + (t0 - t1) * x / l;
    for n in 1..2000 {
        let k = n as f64 * std::f64::consts::PI / l;
        s += 2.0 * (t0 - t1) / (n as f64 * std::f64::consts::PI)
            * (k * x).sin()
            * (-alpha * k * k * t).exp();
    }
    s
}

#[test]
fn heat_rod_follows_the_analytic_transient() {
    let m = scene("heat_rod.dmp", &[]);
    let s = run(&m);
    let sig = s
        .signals()
        .find(|g| g.name == "profile")
        .expect("profile sensor");
    let n = sig.channels.len();
    let (dx, g, mc) = (1e-3, 0.05, 1e-3 * 500.0);
    let l = (n - 1) as f64 * dx;
    let alpha = g * dx * dx / mc;
    let mut worst: f64 = 0.0;
    // Skip the first frames: the lattice and the continuum differ in the
    // highest modes of the initial step, which die out within a few
    // lattice times dx²/α = 10 s.
    for f in 1..sig.frames() {
        let t = sig.times[f];
        for c in 0..n {
            let x = c as f64 * dx;
            let want = rod_analytic(x, t, l, alpha, 300.0, 400.0);
            let got = sig.values[f * n + c];
            worst = worst.max((got - want).abs() / 100.0);
        }
    }
    println!(
        "heat rod: largest error {:.3} % of the end difference",
        100.0 * worst
    );
    assert!(
        worst < 0.02,
        "rod differs from the analytic transient by {worst}"
    );
}

const K_B: f64 = 1.380_649e-23;

/// Mean squared displacement per particle over windows of `lag` frames of a
/// position sensor with `component all` in 2-D, averaged over every
/// non-overlapping window.
fn msd(sig: &dmp::engine::Signal, lag: usize) -> f64 {
    let n = sig.channels.len();
    let (mut sum, mut count) = (0.0, 0usize);
    let mut f = 0;
    while f + lag < sig.frames() {
        for c in 0..n {
            let d = sig.values[(f + lag) * n + c] - sig.values[f * n + c];
            sum += d * d;
        }
        count += n / 2;
        f += lag;
    }
    sum / count as f64
}

fn brownian(text: &str) -> (f64, f64) {
    let src = model::load_str("brownian.dmp", text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&realization(0))
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    let s = run(&m);
    let track = s.signals().find(|g| g.name == "track").expect("track");
    let lag_t = track.times[1] - track.times[0];
    let got = msd(track, 1);
    let (t, gamma, mass) = (300.0, 1e-9, 1e-15);
    let d = K_B * t / gamma;
    let tau = mass / gamma;
    let want = if text.contains("overdamped") {
        4.0 * d * lag_t
    } else {
        4.0 * d * (lag_t - tau * (1.0 - (-lag_t / tau).exp()))
    };
    let heat = s.signals().find(|g| g.name == "heat").expect("heat");
    let nb = track.channels.len() / 2;
    // After 10 τ the velocities have forgotten their start.
    let frames: Vec<f64> = heat
        .times
        .iter()
        .zip(&heat.values)
        .filter(|(t, _)| **t > 10.0 * tau)
        .map(|(_, v)| *v)
        .collect();
    let ke = frames.iter().sum::<f64>() / frames.len() as f64;
    let equipartition = ke / (nb as f64 * K_B * t);
    (got / want - 1.0, equipartition - 1.0)
}

#[test]
fn langevin_beads_diffuse_with_einstein_coefficient_and_hold_equipartition() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/brownian.dmp");
    let text = std::fs::read_to_string(path).expect("scene");
    let (msd_err, ke_err) = brownian(&text);
    println!(
        "Langevin (Verlet, OBABO): D off by {:.2} %, kinetic energy off equipartition by {:.2} %",
        100.0 * msd_err,
        100.0 * ke_err
    );
    assert!(msd_err.abs() < 0.05, "D = k_B T/γ missed by {msd_err}");
    assert!(ke_err.abs() < 0.02, "equipartition missed by {ke_err}");
}

#[test]
fn brownian_dynamics_diffuse_with_einstein_coefficient() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/brownian.dmp");
    let text = std::fs::read_to_string(path)
        .expect("scene")
        .replace("seed 5", "seed 5\n  integrator overdamped");
    let (msd_err, _) = brownian(&text);
    println!("Brownian (overdamped): D off by {:.2} %", 100.0 * msd_err);
    assert!(msd_err.abs() < 0.05, "D = k_B T/γ missed by {msd_err}");
}

#[test]
fn dem_head_on_collision_gives_back_the_restitution() {
    let mut worst: f64 = 0.0;
    for e in ["0.3", "0.8", "0.95"] {
        let m = scene("dem_collision.dmp", &[("e", e)]);
        let s = run(&m);
        let v = s.signals().find(|g| g.name == "speed").expect("speed");
        let last = v.values.len() - 2;
        let (before, after) = (
            v.values[1] - v.values[0],
            v.values[last] - v.values[last + 1],
        );
        let got = after / before;
        let want: f64 = e.parse().unwrap();
        println!("DEM: restitution {want}: measured {got:.5}");
        worst = worst.max((got / want - 1.0).abs());
    }
    println!("DEM: largest restitution error {:.3} %", 100.0 * worst);
    assert!(worst < 0.01, "restitution off by {worst}");
}

/// Velocity of plane Poiseuille flow started from rest at time t, height y
/// (walls at 0 and d), body force f, kinematic viscosity nu.
fn poiseuille(y: f64, t: f64, d: f64, f: f64, nu: f64) -> f64 {
    let mut u = f * y * (d - y) / (2.0 * nu);
    for k in 0..200 {
        let n = (2 * k + 1) as f64;
        let a = n * std::f64::consts::PI / d;
        u -= 4.0 * f * d * d / (nu * (n * std::f64::consts::PI).powi(3))
            * (a * y).sin()
            * (-nu * a * a * t).exp();
    }
    u
}

#[test]
fn sph_poiseuille_flow_reaches_the_parabolic_profile() {
    let m = scene("poiseuille.dmp", &[]);
    let s = run(&m);
    let ys = s.signals().find(|g| g.name == "height").expect("height");
    let us = s.signals().find(|g| g.name == "speed").expect("speed");
    let n = ys.channels.len();
    let (d, f, nu) = (1e-3, 2e-4, 1e-6);
    let umax = f * d * d / (8.0 * nu);
    let mut worst_profile: f64 = 0.0;
    for fr in 1..ys.frames() {
        let t = ys.times[fr];
        for c in 0..n {
            let (y, u) = (ys.values[fr * n + c], us.values[fr * n + c]);
            worst_profile = worst_profile.max((u - poiseuille(y, t, d, f, nu)).abs() / umax);
        }
    }
    // Centre line at the end: the layers next to y = d/2.
    let last = ys.frames() - 1;
    let centre: Vec<f64> = (0..n)
        .filter(|&c| (ys.values[last * n + c] - 0.5 * d).abs() < 0.03 * d)
        .map(|c| us.values[last * n + c])
        .collect();
    assert!(!centre.is_empty());
    let uc = centre.iter().sum::<f64>() / centre.len() as f64;
    let want = poiseuille(0.5 * d - 0.025 * d, ys.times[last], d, f, nu);
    let err = uc / want - 1.0;
    println!(
        "SPH Poiseuille: centre line {:+.2} % against the analytic steady profile; largest deviation over the transient {:.2} % of u_max",
        100.0 * err,
        100.0 * worst_profile
    );
    assert!(err.abs() < 0.03, "centre-line velocity off by {err}");
    assert!(
        worst_profile < 0.05,
        "profile off by {worst_profile} of u_max"
    );
}

#[test]
fn sph_taylor_green_vortex_decays_at_the_viscous_rate() {
    let m = scene("taylor_green.dmp", &[]);
    let s = run(&m);
    let e = s.signals().find(|g| g.name == "energy").expect("energy");
    let (l, nu) = (1e-3, 1e-6);
    let rate = 16.0 * std::f64::consts::PI.powi(2) * nu / (l * l);
    // Least-squares slope of ln E after the first millisecond (the
    // pressure field the initial state lacks forms acoustically).
    let pts: Vec<(f64, f64)> = e
        .times
        .iter()
        .zip(&e.values)
        .filter(|(t, _)| **t > 1e-3)
        .map(|(t, v)| (*t, v.ln()))
        .collect();
    let k = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / k,
        pts.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    let err = -slope / rate - 1.0;
    println!(
        "SPH Taylor-Green: energy decay rate {:.1}/s against {:.1}/s ({:+.2} %)",
        -slope,
        rate,
        100.0 * err
    );
    assert!(err.abs() < 0.05, "decay rate off by {err}");
}

/// Martin & Moyce (1952), n² = 2, a = 2.25 in: front Z = x/a at
/// T = t √(2g/a) (their Fig. 3, as tabulated by the PySPH project; the
/// same points appear in TrixiParticles' validation against t √(g/a)).
const MARTIN_MOYCE: &[(f64, f64)] = &[
    (0.832, 1.217),
    (1.219, 1.474),
    (1.997, 2.292),
    (2.547, 2.995),
];

#[test]
fn sph_dam_break_front_follows_martin_and_moyce() {
    // At half the shipped resolution (800 fluid particles) to stay quick;
    // the README quotes the shipped scene.
    let m = scene("dam_break.dmp", &[("dx", "a / 20")]);
    let s = run(&m);
    let f = s.signals().find(|g| g.name == "front").expect("front");
    let (a, g): (f64, f64) = (0.05715, 9.81);
    let scale = (2.0 * g / a).sqrt();
    let mut worst: f64 = 0.0;
    for &(t, z) in MARTIN_MOYCE {
        let k = f
            .times
            .iter()
            .position(|&x| x * scale >= t)
            .expect("the run covers the data");
        let (t0, t1) = (f.times[k - 1] * scale, f.times[k] * scale);
        let (z0, z1) = (f.values[k - 1] / a, f.values[k] / a);
        let got = z0 + (z1 - z0) * (t - t0) / (t1 - t0);
        println!(
            "SPH dam break: T {t:.3}: front Z {got:.3}, measured {z:.3} ({:+.1} %)",
            100.0 * (got / z - 1.0)
        );
        worst = worst.max((got / z - 1.0).abs());
    }
    // Inviscid 2-D SPH runs ahead of the experiment, whose gate took time
    // to lift and whose floor has friction; the bound catches a front that
    // is wrong, not one that is 10 % early.
    assert!(worst < 0.2, "front off the measurements by {worst}");
}

/// Root-mean-square displacement of the particles of `kind` over the second
/// half of a run of the freezing droplet; with `check`, also asserts that
/// water turns to ice exactly on the step its temperature crosses 273 K.
/// Returns (rms displacement, particles switched, ice at the end).
fn droplet(sets: &[(&str, &str)], kind: &str, check: bool) -> (f64, usize, usize) {
    let m = scene("freezing_droplet.dmp", sets);
    let ty = |n: &str| m.types.iter().position(|t| t.name == n).unwrap() as u32;
    let (water, ice, watched) = (ty("water"), ty("ice"), ty(kind));
    let col = m
        .particles
        .properties
        .iter()
        .position(|c| c.name == "temperature")
        .unwrap();
    let mut s = Simulation::new(&m).unwrap_or_else(|e| panic!("{e}"));
    let half = s.total_steps() / 2;
    let mut switched = 0;
    let mut before: Vec<(u32, f64)> = (0..s.state.len())
        .map(|i| (s.state.kind[i], s.state.props[col][i]))
        .collect();
    let mut reference = Vec::new();
    while s.step_index() < s.total_steps() {
        s.step().unwrap_or_else(|e| panic!("{e}"));
        if check {
            for i in 0..s.state.len() {
                let (k, t) = (s.state.kind[i], s.state.props[col][i]);
                // Never water below the threshold after a step, and water
                // turns to ice on the step its temperature crosses it.
                assert!(!(k == water && t < 273.0), "particle {i} is water at {t} K");
                if before[i].0 == water && k == ice {
                    assert!(
                        before[i].1 >= 273.0 && t < 273.0,
                        "particle {i}: {} K → {t} K",
                        before[i].1
                    );
                    switched += 1;
                }
                before[i] = (k, t);
            }
        }
        if s.step_index() == half {
            reference = s.state.pos.clone();
        }
    }
    let moved: Vec<f64> = (0..s.state.len())
        .filter(|&i| s.state.kind[i] == watched)
        .map(|i| {
            (s.state.pos[i][0] - reference[i][0]).powi(2)
                + (s.state.pos[i][1] - reference[i][1]).powi(2)
        })
        .collect();
    let rms = (moved.iter().sum::<f64>() / moved.len().max(1) as f64).sqrt();
    let n_ice = s.state.kind.iter().filter(|&&k| k == ice).count();
    (rms, switched, n_ice)
}

#[test]
fn freezing_droplet_switches_on_the_threshold_and_the_ice_holds_its_shape() {
    let dx = 0.5e-3;
    let (ice_rms, switched, n_ice) = droplet(&[], "ice", true);
    // The same drop that never freezes (the threshold out of reach).
    let (water_rms, _, none) = droplet(&[("T_melt", "0 K")], "water", false);
    println!(
        "freezing droplet: {switched} particles froze on the step they crossed 273 K ({n_ice} ice at the end); over the second half the ice moved {:.3} spacings (rms), the unfrozen drop {:.1}",
        ice_rms / dx,
        water_rms / dx
    );
    assert_eq!(none, 0);
    assert!(n_ice > 300, "only {n_ice} particles froze");
    assert!(ice_rms < 0.1 * dx, "the ice deformed by {ice_rms} m (rms)");
    assert!(
        water_rms > 10.0 * ice_rms,
        "the liquid moved only {water_rms} m (rms)"
    );
}

#[test]
fn cilium_in_sph_flow_bends_downstream_and_settles() {
    let m = scene("cilium_in_flow.dmp", &[]);
    let s = run(&m);
    let tip = s.signals().find(|g| g.name == "tip").expect("tip");
    let n = tip.frames();
    let x = |f: usize| tip.values[2 * f];
    let (x0, xe) = (x(0), x(n - 1));
    // Settled: the last 0.2 s move the tip by under 1 % of its deflection.
    let late = (x(n - 1) - x(n - 11)).abs();
    println!(
        "cilium in flow: tip deflected {:.0} µm downstream; over the last 0.2 s it moved {:.2} µm; rigid bonds hold to {:.1e}",
        1e6 * (xe - x0),
        1e6 * late,
        s.max_rod_error()
    );
    assert!(xe - x0 > 50e-6, "the flow barely bent the cilium");
    assert!(late < 0.01 * (xe - x0), "the cilium has not settled");
    assert!(s.max_rod_error() < 1e-9);
}

#[test]
fn sph_dem_and_langevin_do_not_depend_on_the_thread_count() {
    // Scenes above the size at which rows run in parallel (4096).
    for (name, steps) in [("dam_break.dmp", 150u64), ("brownian.dmp", 200)] {
        let mut m = scene(name, &[]);
        if name == "brownian.dmp" {
            // Larger than the shipped 1024 beads: several parallel chunks.
            m = {
                let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("scenes")
                    .join(name);
                let text = std::fs::read_to_string(path)
                    .unwrap()
                    .replace("to (31 um, 31 um)", "to (79 um, 79 um)");
                let src =
                    model::load_str("brownian.dmp", &text).unwrap_or_else(|e| panic!("{:?}", e.1));
                src.build(&realization(0))
                    .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
            };
        }
        assert!(
            m.particles.len() > 4096,
            "{name}: too small to run in parallel"
        );
        let go = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut s = Simulation::new(&m).unwrap();
                for _ in 0..steps {
                    s.step().unwrap();
                }
                // Bits, so that NaN (a property a type lacks) compares equal.
                let props: Vec<Vec<u64>> = s
                    .state
                    .props
                    .iter()
                    .map(|c| c.iter().map(|x| x.to_bits()).collect())
                    .collect();
                (s.state.pos.clone(), s.state.vel.clone(), props)
            })
        };
        let (one, two) = (go(1), go(2));
        assert!(one == two, "{name}: 1 and 2 threads differ");
    }
}

/// A disk launched sliding at 0.1 m/s, without spin, on a flat floor (a
/// frozen disk of radius 10 m), with friction 0.3 and `extra` contact keys.
fn rolling_scene(duration: &str, extra: &str, sensor: &str) -> String {
    format!(
        r#"
scene rolling {{
  dimension 2
  timestep 0.5 us
  duration {duration}
}}
type disk {{ mass 1 mg; radius 0.5 mm }}
type ground {{ mass 1 kg; radius 10 m; frozen }}
particle floor {{ at (0 m, -10 m); type ground }}
particle wheel {{ at (0 mm, 0.4995 mm); type disk; velocity (0.1 m/s, 0 m/s) }}
pair dem contact between wheel, floor {{ kn 1000 N/m; restitution 0.5; friction 0.3{extra} }}
fix accel gravity on wheel {{ accel (0 m/s^2, -9.81 m/s^2) }}
{sensor}
"#
    )
}

#[test]
fn dem_friction_turns_a_sliding_disk_into_a_rolling_one() {
    // A disk launched sliding (no spin) on a flat floor (a frozen disk of
    // radius 10 m): friction slows it and spins it up until its surface no
    // longer slips. The torque about the contact point is zero throughout,
    // so it then rolls at v0 / (1 + I/mR²) = 2/3 v0, ω = v/R.
    let text = rolling_scene("20 ms", "", "");
    let src = model::load_str("rolling.dmp", &text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src.build(&realization(0)).unwrap();
    let s = run(&m);
    let (v, w) = (s.state.vel[1][0], s.state.omega[1][2]);
    let r = 0.5e-3;
    println!(
        "DEM rolling: v/v0 = {:.5} (2/3 = 0.66667), surface slip (v + ωR)/v = {:.1e}",
        v / 0.1,
        (v + w * r) / v
    );
    assert!(
        (v / 0.1 - 2.0 / 3.0).abs() < 0.01 * 2.0 / 3.0,
        "final speed {v}"
    );
    // Rolling: the contact point is at rest, v = −ωR (ω clockwise).
    assert!(
        ((v + w * r) / v).abs() < 1e-3,
        "still slipping: v {v}, ωR {}",
        w * r
    );
}

#[test]
fn dem_rolling_resistance_slows_a_rolling_disk_at_the_analytic_rate() {
    // The disk of the previous test, with rolling resistance μ_r: once it
    // rolls, the torque μ_r R |F_n| = μ_r R m g against its rotation
    // decelerates it at μ_r g / (1 + I/mR²) = ⅔ μ_r g (static friction
    // keeps it rolling).
    let text = rolling_scene(
        "40 ms",
        "; rolling 0.05",
        "sensor speed { record velocity; of wheel; component x; every 1 ms }",
    );
    let src = model::load_str("rolling.dmp", &text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src.build(&realization(0)).unwrap();
    let s = run(&m);
    let v = s.signals().find(|g| g.name == "speed").expect("speed");
    // Rolling from v0 / (3 μ g) ≈ 11 ms on; fit the slope over 20–35 ms.
    let pts: Vec<(f64, f64)> = v
        .times
        .iter()
        .zip(&v.values)
        .filter(|(t, _)| (0.02..=0.035).contains(*t))
        .map(|(t, x)| (*t, *x))
        .collect();
    let k = pts.len() as f64;
    let (mt, mv) = (
        pts.iter().map(|p| p.0).sum::<f64>() / k,
        pts.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let slope = pts.iter().map(|p| (p.0 - mt) * (p.1 - mv)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
    let want = -2.0 / 3.0 * 0.05 * 9.81;
    println!(
        "DEM rolling resistance: deceleration {slope:.5} m/s² against {want:.5} ({:+.2} %)",
        100.0 * (slope / want - 1.0)
    );
    assert!(
        (slope / want - 1.0).abs() < 0.02,
        "deceleration {slope} against {want}"
    );
}

#[test]
fn a_particle_that_changes_type_leaves_the_thermostat_and_holds_of_its_old_type() {
    // Two beads start as `liquid` below the threshold, so both switch to
    // `ice` after the first step. The bath is written for `liquid`, the
    // hold for `ice` (empty at the start): after the switch no noise may
    // reach the beads (they fly free, at constant velocity) and the hold
    // must set their temperature. The third bead is held as `warm` and
    // stays in the bath.
    let text = r#"
scene t { dimension 2; timestep 1 us; steps 40 }
type liquid { mass 1e-15 kg; temperature = 250 K }
type ice { mass 1e-15 kg; temperature = 250 K }
type warm { mass 1e-15 kg; temperature = 300 K }
line beads { from (0 um, 0 um); to (10 um, 0 um); count 2; type liquid }
particle w { at (0 um, 10 um); type warm }
fix langevin bath on type(liquid) + type(warm) { temperature 300 K; gamma 1e-9 kg/s }
fix hold cold on type(ice) { temperature = 100 K }
transition freeze from liquid to ice when temperature < 273 K
"#;
    let m = built("retype.dmp", text);
    let mut s = Simulation::new(&m).unwrap_or_else(|e| panic!("{e}"));
    let col = m
        .particles
        .properties
        .iter()
        .position(|c| c.name == "temperature")
        .expect("a temperature column");
    s.step().unwrap();
    // The hold acts on the step of the switch, not one step later.
    assert_eq!(s.state.kind[0], 1);
    assert_eq!(s.state.props[col][0], 100.0);
    s.step().unwrap();
    let v1: Vec<[f64; 3]> = s.state.vel.clone();
    for _ in 0..20 {
        s.step().unwrap();
    }
    for i in 0..2 {
        assert_eq!(s.state.kind[i], 1, "bead {i} is ice");
        assert_eq!(
            s.state.vel[i], v1[i],
            "bead {i} still feels the liquid's bath"
        );
        assert_eq!(s.state.props[col][i], 100.0, "the ice hold missed bead {i}");
    }
    assert_ne!(s.state.vel[2], v1[2], "the warm bead left the bath");
    assert_eq!(s.state.props[col][2], 300.0);
}

#[test]
fn a_particle_that_takes_a_type_frozen_by_a_fix_stops() {
    let text = r#"
scene t { dimension 2; timestep 1 us; steps 20 }
type liquid { mass 1e-15 kg; temperature = 250 K }
type solid { mass 1e-15 kg; temperature = 250 K }
particle p { at (0 um, 0 um); type liquid; velocity (1 mm/s, 0 mm/s) }
fix freeze on type(solid)
transition set from liquid to solid when temperature < 273 K
"#;
    let m = built("freeze.dmp", text);
    let mut s = Simulation::new(&m).unwrap_or_else(|e| panic!("{e}"));
    s.step().unwrap();
    let at = s.state.pos[0];
    assert!(at[0] > 0.0, "it moved on its first step, as a liquid");
    assert!(s.state.frozen[0], "the solid's freeze did not take it");
    for _ in 0..10 {
        s.step().unwrap();
    }
    assert_eq!(s.state.pos[0], at);
}

/// The acoustic energy of the standing wave ρ' ∝ cos kx, v ∝ sin kx in a
/// periodic box: (c0 a_ρ / ρ0)² + a_v², from the mode's projections.
fn acoustic_energy(s: &Simulation, col: usize, k: f64, rho0: f64, c0: f64) -> f64 {
    let n = s.state.len() as f64;
    let (mut ar, mut av) = (0.0, 0.0);
    for i in 0..s.state.len() {
        let x = s.state.pos[i][0];
        ar += (s.state.props[col][i] - rho0) * (k * x).cos();
        av += s.state.vel[i][0] * (k * x).sin();
    }
    let (ar, av) = (2.0 * ar / n, 2.0 * av / n);
    (c0 * ar / rho0).powi(2) + av * av
}

/// Decay rate of the acoustic energy, 1/s, over 10 periods of a standing
/// wave of wavelength L = 1 mm, c0 = 1 m/s, with density diffusion `delta`.
fn acoustic_decay(delta: f64) -> f64 {
    let text = format!(
        r#"
scene wave {{ dimension 2; x 0 mm .. 1 mm, periodic; y 0 mm .. 0.2 mm, periodic; timestep 5 us; steps 2000 }}
param dx = 25 um
type water {{ mass 1000 kg/m^3 * dx^2 * dx; density = 1000 kg/m^3 }}
rect fluid {{ from (0.5 * dx, 0.5 * dx); to (1 mm, 0.2 mm); spacing dx; type water; density = 1000 kg/m^3 * (1 + 1e-3 * cos(2 * pi * x / 1 mm)) }}
pair sph water between fluid {{ h 1.3 * dx; rho0 1000 kg/m^3; c0 1 m/s; exponent 1; thickness dx; delta {delta} }}
"#
    );
    let m = built("wave.dmp", &text);
    let col = m
        .particles
        .properties
        .iter()
        .position(|c| c.name == "density")
        .expect("density");
    let k = 2.0 * std::f64::consts::PI / 1e-3;
    let mut s = Simulation::new(&m).unwrap_or_else(|e| panic!("{e}"));
    // Least squares of ln E against t, sampled every half period.
    let (mut st, mut sy, mut stt, mut sty, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    while s.step_index() < m.scene.steps {
        s.step().unwrap();
        if s.step_index().is_multiple_of(100) {
            let (t, y) = (s.time(), acoustic_energy(&s, col, k, 1000.0, 1.0).ln());
            st += t;
            sy += y;
            stt += t * t;
            sty += t * y;
            n += 1.0;
        }
    }
    -(n * sty - st * sy) / (n * stt - st * st)
}

#[test]
fn density_diffusion_damps_a_sound_wave_at_delta_h_c0_k_squared() {
    // δ-SPH adds δ h c0 ∇²ρ to the continuity equation, so a standing
    // wave's acoustic energy decays at D k² with D = δ h c0 (its amplitude
    // at D k² / 2); without it the scheme (no viscosity) barely damps.
    let base = acoustic_decay(0.0);
    let with = acoustic_decay(0.1);
    let k = 2.0 * std::f64::consts::PI / 1e-3;
    let want = 0.1 * 1.3 * 25e-6 * 1.0 * k * k;
    let got = with - base;
    let err = got / want - 1.0;
    eprintln!("δ-SPH: energy decay {with:.2}/s against {base:.3}/s without; the diffusion's {got:.2}/s, D k² = {want:.2}/s ({:+.1} %)", 100.0 * err);
    assert!(
        base.abs() < 0.05 * want,
        "the scheme alone damps at {base}/s"
    );
    assert!(
        err.abs() < 0.1,
        "δ-SPH damps at {got}/s, not D k² = {want}/s"
    );
}

#[test]
fn sph_conduction_relaxes_a_temperature_wave_at_alpha_k_squared() {
    // Cleary–Monaghan conduction tends to κ ∇²T / (ρ c): a temperature
    // profile T0 + ΔT cos kx in a periodic box decays as exp(−α k² t),
    // α = κ / (ρ c). The particles carry no force and stay on their lattice.
    let text = r#"
scene rod { dimension 2; x 0 mm .. 1 mm, periodic; y 0 mm .. 0.2 mm, periodic; timestep 0.1 ms; steps 1000 }
param dx = 25 um
type water { mass 1000 kg/m^3 * dx^2 * dx; density = 1000 kg/m^3; temperature = 300 K; specific_heat = 4186 J/kg/K }
rect fluid { from (0.5 * dx, 0.5 * dx); to (1 mm, 0.2 mm); spacing dx; type water; temperature = 300 K + 10 K * cos(2 * pi * x / 1 mm) }
pair conduction heat between fluid { conductivity 0.6 W/m/K; h 1.3 * dx; thickness dx }
"#;
    let m = built("sph_heat.dmp", text);
    let col = m
        .particles
        .properties
        .iter()
        .position(|c| c.name == "temperature")
        .expect("temperature");
    let k = 2.0 * std::f64::consts::PI / 1e-3;
    let alpha = 0.6 / (1000.0 * 4186.0);
    let mut s = Simulation::new(&m).unwrap_or_else(|e| panic!("{e}"));
    let amplitude = |s: &Simulation| {
        let n = s.state.len() as f64;
        let a: f64 = (0..s.state.len())
            .map(|i| (s.state.props[col][i] - 300.0) * (k * s.state.pos[i][0]).cos())
            .sum();
        2.0 * a / n
    };
    let heat = |s: &Simulation| -> f64 { s.state.props[col].iter().sum() };
    let (a0, q0) = (amplitude(&s), heat(&s));
    while s.step_index() < m.scene.steps {
        s.step().unwrap();
    }
    let t = s.time();
    let rate = (a0 / amplitude(&s)).ln() / t;
    let want = alpha * k * k;
    let err = rate / want - 1.0;
    eprintln!(
        "SPH conduction: amplitude decay {rate:.4}/s against α k² = {want:.4}/s ({:+.2} %); heat drift {:.1e}",
        100.0 * err,
        (heat(&s) - q0) / q0
    );
    assert!((a0 - 10.0).abs() < 1e-9, "initial amplitude {a0}");
    // −4.0 % measured, and −3.8 % at dx / 2: a bias of the discrete
    // Laplacian at h = 1.3 dx (the η² regularisation is 1.1 points of it),
    // not a resolution error.
    assert!(err.abs() < 0.05, "decay {rate}/s, not α k² = {want}/s");
    // Equal masses and heat capacities: heat is the sum of temperatures.
    assert!(((heat(&s) - q0) / q0).abs() < 1e-12);
}
