//! The thermodynamic sensors against cases whose answer is known: an ideal
//! gas (P V = N k_B T), a harmonic dimer (E = ½ k (r − r0)² step by step;
//! velocity Verlet's energy error (ωΔt)²/4), equipartition in a Langevin
//! bath in 2-D and 3-D with and without rigid bonds (the degrees of freedom
//! they take), the virial against the derivative of the energy under a
//! dilation of the box, and a chain's end-to-end distance across a periodic
//! boundary. Each prints its measured agreement (`--nocapture`).

use dmp::engine::{Signal, Simulation};
use dmp::model::{self, Model};

const K_B: f64 = 1.380_649e-23;

fn build(text: &str) -> Model {
    let src = model::load_str("thermo.dmp", text).unwrap_or_else(|e| {
        panic!("{}", e.0.sources.render(&e.1, false));
    });
    src.nominal()
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)))
}

/// The codes of the diagnostics of a scene that must not build.
fn refused(text: &str) -> Vec<(String, String)> {
    let src = model::load_str("thermo.dmp", text).unwrap_or_else(|e| {
        panic!("{}", e.0.sources.render(&e.1, false));
    });
    match src.nominal() {
        Ok(_) => panic!("built:\n{text}"),
        Err(ds) => ds
            .iter()
            .map(|d| (d.code.as_str().to_string(), d.message.clone()))
            .collect(),
    }
}

fn run(m: &Model) -> Simulation {
    let mut sim = Simulation::new(m).unwrap_or_else(|e| panic!("{e}"));
    while sim.step_index() < m.scene.steps {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
    }
    sim
}

fn signal<'a>(sim: &'a Simulation, name: &str) -> &'a Signal {
    sim.signals()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no signal {name}"))
}

/// Channel `c` of a signal, frame by frame.
fn channel(s: &Signal, c: usize) -> Vec<f64> {
    let w = s.channels.len();
    (0..s.frames()).map(|f| s.values[f * w + c]).collect()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

// ---------------------------------------------------------------------
// Ideal gas.
// ---------------------------------------------------------------------

/// Non-interacting beads on a lattice in a box of side 100 um, periodic
/// (in 2-D between reflecting walls along y), in a Langevin bath at
/// 300 K, with a pressure and a temperature sensor every 2 relaxation times
/// (m/γ = 10 ms) after 10 of them.
fn ideal_gas(dim: usize, thickness: &str) -> String {
    // 2-D between walls along y, 3-D periodic on every axis.
    let (y_axis, z_axis, to, spacing) = if dim == 3 {
        (
            "periodic",
            "z 0 um .. 100 um, periodic",
            "(95 um, 95 um, 95 um)",
            "16 um",
        )
    } else {
        ("reflect", "", "(95 um, 95 um)", "7 um")
    };
    let from = if dim == 3 {
        "(1 um, 1 um, 1 um)"
    } else {
        "(1 um, 1 um)"
    };
    format!(
        "scene gas {{ dimension {dim}; x 0 um .. 100 um, periodic; y 0 um .. 100 um, {y_axis}; {z_axis}\n\
           timestep 0.1 ms; steps 100000 }}\n\
         type bead {{ mass 1e-11 kg; radius 0.1 um }}\n\
         rect gas {{ from {from}; to {to}; spacing {spacing}; type bead }}\n\
         fix langevin bath {{ on all; temperature 300 K; gamma 1e-9 kg/s }}\n\
         sensor p {{ record pressure; {thickness} start 100 ms; every 20 ms }}\n\
         sensor t {{ record kinetic_temperature; of all; start 100 ms; every 20 ms }}\n\
         sensor k {{ record kinetic_energy; of all; reduce sum; start 100 ms; every 20 ms }}\n"
    )
}

#[test]
fn an_ideal_gas_has_pv_equal_to_nkt() {
    for (dim, thickness, depth) in [(2, "", 1.0), (2, "thickness 2 um;", 2e-6), (3, "", 1.0)] {
        let m = build(&ideal_gas(dim, thickness));
        let n = m.particles.len() as f64;
        let sim = run(&m);
        let side: f64 = 100e-6;
        let volume = side.powi(dim as i32) * depth;
        let (p, t, k) = (
            channel(signal(&sim, "p"), 0),
            channel(signal(&sim, "t"), 0),
            channel(signal(&sim, "k"), 0),
        );
        // Frame by frame: P V D = Σ m v² = 2 K = N_f k_B T exactly (no
        // forces act; N_f = D N).
        for f in 0..p.len() {
            let pv = p[f] * volume;
            assert!(
                (pv * dim as f64 - 2.0 * k[f]).abs() <= 1e-12 * pv.abs() * dim as f64,
                "frame {f}: P V D = {:e}, 2K = {:e}",
                pv * dim as f64,
                2.0 * k[f]
            );
            let nkt = n * K_B * t[f];
            assert!((pv - nkt).abs() <= 1e-12 * nkt, "frame {f}: {pv:e} {nkt:e}");
        }
        // On average, the bath's temperature: the frames, 2 relaxation
        // times apart, are nearly independent draws of a χ² with D N
        // degrees of freedom, so the mean of P V / (N k_B T) has the
        // standard error √(2 / (D N frames)).
        let ratio = mean(&p) * volume / (n * K_B * 300.0);
        let sigma = (2.0 / (dim as f64 * n * p.len() as f64)).sqrt();
        let z = (ratio - 1.0) / sigma;
        println!(
            "ideal gas {dim}-D{}: N = {n}, {} frames: <P> V / (N k_B T) = {ratio:.5} (σ = {sigma:.5}, {z:+.2} σ)",
            if thickness.is_empty() {
                String::new()
            } else {
                format!(" ({})", thickness.trim_end_matches(';'))
            },
            p.len()
        );
        assert!(z.abs() < 4.0, "{ratio} is {z} σ from 1");
    }
}

// ---------------------------------------------------------------------
// The harmonic dimer.
// ---------------------------------------------------------------------

/// Two beads of 1e-11 kg joined by a harmonic bond (k = 1e-3 N/m, r0 =
/// 1 um), stretched to `r` along x from `x0`, in a box periodic along x
/// (0 .. 20 um), recording every step.
fn dimer(x0: f64, r: f64, dt: &str, steps: u64, extra: &str) -> String {
    format!(
        "scene dimer {{ dimension 2; x 0 um .. 20 um, periodic; y -10 um .. 10 um, reflect; timestep {dt}; steps {steps} }}\n\
         type bead {{ mass 1e-11 kg }}\n\
         particle a {{ at ({x0} um, 0 um); type bead }}\n\
         particle b {{ at ({} um, 0 um); type bead }}\n\
         bond harmonic spring between a, b {{ k 1e-3 N/m; length 1 um }}\n\
         sensor pe {{ record potential_energy; every {dt} }}\n\
         sensor r {{ record distance; from a; to b; every {dt} }}\n\
         sensor e {{ record total_energy; every {dt} }}\n{extra}",
        x0 + r
    )
}

#[test]
fn a_harmonic_dimers_potential_energy_is_half_k_stretch_squared_at_every_step() {
    // Once inside the box, once across its periodic boundary (the bond is
    // the minimum image: b at 20.5 um is wrapped to 0.5 um).
    for x0 in [5.0, 19.0] {
        let m = build(&dimer(x0, 1.5, "1 us", 2000, ""));
        let sim = run(&m);
        let (pe, r) = (signal(&sim, "pe"), signal(&sim, "r"));
        assert_eq!(pe.channels, ["spring"]);
        assert_eq!(pe.frames(), 2001);
        let (pe, r) = (channel(pe, 0), channel(r, 0));
        let mut worst: f64 = 0.0;
        for f in 0..pe.len() {
            let want = 0.5 * 1e-3 * (r[f] - 1e-6).powi(2);
            worst = worst.max((pe[f] - want).abs() / (0.5 * 1e-3 * 0.25e-12));
        }
        let range = r
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        println!(
            "harmonic dimer from x0 = {x0} um: {} steps, r from {:.4} to {:.4} um, worst |E − ½k(r − r0)²| = {worst:.1e} of ½kA²",
            pe.len() - 1,
            range.0 * 1e6,
            range.1 * 1e6
        );
        // It oscillates between r0 ± A (A = 0.5 um): the energy goes
        // through its whole range.
        assert!(range.0 < 0.51e-6 && range.1 > 1.49e-6, "{range:?}");
        assert!(worst < 1e-12, "{worst:e}");
    }
}

#[test]
fn velocity_verlet_conserves_the_total_energy_to_its_known_error() {
    // For a harmonic oscillator velocity Verlet conserves exactly
    // Ẽ = ½ μ v² + ½ k x² (1 − (ωΔt)²/4), so the true energy swings by
    // (ωΔt)²/4 / (1 − (ωΔt)²/4) of its least value, without drift. The
    // dimer's relative motion: μ = m/2, ω = √(2k/m) = 1.414e4 rad/s.
    let omega = (2.0f64 * 1e-3 / 1e-11).sqrt();
    let mut swings = Vec::new();
    for (dt, steps) in [(2e-6, 20_000u64), (1e-6, 40_000)] {
        let m = build(&dimer(5.0, 1.5, &format!("{dt:e} s"), steps, ""));
        let sim = run(&m);
        let e = channel(signal(&sim, "e"), 0);
        let pe = channel(signal(&sim, "pe"), 0);
        let (lo, hi) = e
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        let h = (omega * dt).powi(2) / 4.0;
        let want = h / (1.0 - h);
        let swing = (hi - lo) / lo;
        // No drift, and the swing is all the integrator's: the recorded
        // total less (ωΔt)²/4 of the recorded potential energy is its
        // invariant Ẽ, constant to rounding.
        let shadow: Vec<f64> = e.iter().zip(&pe).map(|(e, p)| e - h * p).collect();
        let worst = shadow
            .iter()
            .map(|x| (x - shadow[0]).abs() / shadow[0])
            .fold(0.0, f64::max);
        let periods = e.len() as f64 * dt * omega / (2.0 * std::f64::consts::PI);
        println!(
            "velocity Verlet, ωΔt = {:.4}: energy swing {swing:.6e} (analytic {want:.6e}, ratio {:.6}); over {periods:.0} periods the invariant E − (ωΔt)²/4 U stays within {worst:.1e} of itself",
            omega * dt,
            swing / want,
        );
        assert!((swing / want - 1.0).abs() < 1e-3, "{swing:e} vs {want:e}");
        assert!(worst < 1e-12, "{worst:e}");
        swings.push(swing);
    }
    // Second order: half the step, a quarter of the error.
    let order = (swings[0] / swings[1]).log2();
    println!("order of the energy error in Δt: {order:.4}");
    assert!((order - 2.0).abs() < 0.01, "{order}");
}

/// A 3-D chain of 8 beads with bonds, angles, dihedrals and a pair kernel,
/// started bent and moving, no bath.
fn chain(dt: &str, steps: u64) -> String {
    format!(
        "scene chain {{ dimension 3; timestep {dt}; steps {steps} }}\n\
         type bead {{ mass 1e-11 kg }}\n\
         component turn(t = 0) {{\n\
           particle p {{ at (1 um * cos(t), 1 um * sin(t), 0.5 um * t); type bead; velocity (1 mm/s * cos(3 * t), 0 mm/s, 0.5 mm/s * sin(2 * t)) }}\n\
         }}\n\
         for i in 0 .. 8 {{ place turn(t = 0.9 * i) as c[i] }}\n\
         group chain = c.p\n\
         bond harmonic backbone along chain {{ k 2e-3 N/m }}\n\
         angle cosine bend along chain {{ k 1e-16 J }}\n\
         dihedral harmonic twist along chain {{ k 1e-16 J }}\n\
         pair soft repel between all {{ A 1e-17 J; rc 1.5 um; exclude bonded }}\n\
         sensor e {{ record total_energy; every {dt} }}\n\
         sensor parts {{ record potential_energy; every {dt} }}\n"
    )
}

#[test]
fn a_chain_with_every_kind_of_potential_conserves_energy_to_second_order() {
    // Each term's energy consistent with its force: a missing or wrong one
    // would make the total drift or its error first order.
    let mut swings = Vec::new();
    for (dt, steps) in [("0.2 us", 5_000u64), ("0.1 us", 10_000)] {
        let m = build(&chain(dt, steps));
        let mut sim = run(&m);
        let e = channel(signal(&sim, "e"), 0);
        let parts = signal(&sim, "parts");
        assert_eq!(parts.channels, ["backbone", "bend", "twist", "repel"]);
        // The channels add up to the engine's potential energy.
        let last: f64 = parts.values[parts.values.len() - 4..].iter().sum();
        let engine = sim.energies();
        assert!(
            (last - engine.potential()).abs() <= 1e-12 * engine.potential().abs(),
            "{last:e} vs {:e}",
            engine.potential()
        );
        assert!(
            (e[e.len() - 1] - engine.total()).abs() <= 1e-12 * engine.total(),
            "{} vs {}",
            e[e.len() - 1],
            engine.total()
        );
        let (lo, hi) = e
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        let swing = (hi - lo) / e[0];
        println!("3-D chain, Δt = {dt}: total energy within {swing:.3e} of itself");
        swings.push(swing);
    }
    let order = (swings[0] / swings[1]).log2();
    println!("order of the chain's energy error in Δt: {order:.3}");
    assert!(swings[1] < 1e-4, "{swings:?}");
    assert!((order - 2.0).abs() < 0.15, "{order}");
}

// ---------------------------------------------------------------------
// Equipartition.
// ---------------------------------------------------------------------

/// 100 free beads, 100 free rigid dimers and 50 rigid pendulums (a bead on
/// a rigid bond to a frozen anchor), every moving bead in one Langevin
/// bath at 300 K, the temperature of several selections every 2 relaxation
/// times (m/γ = 10 ms) after 10 of them.
fn bath(dim: usize) -> String {
    let (z_axis, z, z0) = if dim == 3 {
        ("z 0 um .. 200 um, periodic;", ", 0 um", ", 50 um")
    } else {
        ("", "", "")
    };
    format!(
        "scene bath {{ dimension {dim}; x 0 um .. 200 um, periodic; y 0 um .. 200 um, periodic; {z_axis}\n\
           timestep 0.1 ms; steps 82000 }}\n\
         type bead {{ mass 1e-11 kg }}\n\
         type anchor {{ mass 1e-11 kg; frozen }}\n\
         component dimer() {{\n\
           particle a {{ at (0 um, 0 um{z}); type bead }}\n\
           particle b {{ at (1 um, 0 um{z}); type bead }}\n\
           bond rigid link between a, b\n\
         }}\n\
         component single() {{ particle p {{ at (0 um, 0 um{z}); type bead }} }}\n\
         component pendulum() {{\n\
           particle pin {{ at (0 um, 0 um{z}); type anchor }}\n\
           particle bob {{ at (0 um, 1.5 um{z}); type bead }}\n\
           bond rigid rod between pin, bob\n\
         }}\n\
         for i in 0..10 {{ for j in 0..10 {{\n\
           place dimer() as d[i].e[j] at (i * 20 um + 1 um, j * 20 um + 1 um{z0})\n\
           place single() as free[i].e[j] at (i * 20 um + 11 um, j * 20 um + 11 um{z0})\n\
         }} }}\n\
         for i in 0..10 {{ for j in 0..5 {{\n\
           place pendulum() as q[i].e[j] at (i * 20 um + 11 um, j * 40 um + 2 um{z0})\n\
         }} }}\n\
         group dimers = d\n\
         group gas = free\n\
         group bobs = q.e.bob\n\
         fix langevin bath {{ on all; temperature 300 K; gamma 1e-9 kg/s }}\n\
         sensor t_gas {{ record kinetic_temperature; of gas; start 200 ms; every 20 ms }}\n\
         sensor t_dimers {{ record kinetic_temperature; of dimers; start 200 ms; every 20 ms }}\n\
         sensor t_ends {{ record kinetic_temperature; of d.e.a; start 200 ms; every 20 ms }}\n\
         sensor t_bobs {{ record kinetic_temperature; of bobs; start 200 ms; every 20 ms }}\n\
         sensor t_all {{ record kinetic_temperature; of all; start 200 ms; every 20 ms }}\n\
         sensor k_dimers {{ record kinetic_energy; of dimers; reduce sum; start 200 ms; every 20 ms }}\n"
    )
}

#[test]
fn the_temperature_of_a_langevin_bath_counts_the_degrees_of_freedom_rigid_bonds_take() {
    for dim in [2usize, 3] {
        let m = build(&bath(dim));
        let sim = run(&m);
        let d = dim as f64;
        // (sensor, particles, their degrees of freedom)
        let cases = [
            ("t_gas", 100.0, d * 100.0),
            ("t_dimers", 200.0, (2.0 * d - 1.0) * 100.0),
            // One end of each dimer: D each, less half of its bond.
            ("t_ends", 100.0, (d - 0.5) * 100.0),
            // A bob on a rod to a frozen pin: the rod takes one whole.
            ("t_bobs", 50.0, (d - 1.0) * 50.0),
            (
                "t_all",
                350.0,
                d * 100.0 + (2.0 * d - 1.0) * 100.0 + (d - 1.0) * 50.0,
            ),
        ];
        for (name, n, dof) in cases {
            let t = channel(signal(&sim, name), 0);
            let frames = t.len() as f64;
            let got = mean(&t);
            let sigma = 300.0 * (2.0 / (dof * frames)).sqrt();
            let z = (got - 300.0) / sigma;
            // What D per particle would read.
            let naive = got * dof / (d * n);
            let z_naive = (naive - 300.0) / sigma;
            println!(
                "{dim}-D {name}: N_f = {dof}, {frames} frames: <T> = {got:.2} K (σ = {sigma:.2} K, {z:+.2} σ); with D N degrees of freedom {naive:.2} K ({z_naive:+.1} σ)"
            );
            assert!(z.abs() < 4.0, "{dim}-D {name}: {got} K is {z} σ from 300 K");
            if name != "t_gas" {
                assert!(
                    z_naive.abs() > 10.0,
                    "{dim}-D {name}: the correction is not visible ({z_naive} σ)"
                );
            }
        }
        // The sensor is 2 K / (N_f k_B) of the kinetic energy it reads.
        let (t, k) = (
            channel(signal(&sim, "t_dimers"), 0),
            channel(signal(&sim, "k_dimers"), 0),
        );
        let dof = (2.0 * d - 1.0) * 100.0;
        for f in 0..t.len() {
            let want = 2.0 * k[f] / (dof * K_B);
            assert!((t[f] - want).abs() <= 1e-12 * want, "frame {f}");
        }
    }
}

#[test]
fn a_switched_off_rigid_bond_gives_its_degree_of_freedom_back() {
    let text = "scene s { dimension 2; timestep 1 us; steps 20 }\n\
        type bead { mass 1e-11 kg }\n\
        particle a { at (0 um, 0 um); type bead; velocity (1 mm/s, 0 mm/s) }\n\
        particle b { at (1 um, 0 um); type bead; velocity (0 mm/s, 1 mm/s) }\n\
        bond rigid link between a, b\n\
        switch link off at 10 us\n\
        sensor t { record kinetic_temperature; of all; every 1 us }\n\
        sensor k { record kinetic_energy; of all; reduce sum; every 1 us }";
    let sim = run(&build(text));
    let (t, k) = (channel(signal(&sim, "t"), 0), channel(signal(&sim, "k"), 0));
    for f in 0..t.len() {
        let dof = if f < 10 { 3.0 } else { 4.0 };
        let want = 2.0 * k[f] / (dof * K_B);
        assert!(
            (t[f] - want).abs() <= 1e-12 * want,
            "frame {f}: {} {want}",
            t[f]
        );
    }
}

// ---------------------------------------------------------------------
// The virial.
// ---------------------------------------------------------------------

/// A scene of 3-D beads at pseudo-random positions and a chain, all
/// coordinates and the periodic box scaled by `s` (the parameters not), at
/// rest: its potential energy U(s) and its pressure sensor's first frame.
fn dilated(s: f64, dim: usize) -> (f64, f64, f64) {
    let side = 12e-6 * s;
    let mut text = format!(
        "scene v {{ dimension {dim}; x 0 m .. {side:?} m, periodic; y 0 m .. {side:?} m, periodic; {}\n\
           timestep 1 us; steps 0 }}\n\
         type bead {{ mass 1e-11 kg }}\n",
        if dim == 3 {
            format!("z 0 m .. {side:?} m, periodic;")
        } else {
            String::new()
        }
    );
    // A fixed sequence (an LCG): beads 1.4 um apart at least, some near the
    // boundary, so that minimum images count.
    let mut seed = 12345u64;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut pos: Vec<[f64; 3]> = Vec::new();
    while pos.len() < 40 {
        let p = [
            next() * 12.0,
            next() * 12.0,
            if dim == 3 { next() * 12.0 } else { 0.0 },
        ];
        let far = pos.iter().all(|q| {
            let mut r2 = 0.0;
            for c in 0..3 {
                let mut d = (p[c] - q[c]).abs();
                d = d.min(12.0 - d);
                r2 += d * d;
            }
            r2 > 1.4 * 1.4
        });
        if far {
            pos.push(p);
        }
    }
    let at = |p: [f64; 3]| {
        let c: Vec<String> = p[..dim]
            .iter()
            .map(|x| format!("{:?} m", x * 1e-6 * s))
            .collect();
        format!("({})", c.join(", "))
    };
    for (k, p) in pos.iter().enumerate() {
        text += &format!("particle g{k} {{ at {}; type bead }}\n", at(*p));
    }
    // The chain: the first 6 beads, in order (they are far apart: long
    // bonds, wide angles, any torsions).
    text += "group chain = g0 + g1 + g2 + g3 + g4 + g5\n";
    text += "bond harmonic backbone along chain { k 2e-3 N/m; length 5 um }\n";
    text += "angle harmonic bend along chain { k 1e-16 J; theta0 100 deg }\n";
    if dim == 3 {
        text += "dihedral harmonic twist along chain { k 1e-16 J; phi0 30 deg }\n";
    }
    text += "pair lj attract between all { epsilon 1e-19 J; sigma 1.2 um; rc 3 um }\n";
    text += "pair soft repel between all { A 1e-18 J; rc 2 um }\n";
    text += "sensor p { record pressure; every 1 us }\n";
    let m = build(&text);
    let mut sim = Simulation::new(&m).unwrap_or_else(|e| panic!("{e}"));
    let p = channel(signal(&sim, "p"), 0)[0];
    let volume = side.powi(dim as i32);
    (sim.energies().potential(), p, volume)
}

#[test]
fn the_virial_is_minus_the_derivative_of_the_energy_under_a_dilation() {
    // W = Σ r_ij · f_ij = −dU(s r)/ds at s = 1 for every internal force
    // (pairs, bonds, angles, dihedrals; minimum images in a periodic box),
    // and at rest P = W / (D V).
    for dim in [2usize, 3] {
        let eps = 1e-6;
        let (u0, p, v) = dilated(1.0, dim);
        let (up, _, _) = dilated(1.0 + eps, dim);
        let (um, _, _) = dilated(1.0 - eps, dim);
        let w_fd = -(up - um) / (2.0 * eps);
        let w = p * dim as f64 * v;
        let rel = (w - w_fd).abs() / w_fd.abs();
        println!(
            "{dim}-D virial: W = {w:.9e} J from the pressure, −dU/ds = {w_fd:.9e} J (U = {u0:.3e} J), relative difference {rel:.1e}"
        );
        assert!(w_fd.abs() > 1e-3 * u0.abs(), "a test with no virial");
        assert!(rel < 1e-7, "{w:e} vs {w_fd:e}");
    }
}

#[test]
fn a_stretched_spring_in_a_box_pulls_the_pressure_negative_by_its_virial() {
    // At rest, one bond across the periodic boundary stretched by 0.5 um:
    // f = −k (r − r0) along it, W = −k (r − r0) r, P = W / (2 A) (2-D,
    // per area) or / (2 A t) with a thickness.
    let text = dimer(19.0, 1.5, "1 us", 0, "")
        + "sensor p2 { record pressure; every 1 us }\n\
           sensor p3 { record pressure; thickness 4 um; every 1 us }\n";
    let sim = run(&build(&text));
    let area = 20e-6 * 20e-6;
    let w = -1e-3 * 0.5e-6 * 1.5e-6;
    let p2 = channel(signal(&sim, "p2"), 0)[0];
    let p3 = channel(signal(&sim, "p3"), 0)[0];
    assert!((p2 - w / (2.0 * area)).abs() <= 1e-12 * p2.abs(), "{p2:e}");
    assert!(
        (p3 - w / (2.0 * area * 4e-6)).abs() <= 1e-12 * p3.abs(),
        "{p3:e}"
    );
}

// ---------------------------------------------------------------------
// Distances.
// ---------------------------------------------------------------------

#[test]
fn a_straight_chains_end_to_end_distance_is_its_length_across_a_periodic_boundary() {
    // A chain of 11 beads 10 um long from x = 25 um, in a box periodic
    // along x from 0 to 30 um: it is wrapped to 25 … 29 um and 1 … 5 um.
    let text = "scene s { dimension 2; x 0 um .. 30 um, periodic; y 0 um .. 30 um, periodic; timestep 1 us; steps 1 }\n\
        type bead { mass 1e-11 kg }\n\
        line chain { from (25 um, 10 um); to (35 um, 10 um); count 11; type bead }\n\
        line long { from (2 um, 20 um); to (26 um, 20 um); count 13; type bead }\n\
        sensor e2e { record distance; from chain[0]; to chain[-1]; every 1 us }\n\
        sensor vec { record distance; from chain[0]; to chain[-1]; component all; every 1 us }\n\
        sensor half { record distance; from chain[0]; to chain; every 1 us }\n\
        sensor zero { record distance; from chain; to chain; every 1 us }\n\
        sensor across { record distance; from chain; to long; component all; every 1 us }\n\
        sensor centre { record distance; from long[0]; to long; every 1 us }";
    let sim = run(&build(text));
    let first =
        |name: &str| signal(&sim, name).values[..signal(&sim, name).channels.len()].to_vec();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-6);
    // The chain really is wrapped.
    let x_last = sim.state.pos[10][0];
    assert!(x_last < 6e-6, "{x_last:e}");
    assert!(close(first("e2e")[0], 10e-6), "{:?}", first("e2e"));
    let v = first("vec");
    assert!(close(v[0], 10e-6) && v[1].abs() < 1e-18, "{v:?}");
    assert_eq!(signal(&sim, "vec").channels, ["distance.x", "distance.y"]);
    // Its centroid is at its middle, 5 um from its first bead.
    assert!(close(first("half")[0], 5e-6), "{:?}", first("half"));
    assert!(first("zero")[0].abs() < 1e-18, "{:?}", first("zero"));
    // The long line (24 um, more than half the box) is unwrapped along its
    // order: its centroid is 12 um from its first bead, at x = 14 um; the
    // chain's at x = 30 um ≡ 0: from the chain to it is +14 um in x (the
    // minimum image of 14 um), +10 um in y.
    assert!(close(first("centre")[0], 12e-6), "{:?}", first("centre"));
    let a = first("across");
    assert!(close(a[0], 14e-6) && close(a[1], 10e-6), "{a:?}");
    println!(
        "end-to-end distance of a 10 um chain across the boundary: {:.15e} m; centroid of a 24 um line in a 30 um box: {:.15e} m from its end",
        first("e2e")[0],
        first("centre")[0]
    );
}

// ---------------------------------------------------------------------
// Sampling.
// ---------------------------------------------------------------------

#[test]
fn energy_sensors_do_not_change_the_trajectory() {
    // The energies are evaluated at the sampling steps only, and the
    // forces of those evaluations are the same bits as without.
    let boxed = chain("0.1 us", 300).replace(
        "scene chain { dimension 3;",
        "scene chain { dimension 3; x -20 um .. 20 um, periodic; y -20 um .. 20 um, periodic; z -20 um .. 20 um, periodic;",
    );
    let bare = run(&build(&boxed.replace("sensor", "// sensor")));
    let with = boxed
        + "sensor p { record pressure; every 0.7 us; sample mean }\n"
        + "sensor q { record potential_energy; interactions backbone, repel; reduce sum; every 1.3 us }\n";
    let sensed = run(&build(&with));
    assert_eq!(bare.state.pos, sensed.state.pos);
    assert_eq!(bare.state.vel, sensed.state.vel);
    assert_eq!(signal(&sensed, "q").channels, ["sum"]);
}

// ---------------------------------------------------------------------
// What is refused.
// ---------------------------------------------------------------------

#[test]
fn the_sensors_refuse_what_they_cannot_measure() {
    let head = "scene s { dimension 2; x 0 um .. 20 um, periodic; timestep 1 us; steps 1 }\n\
        type bead { mass 1e-11 kg }\n\
        line chain { from (1 um, 1 um); to (9 um, 1 um); count 5; type bead }\n";
    let cases = [
        // y is open: no volume.
        ("sensor p { record pressure; every 1 us }", "dmp::value::kind", "open along y"),
        (
            "bond rigid spine along chain\nsensor e { record potential_energy; interactions spine; every 1 us }",
            "dmp::value::kind",
            "`spine` has no potential energy",
        ),
        (
            "sensor t { record kinetic_temperature; of chain; reduce sum; every 1 us }",
            "dmp::property::conflict",
            "`reduce` does not apply",
        ),
        (
            "sensor t { record kinetic_temperature; every 1 us }",
            "dmp::property::missing",
            "",
        ),
        (
            "sensor d { record distance; of chain; every 1 us }",
            "dmp::property::conflict",
            "`of` does not apply to `record distance`",
        ),
        (
            "sensor d { record position; of chain; from chain; every 1 us }",
            "dmp::property::conflict",
            "`from` does not apply to `record position`",
        ),
        (
            "sensor e { record total_energy; thickness 1 um; every 1 us }",
            "dmp::property::conflict",
            "`thickness` does not apply",
        ),
        (
            "fix freeze { on chain }\nsensor t { record kinetic_temperature; of chain; every 1 us }",
            "dmp::value::kind",
            "no degree of freedom",
        ),
        (
            "sensor e { record potential_energy; every 1 us }",
            "dmp::value::kind",
            "no interaction of this scene",
        ),
    ];
    for (body, code, message) in cases {
        let ds = refused(&format!("{head}{body}"));
        assert!(
            ds.iter().any(|(c, m)| c == code && m.contains(message)),
            "{body}: {ds:?}"
        );
    }
    let over = "scene s { dimension 2; x 0 um .. 20 um, periodic; y 0 um .. 20 um, periodic; timestep 1 us; steps 1; integrator overdamped }\n\
        type bead { mass 1e-11 kg }\n\
        line chain { from (1 um, 1 um); to (9 um, 1 um); count 5; type bead }\n\
        fix drag { on all; gamma 1e-9 kg/s }\n\
        sensor t { record kinetic_temperature; of chain; every 1 us }";
    let ds = refused(over);
    assert!(
        ds.iter()
            .any(|(c, m)| c == "dmp::value::kind" && m.contains("inertial motion")),
        "{ds:?}"
    );
}
