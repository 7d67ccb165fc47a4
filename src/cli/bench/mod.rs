//! `dmp bench`: particle-steps per second of the engine on the sorter, on
//! soft-disk gases of growing size and on the SPH dam break at two
//! resolutions, on one thread and on all, as medians of repeated timings
//! (this machine is shared and noisy).
//!
//! The scenes it times are built into the binary (with the files they
//! import), so `dmp bench` gives the same numbers from any folder;
//! `--sorter` and `--dam-break` time a scene file instead.
//!
//! `--vs-lammps` times dmp beside LAMMPS on the same work instead
//! ([`vs_lammps`]).

mod child;
mod lammps_log;
mod report;
mod vs_lammps;
mod worker;

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use crate::engine::Simulation;
use crate::model::{self, Model, Realization};

/// Arguments of `dmp bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Soft-disk sizes (particles); 0 skips them.
    #[arg(long, value_delimiter = ',', default_values_t = [10_000usize, 100_000, 1_000_000],
          value_parser = super::count(0, crate::limit::MAX_PARTICLES))]
    sizes: Vec<usize>,
    /// Timed repetitions per case; the median is reported [default: 5; 3
    /// with --vs-lammps].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    repeats: Option<u16>,
    /// The sorter scene to time [default: the built-in
    /// scenes/sorter_case1.dmp].
    #[arg(long)]
    sorter: Option<PathBuf>,
    /// SPH dam-break sizes (fluid particles); 0 or none skips them.
    #[arg(long, value_delimiter = ',', default_values_t = [10_000usize, 100_000],
          value_parser = super::count(0, crate::limit::MAX_PARTICLES))]
    sph_sizes: Vec<usize>,
    /// The SPH dam break to time (its `dx` is set for each size) [default:
    /// the built-in scenes/dam_break.dmp].
    #[arg(long)]
    dam_break: Option<PathBuf>,
    /// Write the results as JSON here too.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Time LAMMPS (`lmp`) on the same work in the same invocation, each
    /// engine a child process, interleaved, on one pinned core and then on
    /// all: the sorter as LAMMPS's model of it and the soft-disk gas at
    /// `--sizes`; print both, their ratios and the targets. Without `lmp`,
    /// dmp's side alone. The SPH sizes are not timed.
    #[arg(long)]
    vs_lammps: bool,
    /// With --vs-lammps: a short comparison for CI-like use (the sorter
    /// 2,000 steps, the gas at 1e4 alone, 200 steps).
    #[arg(long, requires = "vs_lammps")]
    quick: bool,
    /// With --vs-lammps: the steps of every gas [default: about 3e7
    /// particle-steps, within 100..=1000: 1e4 1000, 1e5 300, 1e6 100].
    #[arg(long, requires = "vs_lammps", value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    steps: Option<u64>,
    /// With --vs-lammps: the steps of the sorter [default: 20000].
    #[arg(long, requires = "vs_lammps", value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    sorter_steps: Option<u64>,
    /// With --vs-lammps: LAMMPS's executable [default: `lmp` on the PATH].
    #[arg(long, requires = "vs_lammps")]
    lmp: Option<PathBuf>,
    /// With --vs-lammps: the CPU of the one-core runs [default: the last
    /// this process may run on].
    #[arg(long, requires = "vs_lammps")]
    cpu: Option<usize>,
    /// With --vs-lammps: dmp's threads on all cores [default: the cores].
    #[arg(long, requires = "vs_lammps", value_parser = super::count(1, crate::limit::MAX_THREADS))]
    threads: Option<usize>,
    /// With --vs-lammps: write the rows as CSV here too.
    #[arg(long, requires = "vs_lammps")]
    csv: Option<PathBuf>,
    /// The worker process of --vs-lammps: time this scene's steps.
    #[arg(long, hide = true)]
    worker: Option<PathBuf>,
    /// The worker's steps.
    #[arg(long, hide = true, default_value_t = 1000)]
    worker_steps: u64,
    /// The worker's threads.
    #[arg(long, hide = true, default_value_t = 1, value_parser = super::count(1, crate::limit::MAX_THREADS))]
    worker_threads: usize,
}

/// The shipped scenes `dmp bench` times by default, and the files they
/// import, by their paths in the repository: built in, so that the bench
/// runs the same scenes from any folder.
const BUILT_IN: [(&str, &str); 3] = [
    (
        "scenes/sorter_case1.dmp",
        include_str!("../../../scenes/sorter_case1.dmp"),
    ),
    (
        "scenes/include/sorter_device.dmp",
        include_str!("../../../scenes/include/sorter_device.dmp"),
    ),
    (
        "scenes/dam_break.dmp",
        include_str!("../../../scenes/dam_break.dmp"),
    ),
];

/// The default sorter and dam break, (path, text) of [`BUILT_IN`].
const SORTER: (&str, &str) = BUILT_IN[0];
const DAM_BREAK: (&str, &str) = BUILT_IN[2];

/// A soft-disk gas of about `n` particles on a square lattice in a periodic
/// box, with random velocities: ⌈√n⌉² disks 2 µm apart, starting 0.5 µm
/// from the box's corner (as `benches/lammps/soft-disks/in.soft`), with
/// the neighbour-list skin `skin` (a length with its unit) or the default.
pub fn soft_disks(n: usize, skin: Option<&str>) -> String {
    let side = (n as f64).sqrt().ceil() as usize;
    let l = 2.0 * side as f64;
    let skin = skin.map_or(String::new(), |s| format!("\n  skin {s}"));
    format!(
        r#"
scene bench {{
  dimension 2
  x 0 um .. {l} um, periodic
  y 0 um .. {l} um, periodic
  timestep 0.5 us
  steps 1000
  seed 1{skin}
}}
param vy = normal(0 mm/s, 1 mm/s)
type disk {{ mass 1e-11 kg }}
rect gas {{ from (0.5 um, 0.5 um); to ({h} um, {h} um); spacing 2 um; type disk; velocity (1 mm/s, vy) }}
pair soft contact between all, all {{ A 5e-15 J; rc 2.2 um }}
"#,
        h = l - 1.5
    )
}

fn build(text: &str) -> Result<Model, String> {
    let src = model::load_str("bench.dmp", text).map_err(|e| e.0.sources.render(&e.1, false))?;
    src.build(&Realization {
        seed: None,
        run_index: Some(0),
        population: None,
    })
    .map_err(|d| src.sources.render(&d, false))
}

/// The dam break with about `n` fluid particles: the column is a × 2a, so
/// n = 2 (a/dx)².
fn dam_break(path: Option<&std::path::Path>, n: usize) -> Result<Model, (u8, String)> {
    let mut src = load(path, DAM_BREAK, "--dam-break")?;
    let per_side = (n as f64 / 2.0).sqrt().round().max(1.0);
    src.set_overrides(&[("dx".into(), format!("a / {per_side}"))])
        .map_err(|d| (1, src.sources.render(&d, false)))?;
    src.build(&Realization::default())
        .map_err(|d| (1, src.sources.render(&d, false)))
}

/// A scene the bench times: the file `path`, or without one the built-in
/// scene `builtin`; or why not: exit 2 for a file that cannot be read, 1
/// for a scene with errors.
fn load(
    path: Option<&std::path::Path>,
    (builtin, text): (&str, &str),
    option: &str,
) -> Result<model::SceneSource, (u8, String)> {
    let Some(path) = path else {
        return model::load_builtin(builtin, text, &BUILT_IN)
            .map_err(|e| (1, e.0.sources.render(&e.1, false)));
    };
    match model::load(path) {
        Ok(s) => Ok(s),
        Err(model::LoadError::Io(p, e)) => Err((
            2,
            format!(
                "error: cannot read {}: {e}\n  help: `{option} FILE` names a scene file; without it `dmp bench` times its built-in copy of {builtin}",
                p.display()
            ),
        )),
        Err(model::LoadError::Invalid(src, d)) => Err((1, src.sources.render(&d, false))),
    }
}

#[derive(Debug, serde::Serialize)]
struct Case {
    name: String,
    particles: usize,
    threads: usize,
    steps: u64,
    median_seconds: f64,
    particle_steps_per_second: f64,
    ns_per_particle_step: f64,
}

fn time(model: &Model, threads: usize, repeats: usize, name: &str) -> Result<Case, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    pool.install(|| {
        let mut sim = Simulation::new(model).map_err(|e| e.to_string())?;
        // Size the sample to about a quarter of a second.
        let clock = Instant::now();
        let mut probe = 0u64;
        while clock.elapsed().as_secs_f64() < 0.05 || probe < 3 {
            sim.step().map_err(|e| e.to_string())?;
            probe += 1;
        }
        let per_step = clock.elapsed().as_secs_f64() / probe as f64;
        let steps = ((0.25 / per_step) as u64).clamp(3, 200_000);
        let mut samples = Vec::with_capacity(repeats);
        for _ in 0..repeats {
            let t = Instant::now();
            for _ in 0..steps {
                sim.step().map_err(|e| e.to_string())?;
            }
            samples.push(t.elapsed().as_secs_f64());
        }
        samples.sort_by(f64::total_cmp);
        let median = samples[samples.len() / 2];
        let n = model.particles.len();
        let ps = n as f64 * steps as f64 / median;
        Ok(Case {
            name: name.to_string(),
            particles: n,
            threads,
            steps,
            median_seconds: median,
            particle_steps_per_second: ps,
            ns_per_particle_step: 1e9 / ps,
        })
    })
}

/// The median time of one forward pass (a network's fire) of a network
/// of layer `sizes`, ns, over `repeats` samples of many passes.
fn time_forward(sizes: &[usize], repeats: usize) -> f64 {
    use crate::model::Activation;
    let acts: Vec<Activation> = (1..sizes.len())
        .map(|l| {
            if l + 1 == sizes.len() {
                Activation::Logistic
            } else {
                Activation::Tanh
            }
        })
        .collect();
    let net = crate::neural::Mlp::new(sizes, &acts, 1);
    let x: Vec<f64> = (0..sizes[0]).map(|k| (k as f64 * 0.37).sin()).collect();
    let mut buf = Vec::new();
    net.forward_into(&x, &mut buf);
    // Size the sample to about 50 ms.
    let clock = Instant::now();
    let mut probe = 0u64;
    while clock.elapsed().as_secs_f64() < 0.01 {
        net.forward_into(std::hint::black_box(&x), &mut buf);
        probe += 1;
    }
    let passes = ((0.05 / (clock.elapsed().as_secs_f64() / probe as f64)) as u64).max(10);
    let mut samples: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let t = Instant::now();
            for _ in 0..passes {
                net.forward_into(std::hint::black_box(&x), &mut buf);
            }
            t.elapsed().as_secs_f64() * 1e9 / passes as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// Run `dmp bench`.
pub fn run(a: BenchArgs) -> ExitCode {
    if let Some(scene) = &a.worker {
        return worker::run(scene, a.worker_steps, a.worker_threads);
    }
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    if a.vs_lammps {
        return vs_lammps::run(vs_lammps::Options {
            sizes: if a.quick { vec![10_000] } else { a.sizes },
            steps: a.steps.or(a.quick.then_some(200)),
            sorter_steps: a
                .sorter_steps
                .unwrap_or(if a.quick { 2000 } else { 20_000 }),
            repeats: a.repeats.map_or(3, usize::from),
            lmp: a.lmp,
            cpu: a.cpu,
            threads: a.threads.unwrap_or(all),
            json: a.json,
            csv: a.csv,
        });
    }
    let repeats = a.repeats.unwrap_or(5);
    let mut threads = vec![1];
    if all > 1 {
        threads.push(all);
    }
    let mut cases = Vec::new();
    let mut models = Vec::new();
    let sorter = load(a.sorter.as_deref(), SORTER, "--sorter").and_then(|s| {
        s.build(&Realization::default())
            .map_err(|d| (1, s.sources.render(&d, false)))
    });
    match sorter {
        Ok(m) => models.push(("sorter".to_string(), m)),
        Err((code, why)) => {
            eprintln!("{why}");
            return ExitCode::from(code);
        }
    }
    for &n in a.sizes.iter().filter(|&&n| n > 0) {
        match build(&soft_disks(n, None)) {
            Ok(m) => models.push((format!("soft disks {n}"), m)),
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::from(1);
            }
        }
    }
    for &n in a.sph_sizes.iter().filter(|&&n| n > 0) {
        match dam_break(a.dam_break.as_deref(), n) {
            Ok(m) => models.push((format!("SPH dam break {n}"), m)),
            Err((code, why)) => {
                eprintln!("{why}");
                return ExitCode::from(code);
            }
        }
    }
    println!(
        "{:<20} {:>10} {:>8} {:>14} {:>12}",
        "case", "particles", "threads", "particle-steps/s", "ns/particle-step"
    );
    for (name, m) in &models {
        for &t in &threads {
            match time(m, t, repeats as usize, name) {
                Ok(c) => {
                    println!(
                        "{:<20} {:>10} {:>8} {:>14.3e} {:>12.1}",
                        c.name,
                        c.particles,
                        c.threads,
                        c.particle_steps_per_second,
                        c.ns_per_particle_step
                    );
                    cases.push(c);
                }
                Err(e) => {
                    eprintln!("error: {name}: {e}");
                    return ExitCode::from(1);
                }
            }
        }
    }
    if let Some(sorter) = cases.iter().find(|c| c.name == "sorter" && c.threads == 1) {
        let pass = models[0].1.scene.steps as f64 * sorter.median_seconds / sorter.steps as f64;
        println!(
            "one sorter pass ({} steps) on one core: {pass:.2} s",
            models[0].1.scene.steps
        );
    }
    // A network's fire: the sorter's classifier, and a controller of the
    // size a policy over 10 segments has.
    let mut fires = Vec::new();
    for (name, sizes) in [
        ("classifier 165-3-1", vec![165, 3, 1]),
        ("controller 40-32-32-10", vec![40, 32, 32, 10]),
    ] {
        let ns = time_forward(&sizes, repeats as usize);
        println!("network fire, {name}: {ns:.0} ns (median)");
        fires.push(serde_json::json!({ "network": name, "ns_per_fire": ns }));
    }
    if let Some(p) = a.json {
        let json = serde_json::to_vec_pretty(
            &serde_json::json!({ "cases": cases, "network_fires": fires }),
        )
        .unwrap_or_default();
        if let Err(e) = crate::io::atomic::write(&p, &json) {
            eprintln!("error: cannot write {}: {e}", p.display());
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-in scenes are the shipped files byte for byte (the same
    /// hash, so the same models and numbers as from the repository, where
    /// the tests run).
    #[test]
    fn built_in_scenes_are_the_shipped_files() {
        for (path, text) in [SORTER, DAM_BREAK] {
            let built_in = model::load_builtin(path, text, &BUILT_IN)
                .unwrap_or_else(|e| panic!("{}", e.0.sources.render(&e.1, false)));
            let shipped =
                model::load(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{path}: {e:?}"));
            assert_eq!(built_in.hash(), shipped.hash(), "{path}");
            let build = |s: &model::SceneSource| {
                s.build(&Realization::default())
                    .map(|m| m.particles.len())
                    .unwrap_or_else(|d| panic!("{}", s.sources.render(&d, false)))
            };
            assert_eq!(build(&built_in), build(&shipped), "{path}");
        }
    }

    /// A built-in scene's import of a file that is not built in is an
    /// error at the import, whatever is on disk.
    #[test]
    fn a_built_in_scene_imports_only_built_in_files() {
        let text = "import \"include/sorter_device.dmp\"\nimport \"soft_disks.dmp\"\n";
        let Err(e) = model::load_builtin("scenes/x.dmp", text, &BUILT_IN) else {
            panic!("scenes/soft_disks.dmp is not built in");
        };
        assert_eq!(e.1.len(), 1);
        let shown = e.0.sources.render(&e.1, false);
        assert!(shown.contains("not a file built into dmp"), "{shown}");
    }
}
