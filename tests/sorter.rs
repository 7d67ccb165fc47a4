#![allow(clippy::needless_range_loop)]
//! The sorter device runs: a cell placed at the inlet crosses the ciliated
//! section, bends the cilia, leaves a tether-force signal at each of the 11
//! roots, and stays a simple closed ring (SORTER.md: a soft ring can buckle).

use dmp::engine::Simulation;
use dmp::model::{self, Model, Realization};

fn sorter(k_cell: &str, d_cell: &str) -> Model {
    let Ok(mut src) = model::load(std::path::Path::new("scenes/sorter_case1.dmp")) else {
        panic!("the sorter loads")
    };
    src.set_overrides(&[
        ("k_cell".into(), k_cell.into()),
        ("d_cell".into(), d_cell.into()),
    ])
    .unwrap();
    src.build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

fn cross(o: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Whether two segments properly intersect.
fn intersect(p: [f64; 3], q: [f64; 3], r: [f64; 3], s: [f64; 3]) -> bool {
    let d1 = cross(r, s, p);
    let d2 = cross(r, s, q);
    let d3 = cross(p, q, r);
    let d4 = cross(p, q, s);
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

fn ring_is_simple(ring: &[[f64; 3]]) -> bool {
    let n = ring.len();
    for a in 0..n {
        for b in a + 2..n {
            if a == 0 && b == n - 1 {
                continue;
            }
            if intersect(ring[a], ring[(a + 1) % n], ring[b], ring[(b + 1) % n]) {
                return false;
            }
        }
    }
    true
}

/// The membrane particles of the cell.
fn cell_particles(m: &Model) -> Vec<usize> {
    let g = m
        .groups
        .iter()
        .find(|g| g.path == "cell")
        .expect("the sorter places a cell");
    g.members.iter().map(|&i| i as usize).collect()
}

fn pass(k_cell: &str, d_cell: &str) {
    let m = sorter(k_cell, d_cell);
    let cell = cell_particles(&m);
    let mut sim = Simulation::new(&m).unwrap();
    let x0 = cell.iter().map(|&i| sim.state.pos[i][0]).sum::<f64>() / cell.len() as f64;
    while sim.step_index() < m.scene.steps {
        sim.step().unwrap_or_else(|e| panic!("k = {k_cell}: {e}"));
        if sim.step_index().is_multiple_of(500) {
            let ring: Vec<[f64; 3]> = cell.iter().map(|&i| sim.state.pos[i]).collect();
            assert!(
                ring_is_simple(&ring),
                "k = {k_cell}, d = {d_cell}: the membrane crosses itself at t = {:.3} s",
                sim.time()
            );
        }
    }
    let x1 = cell.iter().map(|&i| sim.state.pos[i][0]).sum::<f64>() / cell.len() as f64;
    assert!(
        x0 < 0.0 && x1 > 150e-6,
        "k = {k_cell}: the cell went from x = {x0:e} to {x1:e} m"
    );
    let f = sim.signals().find(|s| s.name == "fingerprint").unwrap();
    assert_eq!((f.channels.len(), f.frames()), (11, 15));
    for c in 0..11 {
        let peak = (0..15).map(|t| f.values[t * 11 + c]).fold(0.0, f64::max);
        assert!(
            peak > 1e-11,
            "k = {k_cell}: root {c} felt at most {peak:e} N"
        );
    }
    let total: f64 = f.values.iter().sum();
    eprintln!("k = {k_cell}, d = {d_cell}: cell from x = {:.1} to {:.1} um; fingerprint total {total:.3e} N", x0 * 1e6, x1 * 1e6);
}

#[test]
fn a_soft_cell_crosses_and_stays_a_ring() {
    // The softest cell of Table 1 (case 1, 1.8 fJ) at the largest diameter.
    pass("1.8 fJ", "33 um");
}

#[test]
fn a_rigid_cell_crosses_and_stays_a_ring() {
    pass("22 fJ", "27 um");
}

/// A network that answers `output` whatever the fingerprint: zero weights,
/// and an output bias whose logistic is `output`.
fn constant_network(m: &Model, output: f64) -> dmp::neural::Trained {
    use dmp::model::Activation;
    let mut mlp = dmp::neural::Mlp::new(
        &[165, 3, 1],
        &[Activation::Logistic, Activation::Logistic],
        1,
    );
    mlp.weights.iter_mut().flatten().for_each(|w| *w = 0.0);
    mlp.biases[1][0] = (output / (1.0 - output)).ln();
    dmp::neural::Trained {
        name: "classifier".into(),
        scene_hash: m.scene.hash.clone(),
        mlp,
        inputs: dmp::neural::MinMax::identity(165),
        targets: dmp::neural::MinMax::identity(1),
        loss_history: vec![],
        restart_losses: vec![],
        kept_start: 0,
        provenance: None,
        policy: None,
    }
}

#[test]
fn the_network_opens_the_gate_it_chooses_and_the_cell_enters_that_chamber() {
    // The output neuron drives the hinge springs inside the time loop:
    // k* < 0.5 opens the upper (soft) gate, otherwise the lower (rigid) one.
    // The cells are the hardest to route: the largest and softest, and the
    // largest and most rigid (a 25 um chamber jammed rigid rings wider than
    // 30 um at its mouth). d = 32.9 um, not 33: a 22 fJ ring of d >= 32.96 um
    // wedges between the first two cilia, upstream of the gates.
    for (k, d, output, upper) in [
        ("1.8 fJ", "33 um", 0.1, true),
        ("22 fJ", "32.9 um", 0.9, false),
    ] {
        let m = sorter(k, d);
        let cell = cell_particles(&m);
        let mut sim = Simulation::new(&m).unwrap();
        sim.attach(&m, constant_network(&m, output)).unwrap();
        sim.run(|_| {}).unwrap();
        let fired = sim.networks[0].fired_at.expect("the network fired");
        // After the fingerprint's last frame (48 ms + 14 × 18 ms).
        assert_eq!(fired as f64 * m.scene.timestep, 0.3);
        let c = cell.iter().fold([0.0; 2], |a, &i| {
            [a[0] + sim.state.pos[i][0], a[1] + sim.state.pos[i][1]]
        });
        let (x, y) = (c[0] / cell.len() as f64, c[1] / cell.len() as f64);
        // Past the separator's tip (apex_x = 223 um), in the chamber.
        assert!(
            x > 223e-6,
            "k = {k}, d = {d}: the cell stopped at x = {x:e}"
        );
        assert_eq!(
            y > 25e-6,
            upper,
            "k = {k}, d = {d}: the cell is at y = {y:e}, in the wrong chamber"
        );
    }
}

/// The fingerprint after the sensor's last frame, for a cell at height `y`.
fn fingerprint(y: &str) -> Vec<f64> {
    let Ok(mut src) = model::load(std::path::Path::new("scenes/sorter_case1.dmp")) else {
        panic!("the sorter loads")
    };
    src.set_overrides(&[("y_cell".into(), y.into())]).unwrap();
    let m = src.build(&Realization::default()).unwrap();
    let mut sim = Simulation::new(&m).unwrap();
    loop {
        sim.step().unwrap();
        if let Some(f) = sim
            .signals()
            .find(|s| s.name == "fingerprint")
            .filter(|f| f.frames() == 15)
        {
            return f.values.clone();
        }
    }
}

#[test]
fn the_fingerprint_is_not_chaotic_in_the_initial_conditions() {
    // SORTER.md: a fingerprint that is chaotic in the initial conditions
    // cannot be learned. Move the cell by 1 pm and compare.
    let a = fingerprint("25 um");
    let b = fingerprint("25.000001 um");
    let diff: f64 = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).sum();
    let size: f64 = a.iter().map(|x| x.abs()).sum();
    eprintln!(
        "1 pm shift of the cell: the fingerprint changes by {:.2} % (L1)",
        100.0 * diff / size
    );
    assert!(
        diff / size < 0.05,
        "the fingerprint changes by {:.1} %",
        100.0 * diff / size
    );
}
