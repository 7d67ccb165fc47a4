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
    assert!(close(f[0], -3e-8, 1e-12) && close(f[1], -4e-8, 1e-12), "{f:?}");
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
