//! The time loop does not allocate: a counting allocator watches the steps
//! of a run whose sensors use every reduction and both samplings.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use dmp::engine::Simulation;
use dmp::model::{self, Realization};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the test's own thread is counted: the harness allocates on its
    // threads meanwhile.
    static WATCHED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count() {
    if WATCHED.try_with(|w| w.get()).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made on this thread while `f` runs.
fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    WATCHED.with(|w| w.set(true));
    f();
    WATCHED.with(|w| w.set(false));
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

#[test]
fn stepping_with_sensors_of_every_kind_does_not_allocate() {
    let mut text = String::from(
        r#"
scene s { dimension 2; timestep 1 us; steps 400 }
type bead { mass 1e-11 kg }
line beads { from (0 um, 0 um); to (10 um, 0 um); count 6; type bead; velocity (1 mm/s, 0.5 mm/s) }
fix tether anchor { on beads; k 0.01 N/m }
fix drag { on beads; gamma 2e-9 kg/s }
"#,
    );
    let mut k = 0;
    for reduce in ["none", "sum", "mean", "max", "min"] {
        for sample in ["instant", "mean"] {
            for (start, every) in [("0 us", "10 us"), ("25 us", "10 us")] {
                text.push_str(&format!(
                    "sensor s{k} {{ record tether_force; of beads; component all; reduce {reduce}; sample {sample}; start {start}; every {every} }}\n"
                ));
                k += 1;
            }
        }
    }
    // And every registered quantity, both ways of sampling.
    for name in dmp::potentials::quantities::Quantity::names() {
        for sample in ["instant", "mean"] {
            text.push_str(&format!(
                "sensor s{k} {{ record {name}; of beads; reduce sum; sample {sample}; every 10 us }}\n"
            ));
            k += 1;
        }
    }
    let src = model::load_str("alloc.dmp", &text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    let mut sim = Simulation::new(&m).unwrap();
    // The first steps may size what is sized lazily.
    for _ in 0..5 {
        sim.step().unwrap();
    }
    let during = allocations_during(|| {
        while sim.step_index() < m.scene.steps {
            sim.step().unwrap();
        }
    });
    assert_eq!(
        during,
        0,
        "{during} allocations in {} steps",
        m.scene.steps - 5
    );
    let frames: Vec<usize> = sim.signals().map(|s| s.frames()).collect();
    assert!(frames.iter().all(|&f| f >= 38), "{frames:?}");
}

#[test]
fn stepping_the_sorter_does_not_allocate() {
    let Ok(src) = model::load(std::path::Path::new("scenes/sorter_case1.dmp")) else {
        panic!("the sorter loads")
    };
    let m = src.build(&Realization::default()).unwrap();
    let mut sim = Simulation::new(&m).unwrap();
    // Past the first neighbour-list rebuilds, which size the lists.
    for _ in 0..500 {
        sim.step().unwrap();
    }
    // The whole passage to the closed gates (no network: nothing switches).
    let during = allocations_during(|| {
        while sim.step_index() < m.scene.steps {
            sim.step().unwrap();
        }
    });
    assert_eq!(
        during, 0,
        "{during} allocations in the sorter's steps 500 to the end"
    );
}

#[test]
fn stepping_a_chain_with_angles_and_dihedrals_does_not_allocate() {
    let text = r#"
scene s { dimension 3; timestep 0.1 us; steps 400 }
type bead { mass 1e-11 kg }
component turn(t = 0) {
  particle p { at (1 um * cos(t), 1 um * sin(t), 0.5 um * t); type bead; velocity (1 mm/s * cos(3 * t), 0 mm/s, 0 mm/s) }
}
for i in 0 .. 8 { place turn(t = 0.9 * i) as chain[i] }
bond fene backbone along chain { K 2e-2 N/m; R0 2 um }
angle cosine bend along chain { k 1e-16 J }
dihedral harmonic twist along chain { k 1e-16 J }
dihedral cosine stagger along chain { k 5e-17 J; n 3 }
sensor ends { record position; of chain[0], chain[7]; every 1 us }
"#;
    let src = model::load_str("alloc.dmp", text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    assert_eq!(m.dihedrals.len(), 10);
    let mut sim = Simulation::new(&m).unwrap();
    for _ in 0..5 {
        sim.step().unwrap();
    }
    let during = allocations_during(|| {
        while sim.step_index() < m.scene.steps {
            sim.step().unwrap();
        }
    });
    assert_eq!(during, 0, "{during} allocations");
}

#[test]
fn stepping_with_every_collective_sensor_does_not_allocate() {
    // Energies, temperature (with rigid bonds), pressure and distances,
    // sampled both ways, with pairs, bonds, angles, dihedrals and a tether
    // whose energies and virial are evaluated at the sampled steps.
    let mut text = String::from(
        r#"
scene s { dimension 3; x -20 um .. 20 um, periodic; y -20 um .. 20 um, periodic; z -20 um .. 20 um, reflect; timestep 0.1 us; steps 400 }
type bead { mass 1e-11 kg }
component turn(t = 0) {
  particle p { at (1 um * cos(t), 1 um * sin(t), 0.5 um * t); type bead; velocity (1 mm/s * cos(3 * t), 0 mm/s, 0 mm/s) }
}
for i in 0 .. 8 { place turn(t = 0.9 * i) as chain[i] }
line pair2 { from (10 um, 10 um, 0 um); to (11 um, 10 um, 0 um); count 2; type bead }
bond harmonic backbone along chain { k 2e-2 N/m }
bond rigid rod along pair2
angle cosine bend along chain { k 1e-16 J }
dihedral harmonic twist along chain { k 1e-16 J }
pair soft repel between all { A 1e-17 J; rc 1.5 um; exclude bonded }
fix tether hold on chain[0] { k 0.01 N/m }
fix langevin bath { on pair2; temperature 300 K; gamma 1e-9 kg/s }
"#,
    );
    let mut k = 0;
    for sample in ["instant", "mean"] {
        for every in ["1 us", "0.3 us"] {
            for body in [
                "record potential_energy",
                "record potential_energy; interactions backbone, twist, hold; reduce sum",
                "record kinetic_temperature; of all",
                "record kinetic_temperature; of pair2[0]",
                "record distance; from chain[0]; to chain[-1]; component all",
                "record distance; from chain; to pair2",
            ] {
                text.push_str(&format!(
                    "sensor c{k} {{ {body}; sample {sample}; every {every} }}\n"
                ));
                k += 1;
            }
        }
    }
    // A pressure is refused beside a rigid bond: total energy and pressure
    // in a second scene, the rod made a spring.
    let src = model::load_str("alloc.dmp", &text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    let no_rigid = text.replace(
        "bond rigid rod along pair2",
        "bond harmonic rod along pair2 { k 1e-3 N/m }",
    ) + "sensor e1 { record total_energy; every 1 us }\n\
           sensor e2 { record total_energy; every 0.3 us; sample mean }\n\
           sensor p1 { record pressure; every 1 us }\n\
           sensor p2 { record pressure; every 0.3 us; sample mean }\n";
    let src2 = model::load_str("alloc.dmp", &no_rigid).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m2 = src2
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src2.sources.render(&d, false)));
    for m in [&m, &m2] {
        let mut sim = Simulation::new(m).unwrap();
        for _ in 0..5 {
            sim.step().unwrap();
        }
        let during = allocations_during(|| {
            while sim.step_index() < m.scene.steps {
                sim.step().unwrap();
            }
        });
        assert_eq!(during, 0, "{during} allocations");
        assert!(sim.signals().all(|s| s.frames() >= 40));
    }
}

#[test]
fn writing_trajectory_frames_does_not_allocate() {
    use dmp::io::{dump::Dump, frame::Frame, images::Images, vtu::Vtu, xyz::Xyz};
    // A periodic box (image flags), a property column, 3-D.
    let text = r#"
scene s { dimension 3; x 0 um .. 20 um, periodic; y 0 um .. 20 um, periodic; z 0 um .. 20 um, reflect; timestep 1 us; steps 50 }
type bead { mass 1e-11 kg; temperature = 300 K }
rect gas { from (1 um, 1 um, 1 um); to (19 um, 19 um, 19 um); spacing 3 um; type bead; velocity (1 m/s, -0.5 m/s, 0 m/s) }
"#;
    let src = model::load_str("alloc.dmp", text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    let mut sim = Simulation::new(&m).unwrap();
    let xyz = Xyz::new(&m);
    let mut dump = Dump::new(&m);
    let vtu = Vtu::new(&m);
    let mut images = Images::new(&m.scene, &sim.state.pos);
    let mut sink = std::io::sink();
    let mut buf = Vec::new();
    // The first frame sizes the buffers.
    let mut frame = Frame::of(&sim.state, &images, 0, 0.0);
    vtu.frame(&mut buf, &frame);
    dump.write_frame(&mut sink, &frame).unwrap();
    let during = allocations_during(|| {
        while sim.step_index() < m.scene.steps {
            sim.step().unwrap();
            images.update(&sim.state.pos);
            // What the time loop does: copy the frame for the writer thread.
            frame.copy(&sim.state, &images, sim.step_index(), sim.time());
            xyz.write_frame(&mut sink, &frame).unwrap();
            dump.write_frame(&mut sink, &frame).unwrap();
            vtu.frame(&mut buf, &frame);
        }
    });
    assert_eq!(during, 0, "{during} allocations writing 50 frames");
    assert!(
        images.flags().iter().any(|f| f[0] != 0),
        "the gas crossed x"
    );
}

#[test]
fn stepping_with_drives_of_every_family_does_not_allocate() {
    let text = r#"
scene s { dimension 2; timestep 1 us; steps 400 }
type bead { mass 1e-11 kg }
line beads { from (0 um, 0 um); to (10 um, 0 um); count 6; type bead }
bond harmonic spring along beads { k 0.01 N/m }
angle harmonic bend along beads { k 1e-16 J }
pair soft push between all, all { A 1e-20 J; rc 2.5 um; exclude bonded }
fix stokes flow on beads { mu 1 mPa*s; diameter 1 um }
fix force squeeze on beads[2] { force (0 N, 0 N) }
drive squeeze.force = (1 pN * sin(t / 10 us), -2 pN * max(0, cos(t / 20 us)))
drive spring.length = 2 um * (1 + 0.1 * sin(t / 50 us))
drive bend.k = 1e-16 J * (1.5 + tanh(t / 100 us - 2))
drive push.A = 1e-20 J * exp(-t / 1 ms)
drive flow.flow = (1 mm/s * sin(t / 30 us), 0 mm/s)
"#;
    let src = model::load_str("alloc.dmp", text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    assert_eq!(m.drives.len(), 5);
    let mut sim = Simulation::new(&m).unwrap();
    for _ in 0..5 {
        sim.step().unwrap();
    }
    let during = allocations_during(|| {
        while sim.step_index() < m.scene.steps {
            sim.step().unwrap();
        }
    });
    assert_eq!(during, 0, "{during} allocations");
}

#[test]
fn stepping_with_a_controller_firing_every_interval_does_not_allocate() {
    use dmp::model::Activation;
    use dmp::neural::{MinMax, Mlp, Trained};
    let text = r#"
scene s { dimension 2; timestep 0.1 us; steps 2000 }
param F0 = 1e-8 N
type bead { mass 1e-11 kg }
particle p { at (0.5 um, 0 um); type bead }
particle q { at (3 um, 0 um); type bead }
bond harmonic spring along p, q { k 0.01 N/m }
fix force push on p { force (0 N, 0 N) }
sensor where { record position; of p, q; every 1 us; frames 200 }
network ctl {
  every 2 us
  layer input { from where; window 3 }
  layer hidden { size 4; activation tanh }
  layer out { size 2; activation logistic }
}
drive push.force = (-F0 * (2 * ctl.out[0] - 1), F0 * (ctl.out[1] - 0.5))
switch spring off when ctl.out[1] > 0.9
switch spring on when ctl.out[1] <= 0.9
"#;
    let src = model::load_str("alloc.dmp", text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    let trained = Trained {
        name: "ctl".into(),
        scene_hash: String::new(),
        mlp: Mlp::new(&[6, 4, 2], &[Activation::Tanh, Activation::Logistic], 3),
        inputs: MinMax {
            min: vec![-1e-5; 6],
            max: vec![1e-5; 6],
        },
        targets: MinMax::identity(2),
        loss_history: vec![],
        restart_losses: vec![],
        kept_start: 0,
        provenance: None,
        policy: None,
    };
    let mut sim = Simulation::new(&m).unwrap();
    sim.attach(&m, trained).unwrap();
    for _ in 0..30 {
        sim.step().unwrap();
    }
    let during = allocations_during(|| {
        while sim.step_index() < m.scene.steps {
            sim.step().unwrap();
        }
    });
    assert!(
        sim.networks[0].fires >= 99,
        "{} fires",
        sim.networks[0].fires
    );
    assert_eq!(during, 0, "{during} allocations");
}

#[test]
fn a_policy_acting_and_recording_its_episode_does_not_allocate() {
    use dmp::engine::network::Acting;
    use dmp::model::{Activation, LiveExpr, LiveOp};
    use dmp::neural::policy::ActionDistribution;
    use dmp::neural::{MinMax, Mlp, Trained};
    let text = r#"
scene s { dimension 2; timestep 0.1 us; steps 2000 }
param F0 = 1e-8 N
type bead { mass 1e-11 kg }
particle p { at (0.5 um, 0 um); type bead }
fix force push on p { force (0 N, 0 N) }
sensor where { record position; of p; component x; every 1 us; frames 200 }
network ctl {
  every 2 us
  layer input { from where; window 2 }
  layer out { size 1; activation logistic }
}
drive push.force = (-F0 * ctl.out, 0 N)
"#;
    let src = model::load_str("alloc.dmp", text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    let trained = Trained {
        name: "ctl".into(),
        scene_hash: String::new(),
        mlp: Mlp::new(&[2, 1], &[Activation::Logistic], 3),
        inputs: MinMax::identity(2),
        targets: MinMax::identity(1),
        loss_history: vec![],
        restart_losses: vec![],
        kept_start: 0,
        provenance: None,
        policy: None,
    };
    let reward = LiveExpr {
        ops: vec![
            LiveOp::Sensor {
                sensor: 0,
                channel: 0,
            },
            LiveOp::Neg,
        ],
        depth: 1,
    };
    let acting = Acting::new(ActionDistribution::Bernoulli, 9, true, Some(reward));
    let mut sim = Simulation::new(&m).unwrap();
    sim.attach_policy(&m, trained, vec![(0, acting)]).unwrap();
    for _ in 0..30 {
        sim.step().unwrap();
    }
    let during = allocations_during(|| {
        while sim.step_index() < m.scene.steps {
            sim.step().unwrap();
        }
        sim.finish_episodes();
    });
    let e = &sim.networks[0].acting.as_ref().unwrap().episode;
    assert_eq!(e.len(), 99);
    assert_eq!(e.rewards.len(), 99);
    assert_eq!(during, 0, "{during} allocations");
}

#[test]
fn a_recurrent_policy_rewarded_by_a_change_does_not_allocate() {
    use dmp::engine::network::Acting;
    use dmp::model::{Activation, LiveExpr, LiveOp};
    use dmp::neural::policy::ActionDistribution;
    use dmp::neural::{MinMax, Mlp, Trained};
    let text = r#"
scene s { dimension 2; timestep 0.1 us; steps 2000 }
param F0 = 1e-8 N
type bead { mass 1e-11 kg }
particle p { at (0.5 um, 0 um); type bead }
fix force push on p { force (0 N, 0 N) }
sensor where { record position; of p; component x; every 1 us }
network ctl {
  every 2 us
  layer input { from where; window 2 }
  layer memory { size 3; activation tanh; recurrent }
  layer out { size 1; activation logistic }
}
drive push.force = (-F0 * ctl.out, 0 N) smooth 1 us
"#;
    let src = model::load_str("alloc.dmp", text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    assert!(m.networks[0].layers[1].recurrent);
    let trained = Trained {
        name: "ctl".into(),
        scene_hash: String::new(),
        mlp: Mlp::new(&[2, 3, 1], &[Activation::Tanh, Activation::Logistic], 3)
            .with_recurrent(&[true, false], 5),
        inputs: MinMax::identity(2),
        targets: MinMax::identity(1),
        loss_history: vec![],
        restart_losses: vec![],
        kept_start: 0,
        provenance: None,
        policy: None,
    };
    // −change(where): the bead's approach to x = 0 since the last action.
    let reward = LiveExpr {
        ops: vec![
            LiveOp::Sensor {
                sensor: 0,
                channel: 0,
            },
            LiveOp::Change { slot: 0 },
            LiveOp::Neg,
        ],
        depth: 1,
    };
    let acting = Acting::new(ActionDistribution::Bernoulli, 9, true, Some(reward));
    let mut sim = Simulation::new(&m).unwrap();
    sim.attach_policy(&m, trained, vec![(0, acting)]).unwrap();
    for _ in 0..30 {
        sim.step().unwrap();
    }
    let during = allocations_during(|| {
        while sim.step_index() < m.scene.steps {
            sim.step().unwrap();
        }
        sim.finish_episodes();
    });
    let e = &sim.networks[0].acting.as_ref().unwrap().episode;
    assert_eq!(e.len(), 99);
    assert_eq!(e.rewards.len(), 99);
    assert!(
        e.rewards.iter().all(|r| r.is_finite()),
        "every change has a start"
    );
    // The rewards add up to the whole approach since the first action.
    let total: f64 = e.rewards.iter().sum();
    let x = |s: &Simulation| s.signals().next().unwrap().values.clone();
    let xs = x(&sim);
    let first = 2; // the frame of the first fire, at 2 us
    let approach = xs[first] - xs[xs.len() - 1];
    assert!(
        (total - approach).abs() <= 1e-12 * approach.abs().max(1e-12),
        "{total} vs {approach}"
    );
    assert_eq!(during, 0, "{during} allocations");
}

#[test]
fn a_swarm_of_agents_each_with_its_copy_of_the_policy_does_not_allocate() {
    // scenes/chemotaxis.dmp with its shipped policy: 16 copies firing
    // every 0.2 s on field sensors, each tracking its agent, and drives
    // made from sensor readings and neurons.
    let path = std::path::Path::new("scenes/chemotaxis.dmp");
    let Ok(src) = model::load(path) else {
        panic!("the swarm loads")
    };
    let m = src.build(&Realization::default()).unwrap();
    let file = m.networks[0].trained.as_ref().expect("a shipped policy");
    let trained = dmp::io::network::load(&file.path).expect("the policy loads");
    let mut sim = Simulation::new(&m).unwrap();
    sim.attach(&m, trained).unwrap();
    assert_eq!(sim.networks.len(), 16);
    for _ in 0..300 {
        sim.step().unwrap();
    }
    let during = allocations_during(|| {
        while sim.step_index() < m.scene.steps {
            sim.step().unwrap();
        }
        sim.finish_episodes();
    });
    assert_eq!(
        during, 0,
        "{during} allocations in the swarm's steps 300 to the end"
    );
}
