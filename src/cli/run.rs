//! `dmp run`: run one realization of a scene and write its outputs.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::model::{Realization, SignalFormat, TrajectoryFormat};
use crate::runner::{self, RunError, RunOptions};

/// Arguments of `dmp run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scene file.
    file: PathBuf,
    /// Output folder (default: the scene's `output`, or out/<scene>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a parameter: `--set d_cell=28um` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Seed (default: the scene's).
    #[arg(long)]
    seed: Option<u64>,
    /// Run index: distributions are sampled for this run (default: the
    /// nominal values).
    #[arg(long)]
    run_index: Option<u64>,
    /// Population of the scene's experiment.
    #[arg(long)]
    population: Option<String>,
    /// Run this many steps instead of the scene's (at most 1e12).
    #[arg(long, value_parser = clap::value_parser!(u64).range(0..=crate::limit::MAX_STEPS))]
    steps: Option<u64>,
    /// Worker threads (default: all cores; at most 1024).
    #[arg(long, value_parser = super::count(1, crate::limit::MAX_THREADS))]
    threads: Option<usize>,
    /// Write no trajectory.
    #[arg(long)]
    no_trajectory: bool,
    /// A trajectory frame every N steps (instead of the scene's
    /// `trajectory`; also for a scene without one).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=crate::limit::MAX_STEPS))]
    trajectory_every: Option<u64>,
    /// Output formats, comma-separated: trajectories `xyz`, `dump` (LAMMPS),
    /// `vtu` (ParaView); signals `csv`, `npy`. Those named of each kind
    /// replace the scene's `trajectory_format` or `signal_format`; a
    /// trajectory format named writes a trajectory (the first and last
    /// frames if no interval is set).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    format: Vec<Format>,
    /// A trained network (JSON) that drives the scene's `when` switches.
    #[arg(long)]
    network: Vec<PathBuf>,
    /// No progress bar or summary.
    #[arg(long, short)]
    quiet: bool,
}

/// An output format of `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// Extended XYZ (ASE, OVITO).
    Xyz,
    /// LAMMPS text dump (OVITO, LAMMPS tools).
    Dump,
    /// VTK unstructured grids and a .pvd collection (ParaView).
    Vtu,
    /// Signals as CSV.
    Csv,
    /// Signals as NumPy .npy.
    Npy,
}

/// Run `dmp run`.
pub fn run(a: RunArgs) -> ExitCode {
    let src = match super::load(&a.file, &a.set) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let realization = Realization {
        seed: a.seed,
        run_index: a.run_index,
        population: a.population.clone(),
    };
    let model = match src.build(&realization) {
        Ok(m) => m,
        Err(d) => {
            super::report(&src, &d);
            return ExitCode::from(1);
        }
    };
    let out = a.out.clone().unwrap_or_else(|| runner::default_out(&model));
    let mut networks = Vec::new();
    for p in &a.network {
        match crate::io::network::load(p) {
            Ok(t) => {
                if t.scene_hash != model.scene.hash {
                    eprintln!(
                        "warning: {} was trained on another version of the scene (hash {}, this one {})",
                        p.display(),
                        t.scene_hash,
                        model.scene.hash
                    );
                }
                networks.push(t);
            }
            Err(e) => {
                eprintln!("error: cannot read the network {}: {e}", p.display());
                return ExitCode::from(2);
            }
        }
    }
    let seed = a.seed.unwrap_or(model.scene.seed);
    let opts = RunOptions {
        out: out.clone(),
        steps: a.steps,
        no_trajectory: a.no_trajectory,
        trajectory_every: a.trajectory_every,
        trajectory_formats: a
            .format
            .iter()
            .filter_map(|f| match f {
                Format::Xyz => Some(TrajectoryFormat::Xyz),
                Format::Dump => Some(TrajectoryFormat::Dump),
                Format::Vtu => Some(TrajectoryFormat::Vtu),
                Format::Csv | Format::Npy => None,
            })
            .fold(Vec::new(), |mut v, f| {
                if !v.contains(&f) {
                    v.push(f);
                }
                v
            }),
        signal_formats: a
            .format
            .iter()
            .filter_map(|f| match f {
                Format::Csv => Some(SignalFormat::Csv),
                Format::Npy => Some(SignalFormat::Npy),
                _ => None,
            })
            .fold(Vec::new(), |mut v, f| {
                if !v.contains(&f) {
                    v.push(f);
                }
                v
            }),
        networks,
        provenance: Some(crate::provenance::Provenance::of(&src, seed)),
    };
    if let Err(e) = crate::interrupt::install() {
        eprintln!("error: cannot catch SIGINT and SIGTERM: {e}");
        return ExitCode::from(2);
    }
    let threads = a.threads.unwrap_or(0);
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(crate::limit::WORKER_STACK)
        .build()
    {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot start {threads} threads: {e}");
            return ExitCode::from(2);
        }
    };
    let show = !a.quiet && std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
    let bar = show.then(|| {
        let b = indicatif::ProgressBar::new(opts.steps.unwrap_or(model.scene.steps));
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} {wide_bar} {pos}/{len} steps  {per_sec}  eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let result = pool.install(|| {
        runner::run(&model, &opts, |n, _| {
            if let Some(b) = &bar {
                b.set_position(n);
            }
        })
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    match result {
        Ok(s) => {
            if !a.quiet {
                println!(
                    "{}: {} steps, {:.1} s simulated in {:.2} s wall ({:.3e} particle-steps/s on {} thread{}); outputs in {}",
                    a.file.display(),
                    s.steps_done,
                    s.time,
                    s.wall_seconds,
                    s.particle_steps_per_second,
                    s.threads,
                    if s.threads == 1 { "" } else { "s" },
                    out.display()
                );
                for (name, fired, output) in &s.network_outputs {
                    match fired {
                        Some(step) => {
                            println!("  network {name} fired at step {step}: output {output:?}")
                        }
                        None => {
                            println!("  network {name} did not fire (its sensor was not complete)")
                        }
                    }
                }
                if let Some(o) = &s.outcome {
                    match &o.region {
                        Some(r) => println!(
                            "  outcome: the last frame of `{}` lies in region `{r}`",
                            o.sensor
                        ),
                        None => println!(
                            "  outcome: the last frame of `{}` lies in no region",
                            o.sensor
                        ),
                    }
                }
                if s.network_switches > 0 && s.network_outputs.is_empty() {
                    println!(
                        "  note: {} switch(es) wait for a network output and did not fire (networks are trained by `dmp ensemble`)",
                        s.network_switches
                    );
                }
            }
            ExitCode::SUCCESS
        }
        Err(failure) => {
            let (s, e) = *failure;
            let code = e.exit_code();
            match &e {
                RunError::Engine(_) => {
                    let report = miette::Report::msg(e.to_string()).wrap_err(format!(
                        "{}: the run stopped at step {} of {}; what it computed is in {}",
                        a.file.display(),
                        s.steps_done,
                        s.steps_planned,
                        out.display()
                    ));
                    eprintln!("{report:?}");
                }
                RunError::Interrupted { signal, .. } => eprintln!(
                    "{}: interrupted by {} at step {} of {}; what it computed is in {}",
                    a.file.display(),
                    crate::interrupt::name(*signal),
                    s.steps_done,
                    s.steps_planned,
                    out.display()
                ),
                RunError::Output(_) | RunError::Lock(_) => match &s.error {
                    // The summary says what else went wrong, if anything.
                    Some(all) if s.steps_done > 0 => {
                        eprintln!("error: {}: {all}", a.file.display())
                    }
                    _ => eprintln!("error: {}: {e}", a.file.display()),
                },
            }
            eprintln!("  help: {}", e.hint());
            ExitCode::from(code)
        }
    }
}
