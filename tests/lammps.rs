//! LAMMPS in and out, checked against LAMMPS itself (Debian's `lammps`,
//! the `lmp` binary) where it is installed.
//!
//! Without `lmp` (or the `lammps-examples` package for the import of
//! LAMMPS's own examples), the tests that need it print a note and pass;
//! with `DMP_REQUIRE_LAMMPS=1` (CI sets it) they fail instead.
//!
//! Measures, printed with `--nocapture`:
//! - forces at step 0: the largest difference of a mobile particle's force
//!   vector over the largest mobile force, max |F_dmp − F_lmp| / max |F_lmp|;
//! - positions after N steps: the largest difference of a mobile particle's
//!   position (minimum image on periodic axes) over the size of the system
//!   (the box on bounded axes, the particles' extent elsewhere), and over
//!   the largest distance a particle moved.

use std::path::{Path, PathBuf};
use std::process::Command;

use dmp::engine::Simulation;
use dmp::interop::lammps::export::{self, DumpRow};
use dmp::model::{self, Model, SceneSource};

fn required() -> bool {
    std::env::var_os("DMP_REQUIRE_LAMMPS").is_some_and(|v| v == "1")
}

/// Whether `lmp` runs; without it a test notes why it is skipped (and
/// fails when LAMMPS is required).
fn lammps() -> bool {
    let ok = Command::new("lmp")
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            !required(),
            "DMP_REQUIRE_LAMMPS=1 but `lmp` does not run (apt-get install lammps)"
        );
        println!("note: LAMMPS (`lmp`) is not installed: skipped");
    }
    ok
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn scratch(name: &str) -> PathBuf {
    let d = repo("target/lammps-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch folder");
    d
}

fn run_lmp(dir: &Path, input: &str, vars: &[(&str, &str)]) {
    let mut c = Command::new("lmp");
    c.current_dir(dir).args([
        "-nocite", "-log", "none", "-screen", "lmp.out", "-in", input,
    ]);
    for (k, v) in vars {
        c.args(["-var", k, v]);
    }
    let out = c.output().expect("lmp runs");
    let screen = std::fs::read_to_string(dir.join("lmp.out")).unwrap_or_default();
    assert!(
        out.status.success() && !screen.contains("ERROR"),
        "lmp failed in {}:\n{}\n{}",
        dir.display(),
        screen,
        String::from_utf8_lossy(&out.stderr)
    );
}

fn dump(dir: &Path, file: &str) -> Vec<DumpRow> {
    let text = std::fs::read_to_string(dir.join(file)).expect("the dump was written");
    export::read_dump(file, &text).expect("a dump of its columns")
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// What a cross-check measured.
#[derive(Debug)]
struct Check {
    force: f64,
    position: f64,
    moved: f64,
    fmax: f64,
    steps: u64,
    /// LAMMPS against LAMMPS with one atom moved, over the size.
    sensitivity: Option<f64>,
}

/// Export `m` for `steps` steps, run LAMMPS, run dmp, compare; with
/// `perturb`, run LAMMPS again with the first mobile atom moved by that
/// much along x (m) and measure how far its own run departs.
fn cross_check(
    name: &str,
    src: &SceneSource,
    m: &Model,
    steps: u64,
    perturb: Option<f64>,
) -> Check {
    let dir = scratch(name);
    let e = export::export(src, m, Some(steps)).unwrap_or_else(|d| {
        panic!(
            "{name} does not export: {}",
            d.iter()
                .map(|d| d.message.clone())
                .collect::<Vec<_>>()
                .join("; ")
        )
    });
    std::fs::write(dir.join("data.lammps"), &e.data).expect("write");
    std::fs::write(dir.join("in.lammps"), &e.input).expect("write");
    run_lmp(&dir, "in.lammps", &[]);
    let step0 = dump(&dir, export::DUMP_STEP0);
    let last = dump(&dir, export::DUMP_LAST);

    let mut sim = Simulation::new(m).expect("dmp sets up");
    let n = sim.state.len();
    assert_eq!(step0.len(), n);
    let mobile: Vec<usize> = (0..n).filter(|&i| !sim.state.frozen[i]).collect();
    let fmax = mobile.iter().map(|&i| norm(step0[i].f)).fold(0.0, f64::max);
    let mut df = 0f64;
    for &i in &mobile {
        assert_eq!(step0[i].id as usize, i + 1);
        let f = sim.state.force[i];
        let d = [0, 1, 2].map(|c| f[c] - step0[i].f[c]);
        df = df.max(norm(d));
    }
    let start = sim.state.pos.clone();
    while sim.step_index() < steps {
        sim.step().expect("dmp runs");
    }
    let geom = &sim.geom;
    let mut dx = 0f64;
    let mut moved = 0f64;
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &i in &mobile {
        let p = sim.state.pos[i];
        dx = dx.max(norm(geom.delta(p, last[i].x)));
        moved = moved.max(norm(geom.delta(p, start[i])));
        for c in 0..3 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    let sensitivity = perturb.map(|d| {
        let pdir = scratch(&format!("{name}_perturbed"));
        let first = mobile[0] + 1;
        let input = e.input.replacen(
            "read_data       data.lammps\n",
            &format!("read_data       data.lammps\ngroup           perturbed id {first}\ndisplace_atoms  perturbed move {d:e} 0 0 units box\n"),
            1,
        );
        std::fs::write(pdir.join("data.lammps"), &e.data).expect("write");
        std::fs::write(pdir.join("in.lammps"), input).expect("write");
        run_lmp(&pdir, "in.lammps", &[]);
        let other = dump(&pdir, export::DUMP_LAST);
        mobile
            .iter()
            .map(|&i| norm(geom.delta(other[i].x, last[i].x)))
            .fold(0.0, f64::max)
    });
    let size = (0..m.scene.dimension)
        .map(|k| {
            let a = m.scene.axes[k];
            if a.lo.is_finite() && a.hi.is_finite() {
                a.hi - a.lo
            } else {
                hi[k] - lo[k]
            }
        })
        .fold(0.0, f64::max);
    let c = Check {
        force: if fmax > 0.0 { df / fmax } else { df },
        position: dx / size,
        moved: if moved > 0.0 { dx / moved } else { dx },
        fmax,
        steps,
        sensitivity: sensitivity.map(|s| s / size),
    };
    println!(
        "{name}: {} particles ({} mobile), step-0 forces {:.2e} of the largest ({:.3e} N); after {} steps positions {:.2e} of the size, {:.2e} of the largest move{}",
        n,
        mobile.len(),
        c.force,
        c.fmax,
        c.steps,
        c.position,
        c.moved,
        match (c.sensitivity, perturb) {
            (Some(s), Some(d)) => format!("; LAMMPS with one atom moved by {d:e} m: {s:.2e} of the size"),
            _ => String::new(),
        }
    );
    c
}

fn load(path: &Path) -> (SceneSource, Model) {
    let src = model::load(path).unwrap_or_else(|_| panic!("{} loads", path.display()));
    let m = src.nominal().expect("valid");
    (src, m)
}

fn load_text(name: &str, text: &str) -> (SceneSource, Model) {
    let src = model::load_str(name, text).unwrap_or_else(|e| panic!("{name}: {:?}", e.1));
    let m = src.nominal().unwrap_or_else(|d| panic!("{name}: {d:?}"));
    (src, m)
}

/// Every shipped scene either exports or is refused for a stated reason,
/// and the ones that export run in LAMMPS as in dmp.
#[test]
fn shipped_scenes_cross_check_with_lammps() {
    // The scenes LAMMPS can run, and why each other one is refused.
    let exported = ["soft_disks", "tether_switch", "polymer", "brownian"];
    let refused = [
        ("chain_3d", "a rigid bond"),
        ("cilium_in_flow", "a rigid bond"),
        ("dam_break", "particle method"),
        ("dem_collision", "particle method"),
        ("freezing_droplet", "particle method"),
        ("granular_collapse", "particle method"),
        ("heat_rod", "particle method"),
        ("poiseuille", "particle method"),
        ("taylor_green", "particle method"),
        ("sorter_case1", "a rigid bond"),
        ("sorter_case2", "a rigid bond"),
        ("sorter_case3", "a rigid bond"),
        ("xor", "neuron"),
    ];
    let mut names: Vec<String> = std::fs::read_dir(repo("scenes"))
        .expect("scenes/")
        .filter_map(|e| {
            let p = e.ok()?.path();
            let stem = p.file_stem()?.to_string_lossy().to_string();
            (p.extension()? == "dmp").then_some(stem)
        })
        .collect();
    names.sort();
    for name in &names {
        let (src, m) = load(&repo(&format!("scenes/{name}.dmp")));
        let result = export::export(&src, &m, Some(10));
        if exported.contains(&name.as_str()) {
            assert!(result.is_ok(), "{name} should export: {:?}", result.err());
        } else {
            let why = refused
                .iter()
                .find(|(n, _)| n == name)
                .unwrap_or_else(|| panic!("{name}: a new scene: say whether it exports"))
                .1;
            let d = result.expect_err("refused");
            assert!(
                d.iter().any(|d| d.message.contains(why)),
                "{name}: expected a refusal for {why}: {:?}",
                d.iter().map(|d| &d.message).collect::<Vec<_>>()
            );
        }
    }
    if !lammps() {
        return;
    }
    // Deterministic scenes: forces at step 0 and positions after 1000 steps.
    let (src, m) = load(&repo("scenes/soft_disks.dmp"));
    let c = cross_check("soft_disks", &src, &m, 1000, None);
    assert!(c.force < 1e-10 && c.position < 1e-8, "{c:?}");
    let (src, m) = load(&repo("scenes/tether_switch.dmp"));
    let c = cross_check("tether_switch", &src, &m, 1000, None);
    assert!(c.force < 1e-10 && c.position < 1e-8, "{c:?}");
    // The polymer's Langevin bath draws other random numbers in LAMMPS:
    // its potentials (FENE, WCA, cosine angles, the CHARMM dihedral) are
    // checked on the chain without its bath.
    let text = std::fs::read_to_string(repo("scenes/polymer.dmp")).expect("polymer");
    let cold: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("fix langevin"))
        .collect::<Vec<_>>()
        .join("\n");
    assert_ne!(cold.len(), text.len(), "the polymer has its bath");
    let (src, m) = load_text("polymer_without_bath.dmp", &cold);
    let c = cross_check("polymer_without_bath", &src, &m, 600, None);
    assert!(c.force < 1e-10 && c.position < 1e-8, "{c:?}");
    // From there on the chain is chaotic: after 1000 steps dmp's run
    // departs from LAMMPS's as LAMMPS's own does when one atom is moved by
    // 1e-20 m (a few units in the last place of its coordinates).
    let c = cross_check("polymer_without_bath", &src, &m, 1000, Some(1e-20));
    let own = c.sensitivity.expect("measured");
    assert!(c.force < 1e-10 && c.position < 10.0 * own, "{c:?}");
}

/// Scenes that use the other mappings: the pair styles together
/// (`hybrid/overlay`), per-type masses, reflecting walls, a frozen type,
/// gravity, a Stokes drag with a flow; a 3-D helix with harmonic bonds at
/// their initial lengths, floored harmonic angles, a CHARMM dihedral,
/// `exclude bonded, angles`, a tether and a drag.
#[test]
fn every_mapping_cross_checks_with_lammps() {
    let gas = "scene mix {
      dimension 2
      x 0 um .. 40 um, periodic
      y 0 um .. 30 um, reflect
      timestep 0.2 us
      steps 1000
      skin 0.3 um
    }
    type a { mass 1e-11 kg }
    type b { mass 2e-11 kg }
    type w { mass 1e-11 kg; frozen }
    rect ga { from (1 um, 2 um); to (19 um, 14 um); spacing 1.5 um; type a; velocity (2 mm/s * sin(x / 3 um), 2 mm/s * cos(y / 2 um)) }
    rect gb { from (21 um, 16 um); to (39 um, 29.6 um); spacing 1.6 um; type b; velocity (-1 mm/s, 5 mm/s) }
    line floor { from (0 um, 0 um); to (39 um, 0 um); spacing 1 um; type w }
    pair lj between type(a) { epsilon 1e-20 J; sigma 1.2 um; rc 3 um }
    pair morse between type(b), type(a) + type(b) { D0 1e-20 J; alpha 2 um^-1; r0 1.5 um; rc 3 um }
    pair gauss between all { A 5e-21 J; sigma 0.8 um; rc 2.4 um }
    pair yukawa between type(w), type(a) + type(b) { A 1e-26 J*m; kappa 1 um^-1; rc 3 um }
    fix accel g on ga + gb { accel (0 m/s^2, -50 m/s^2) }
    fix stokes s on gb { mu 1 mPa*s; diameter 20 um; flow (0.5 mm/s, 0 mm/s) }
    fix force push on ga[0] { force (1 pN, 0 pN) }";
    let helix = "scene helix {
      dimension 3
      x -20 um .. 20 um, periodic
      y -20 um .. 20 um, periodic
      z -20 um .. 30 um, open
      timestep 0.5 us
      steps 1000
    }
    type bead { mass 1e-12 kg }
    component mono(t = 0) { particle p { at (3 um * cos(t), 3 um * sin(t), 0.8 um * t); type bead } }
    for i in 0..30 { place mono(t = 0.7 * i) as c[i] }
    bond harmonic along c[*].p { k 0.05 N/m }
    angle harmonic along c[*].p { k 1e-18 J; theta0 150 deg; sin_floor 1e-3 }
    dihedral cosine along c[*].p { k 1e-19 J; n 2; phi0 180 deg }
    pair soft between all { A 1e-17 J; rc 2.5 um; exclude bonded, angles }
    fix drag on all { gamma 1e-9 kg/s }
    fix tether on c[0].p { k 0.01 N/m }";
    for (name, text) in [("mix", gas), ("helix", helix)] {
        let (src, m) = load_text(&format!("{name}.dmp"), text);
        let e = export::export(&src, &m, Some(10)).expect("exports");
        if name == "mix" {
            assert!(
                e.input.contains("pair_style      hybrid/overlay lj/cut"),
                "{}",
                e.input
            );
        }
        if !lammps() {
            return;
        }
        let c = cross_check(name, &src, &m, 1000, Some(1e-20));
        assert!(c.force < 1e-10 && c.position < 1e-8, "{c:?}");
    }
}
