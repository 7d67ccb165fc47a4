#![allow(clippy::needless_range_loop)]
//! The physics of porting a LAMMPS setup, against analytic results: a
//! tether to a given point, type-pair exclusions in a pair kernel, the
//! reaction force on frozen particles that sensors read, and thermal
//! (Maxwell–Boltzmann) initial velocities.
//! Run in release (`cargo test --release --test porting`).

use dmp::engine::Simulation;
use dmp::model::{self, Model, Realization};

fn model_of(text: &str, seed: Option<u64>, run: u64) -> Model {
    let src = match model::load_str("test.dmp", text) {
        Ok(s) => s,
        Err(e) => panic!("{}", e.0.sources.render(&e.1, false)),
    };
    src.build(&Realization {
        seed,
        run_index: Some(run),
        population: None,
    })
    .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

fn model(text: &str) -> Model {
    model_of(text, None, 0)
}

fn sim(m: &Model) -> Simulation {
    Simulation::new(m).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

// ─── fix tether { anchor … } ────────────────────────────────────────────

#[test]
fn an_anchored_tether_pulls_to_its_point_with_minus_k_times_the_offset() {
    // k = 0.01 N/m; bead at (3, 4) um, anchor (0, 0) um: F = −k (3, 4) um
    // = (−30, −40) nN, E = ½ k 25 um² = 1.25e-13 J. A second tether, in a
    // component placed at (10 um, 0 um) and turned 90°, has its anchor
    // (1 um, 0 um) placed with it, at (10 um, 1 um): its bead, at its
    // start (10 um, 0 um), is pulled +y by k · 1 um.
    let m = model(
        "scene s { dimension 2; timestep 1 us; steps 1 }\n\
         type bead { mass 1e-11 kg }\n\
         particle p { at (3 um, 4 um); type bead }\n\
         fix tether spring on p { k 0.01 N/m; anchor (0 um, 0 um) }\n\
         component post() {\n\
           particle q { at (0 um, 0 um); type bead }\n\
           fix tether hold on q { k 0.01 N/m; anchor (1 um, 0 um) }\n\
         }\n\
         place post() as c rotate 90 deg at (10 um, 0 um)\n\
         sensor f { record tether_force; of p, c.q; component all; every 1 us }",
    );
    let mut s = sim(&m);
    let f = s.state.force[0];
    assert!(
        close(f[0], -3e-8, 1e-12) && close(f[1], -4e-8, 1e-12),
        "{f:?}"
    );
    let g = s.state.force[1];
    assert!(g[0].abs() < 1e-20 && close(g[1], 1e-8, 1e-9), "{g:?}");
    let e = s.energies().tether;
    assert!(close(e, 1.25e-13 + 0.5e-14, 1e-12), "{e:e}");
    // The sensor reads the same force.
    let sig: Vec<_> = s.signals().collect();
    assert!(close(sig[0].values[0], -3e-8, 1e-12) && close(sig[0].values[1], -4e-8, 1e-12));
}

#[test]
fn an_anchored_tether_oscillates_about_its_anchor() {
    // Released at rest 2 um from the anchor along x: x(t) − a = 2 um cos ωt,
    // ω = sqrt(k/m); after a quarter period the bead is at the anchor and
    // after half a period on the far side.
    let period = 2.0 * std::f64::consts::PI * (1e-11f64 / 0.01).sqrt();
    let dt = period / 4000.0;
    let m = model(&format!(
        "scene s {{ dimension 2; timestep {dt} s; steps 2000 }}\n\
         type bead {{ mass 1e-11 kg }}\n\
         particle p {{ at (7 um, 1 um); type bead }}\n\
         fix tether t on p {{ k 0.01 N/m; anchor (5 um, 1 um) }}"
    ));
    let mut s = sim(&m);
    s.run(|_| {}).unwrap();
    let x = s.state.pos[0];
    assert!((x[0] - 3e-6).abs() < 1e-11, "{x:?}");
    assert!((x[1] - 1e-6).abs() < 1e-18);
}

// ─── exclude types ──────────────────────────────────────────────────────

/// The soft repulsion's force at distance r: −dE/dr = A π/rc sin(π r/rc).
fn soft_force(a: f64, rc: f64, r: f64) -> f64 {
    a * std::f64::consts::PI / rc * (std::f64::consts::PI * r / rc).sin()
}

fn three(exclude: &str, extra: &str) -> String {
    // p (type a) at the origin, q (type b) 1 um along x, r (type a) 1.5 um
    // along y: every pair is within rc = 2 um.
    format!(
        "scene s {{ dimension 2; timestep 1 us; steps 1 }}\n\
         type a {{ mass 1e-11 kg }}\n\
         type b {{ mass 1e-11 kg }}\n\
         particle p {{ at (0 um, 0 um); type a }}\n\
         particle q {{ at (1 um, 0 um); type b }}\n\
         particle r {{ at (0 um, 1.5 um); type a }}\n\
         pair soft repel between all {{ A 1e-15 J; rc 2 um; {exclude} }}\n\
         {extra}"
    )
}

#[test]
fn a_kernel_skips_the_pairs_of_the_types_it_excludes() {
    let (a, rc) = (1e-15, 2e-6);
    // (b, a) written either way round: q meets only particles of type a,
    // so it feels nothing; p and r push each other apart along y.
    let m = model(&three("exclude types (b, a)", ""));
    let s = sim(&m);
    let f = &s.state.force;
    assert_eq!(f[1], [0.0; 3], "q is excluded from both its partners");
    let want = soft_force(a, rc, 1.5e-6);
    assert!(f[0][0] == 0.0 && close(f[0][1], -want, 1e-12), "{:?}", f[0]);
    assert!(f[2][0] == 0.0 && close(f[2][1], want, 1e-12), "{:?}", f[2]);
    // Excluding the pair (a, a) instead leaves q's two contacts.
    let m = model(&three("exclude types (a, a)", ""));
    let s = sim(&m);
    let g = s.state.force[1];
    let d = (1.0f64 + 2.25).sqrt() * 1e-6;
    let want_x = soft_force(a, rc, 1e-6) + soft_force(a, rc, d) * 1e-6 / d;
    let want_y = -soft_force(a, rc, d) * 1.5e-6 / d;
    assert!(
        close(g[0], want_x, 1e-12) && close(g[1], want_y, 1e-12),
        "{g:?}"
    );
    // And the energy counts the pairs that act only.
    let mut s = sim(&model(&three("exclude types (a, b)", "")));
    let e = s.energies().pair;
    let want_e = a * (1.0 + (std::f64::consts::PI * 1.5e-6 / rc).cos());
    assert!(close(e, want_e, 1e-12), "{e:e} against {want_e:e}");
}

#[test]
fn type_exclusions_combine_with_bonded_ones() {
    // With p and r also bonded (at rest) and `exclude bonded`, no pair
    // acts at all: every force is zero.
    let m = model(&three(
        "exclude bonded, types (a, b)",
        "bond harmonic spring along p, r { k 0.01 N/m }",
    ));
    let s = sim(&m);
    for (i, f) in s.state.force.iter().enumerate() {
        assert_eq!(*f, [0.0; 3], "particle {i}");
    }
    // Without the bonded exclusion, p and r repel again.
    let m = model(&three(
        "exclude types (a, b)",
        "bond harmonic spring along p, r { k 0.01 N/m }",
    ));
    let s = sim(&m);
    assert!(close(
        s.state.force[2][1],
        soft_force(1e-15, 2e-6, 1.5e-6),
        1e-12
    ));
}

#[test]
fn a_particle_method_skips_the_excluded_types_too() {
    // A DEM grain (radius 1 um) overlapping a frozen wall particle by
    // 0.5 um, and another grain by 0.5 um: excluding (wall, grain) leaves
    // the grain–grain contact alone, F = kn δ = 1000 N/m · 0.5 um.
    let text = |exclude: &str| {
        format!(
            "scene s {{ dimension 2; timestep 1 us; steps 1 }}\n\
             type grain {{ mass 1e-11 kg; radius 1 um }}\n\
             type wall {{ mass 1e-11 kg; radius 1 um; frozen }}\n\
             particle w {{ at (0 um, -1.5 um); type wall }}\n\
             particle g {{ at (0 um, 0 um); type grain }}\n\
             particle h {{ at (1.5 um, 0 um); type grain }}\n\
             pair dem contact between all {{ kn 1000 N/m; restitution 0.5 {exclude} }}"
        )
    };
    let s = sim(&model(&text("")));
    let f = s.state.force[1];
    assert!(
        close(f[0], -5e-4, 1e-12) && close(f[1], 5e-4, 1e-12),
        "{f:?}"
    );
    let s = sim(&model(&text("; exclude types (grain, wall)")));
    let f = s.state.force[1];
    assert!(close(f[0], -5e-4, 1e-12) && f[1] == 0.0, "{f:?}");
}

#[test]
fn a_particle_that_changes_type_follows_its_new_types_exclusions() {
    // q starts as type c, which meets p; it turns into b (excluded with a)
    // at the first step, and from then on feels nothing.
    let m = model(
        "scene s { dimension 2; timestep 1 us; steps 3 }\n\
         type a { mass 1e-11 kg; heat = 1 }\n\
         type b { mass 1e-11 kg; heat = 1 }\n\
         type c { mass 1e-11 kg; heat = 1 }\n\
         particle p { at (0 um, 0 um); type a }\n\
         particle q { at (1 um, 0 um); type c }\n\
         pair soft repel between all { A 1e-15 J; rc 2 um; exclude types (a, b) }\n\
         transition turn from c to b when heat > 0",
    );
    let mut s = sim(&m);
    assert!(s.state.force[1][0] > 0.0, "c meets a");
    s.step().unwrap();
    assert_eq!(s.state.kind[1], 1);
    assert_eq!(s.state.force[1], [0.0; 3], "b does not");
    assert_eq!(s.state.force[0], [0.0; 3]);
}

#[test]
fn with_types_excluded_the_forces_are_minus_the_gradient_of_the_pair_energy() {
    // (a, a) excluded: p–r does not act, p–q and q–r do. The force on p
    // and on q against the central difference of the pair energy in the
    // particle's position (h = 1 nm).
    let text = three("exclude types (a, a)", "");
    let energy_at = |who: &str, at: [f64; 2]| {
        let from = if who == "p" {
            "at (0 um, 0 um)"
        } else {
            "at (1 um, 0 um)"
        };
        let moved = text.replace(from, &format!("at ({:.12} um, {:.12} um)", at[0], at[1]));
        assert_ne!(moved, text);
        sim(&model(&moved)).energies().pair
    };
    let f = sim(&model(&text)).state.force;
    let h = 1e-3;
    for (who, i, x0) in [("p", 0, [0.0, 0.0]), ("q", 1, [1.0, 0.0])] {
        for c in 0..2 {
            let (mut up, mut down) = (x0, x0);
            up[c] += h;
            down[c] -= h;
            let g = (energy_at(who, up) - energy_at(who, down)) / (2.0 * h * 1e-6);
            let scale = f[i][0].abs().max(f[i][1].abs());
            assert!(
                (f[i][c] + g).abs() < 1e-6 * scale,
                "{who} {c}: force {:e}, −dE/dx {:e}",
                f[i][c],
                -g
            );
        }
    }
    // p's force is q's push alone, along −x: r does not act on it.
    assert!(f[0][1] == 0.0 && f[0][0] < 0.0, "{:?}", f[0]);
}

// ─── velocity thermal T ─────────────────────────────────────────────────

const K_B: f64 = 1.380_649e-23;

/// A 100 × 100 lattice of beads of 1e-15 kg at `t`, with `extra` before it.
fn gas(t: &str, extra: &str) -> String {
    format!(
        "scene s {{ dimension 2; timestep 1 us; steps 1; seed 11 }}\n\
         type bead {{ mass 1e-15 kg }}\n\
         type wall {{ mass 1e-15 kg; frozen }}\n\
         {extra}\n\
         rect gas {{ from (0 um, 0 um); to (99 um, 99 um); spacing 1 um; type bead; velocity thermal {t} }}"
    )
}

/// The velocities of the beads (type 0).
fn beads(m: &Model) -> Vec<[f64; 3]> {
    let p = &m.particles;
    (0..p.len())
        .filter(|&i| p.kind[i] == 0)
        .map(|i| p.velocity[i])
        .collect()
}

#[test]
fn thermal_velocities_are_maxwell_boltzmann_at_t_with_no_momentum() {
    let (t, mass) = (300.0, 1e-15);
    let v = beads(&model(&gas("300 K", "")));
    let n = v.len() as f64;
    assert_eq!(v.len(), 10_000);
    // The sample temperature, Σ m v² / (d N k_B) in 2-D, within 3% of T.
    let ke2: f64 = v.iter().map(|v| mass * (v[0] * v[0] + v[1] * v[1])).sum();
    let ts = ke2 / (2.0 * n * K_B);
    assert!((ts / t - 1.0).abs() < 0.03, "sample temperature {ts} K");
    // Each component normal with variance k_B T / m: its variance and its
    // fourth moment (3σ⁴ for a normal, 1.8σ⁴ for a uniform).
    let var = K_B * t / mass;
    for c in 0..2 {
        let m2 = v.iter().map(|v| v[c] * v[c]).sum::<f64>() / n;
        let m4 = v.iter().map(|v| v[c].powi(4)).sum::<f64>() / n;
        assert!(
            (m2 / var - 1.0).abs() < 0.05,
            "component {c}: variance {m2:e} against {var:e}"
        );
        assert!(
            (m4 / (m2 * m2) - 3.0).abs() < 0.25,
            "component {c}: kurtosis {}",
            m4 / (m2 * m2)
        );
    }
    // No momentum, to rounding; nothing out of the plane.
    let speed: f64 = v.iter().map(|v| v[0].abs() + v[1].abs()).sum();
    for c in 0..2 {
        let p: f64 = v.iter().map(|v| v[c]).sum();
        assert!(
            p.abs() < 1e-12 * speed,
            "momentum {c}: {p:e} against {speed:e}"
        );
    }
    assert!(v.iter().all(|v| v[2] == 0.0));
    // The engine starts from them.
    let m = model(&gas("300 K", ""));
    assert_eq!(sim(&m).state.vel, m.particles.velocity);
    // At 0 K: at rest.
    assert!(beads(&model(&gas("0 K", "")))
        .iter()
        .all(|v| *v == [0.0; 3]));
}

#[test]
fn thermal_velocities_are_a_function_of_the_seed_and_run_index_alone() {
    let text = gas("300 K", "");
    let a = beads(&model_of(&text, None, 0));
    assert_eq!(a, beads(&model_of(&text, None, 0)), "same seed, same run");
    assert_eq!(
        a,
        beads(&model_of(&text, Some(11), 0)),
        "the scene's seed is 11"
    );
    assert_ne!(a, beads(&model_of(&text, Some(12), 0)), "another seed");
    assert_ne!(a, beads(&model_of(&text, None, 1)), "another run");
    // Another generator, thermal too, placed before it changes nothing:
    // each draws from its own stream; a frozen type stays at rest.
    let more = gas(
        "300 K",
        "line hot { from (0 um, -5 um); to (9 um, -5 um); count 10; type bead; velocity thermal 1000 K }\n\
         line floor { from (0 um, -8 um); to (9 um, -8 um); count 10; type wall; velocity thermal 300 K }",
    );
    let m = model_of(&more, None, 0);
    assert_eq!(beads(&m)[10..], a[..]);
    assert!(beads(&m)[..10].iter().all(|v| v[0] != 0.0));
    let p = &m.particles;
    assert!((0..p.len())
        .filter(|&i| p.kind[i] == 1)
        .all(|i| p.velocity[i] == [0.0; 3]));
}

#[test]
fn thermal_velocities_in_3d_have_three_components_at_t() {
    let m = model(
        "scene s { dimension 3; timestep 1 us; steps 1 }\n\
         type bead { mass 2e-15 kg }\n\
         param T = 50 K\n\
         rect slab { from (0 um, 0 um, 0 um); to (59 um, 59 um, 0 um); spacing 1 um; type bead; velocity thermal 2 * T }",
    );
    let v = &m.particles.velocity;
    let n = v.len() as f64;
    assert_eq!(v.len(), 3600);
    let ke2: f64 = v
        .iter()
        .map(|v| 2e-15 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
        .sum();
    let ts = ke2 / (3.0 * n * K_B);
    assert!((ts / 100.0 - 1.0).abs() < 0.04, "sample temperature {ts} K");
    let vz2 = v.iter().map(|v| v[2] * v[2]).sum::<f64>() / n;
    assert!((vz2 / (K_B * 100.0 / 2e-15) - 1.0).abs() < 0.08, "{vz2:e}");
}
