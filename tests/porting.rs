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
