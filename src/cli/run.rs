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
    /// A trained network (JSON) that drives the scene's `when` switches, in
    /// place of the file the scene names for that network (repeatable).
    #[arg(long, value_name = "FILE")]
    network: Vec<PathBuf>,
    /// Use no trained network, not even those the scene names
    /// (`trained "…"`): the switches that wait for one do not fire.
    #[arg(long, conflicts_with = "network")]
    untrained: bool,
    /// Write a checkpoint, `OUT/checkpoint.json`, every TIME of simulated
    /// time (with its unit: `--checkpoint-every 1ms`; rounded to whole
    /// steps), from which `--restart` continues the run.
    #[arg(long, value_name = "TIME")]
    checkpoint_every: Option<String>,
    /// Continue the run a checkpoint holds (the same scene, `--set`,
    /// `--seed`, `--run-index`, `--population` and networks), bit for bit as
    /// if it had not stopped; give `--steps` as the first run did.
    #[arg(long, value_name = "FILE")]
    restart: Option<PathBuf>,
    /// Print the run's summary (what `OUT/summary.json` holds) as JSON on
    /// standard output instead of the lines for people.
    #[arg(long)]
    json: bool,
    /// No progress bar or summary.
    #[arg(long, short)]
    quiet: bool,
}

/// What the networks decided and where the run ended, for a newcomer: each
/// network, the file it came from, when it fired and its output layer as
/// the switches' conditions name it; the switches it turned, those of one
/// condition on one line; the outcome region and the point that fell in it.
fn decisions(
    s: &runner::Summary,
    from: &[(String, String)],
    model: &crate::model::Model,
    untrained: bool,
) -> String {
    use std::fmt::Write as _;
    let mut t = String::new();
    let mut shown: Vec<&str> = Vec::new();
    for (name, fired, output) in &s.network_outputs {
        // The copies of an `each` network: the first stands for them all.
        let net = model.networks.iter().find(|n| &n.name == name);
        let family = net.map_or(name.as_str(), |n| n.family());
        if net.is_some_and(|n| n.agent.is_some()) {
            if shown.contains(&family) {
                continue;
            }
            shown.push(family);
            let copies = model
                .networks
                .iter()
                .filter(|n| n.family() == family)
                .count();
            let _ = writeln!(
                t,
                "  network {family}: {copies} copies, one on each agent; the first:"
            );
        }
        let file = from
            .iter()
            .find(|(n, _)| n == family)
            .map_or(String::new(), |(_, f)| format!(" ({f})"));
        let Some(step) = fired else {
            let _ = writeln!(
                t,
                "  network {name}{file} did not fire (its sensor was not complete)"
            );
            continue;
        };
        let out = match output.as_slice() {
            [y] => format!("{y:.4}"),
            ys => {
                let ys: Vec<String> = ys.iter().map(|y| format!("{y:.4}")).collect();
                format!("[{}]", ys.join(", "))
            }
        };
        let layer = model
            .networks
            .iter()
            .find(|n| &n.name == name)
            .and_then(|n| n.layers.last())
            .map_or("output".to_string(), |l| l.name.clone());
        let _ = writeln!(
            t,
            "  network {name}{file} fired at {} s (step {step}): {name}.{layer} = {out}",
            *step as f64 * model.scene.timestep
        );
        let mut turned: Vec<(bool, &str, Vec<&str>)> = Vec::new();
        for w in s.switches_fired.iter().filter(|w| &w.network == name) {
            let targets = w.targets.iter().map(String::as_str);
            match turned.last_mut() {
                Some((on, c, ts)) if *on == w.on && *c == w.condition => ts.extend(targets),
                _ => turned.push((w.on, &w.condition, targets.collect())),
            }
        }
        if turned.is_empty() {
            let _ = writeln!(t, "    no switch's condition held");
        }
        for (on, condition, targets) in turned {
            let _ = writeln!(
                t,
                "    switched {} {} (when {condition})",
                if on { "on" } else { "off" },
                targets.join(", "),
            );
        }
    }
    if let Some(o) = &s.outcome {
        let dim = model
            .sensors
            .iter()
            .find(|x| x.name == o.sensor)
            .map_or(crate::units::Dimension::NONE, |x| x.dimension);
        let point: Vec<String> = o
            .last_frame
            .iter()
            .map(|x| crate::units::format_quantity(*x, dim))
            .collect();
        let region = match &o.region {
            Some(r) => format!("region `{r}`"),
            None => "no region".to_string(),
        };
        let _ = writeln!(
            t,
            "  outcome: {region} (where the last frame of `{}`, ({}), lies)",
            o.sensor,
            point.join(", ")
        );
    }
    if s.network_switches > 0 && s.network_outputs.is_empty() {
        let why = if untrained {
            "--untrained"
        } else {
            "no trained network: the scene names no `trained` file; `dmp ensemble` trains one, `--network FILE` uses it"
        };
        let _ = writeln!(
            t,
            "  note: {} switch(es) wait for a network output and did not fire ({why})",
            s.network_switches
        );
    }
    t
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
    // The networks: those given with --network, then those the scene names
    // for its other networks (a file that cannot be used is an error at its
    // `trained` clause); none with --untrained.
    let mut networks = Vec::new();
    let mut from: Vec<(String, String)> = Vec::new();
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
                from.push((t.name.clone(), p.display().to_string()));
                networks.push(t);
            }
            Err(e) => {
                eprintln!("error: cannot read the network {}: {e}", p.display());
                return ExitCode::from(2);
            }
        }
    }
    if !a.untrained {
        let given: Vec<String> = networks.iter().map(|t| t.name.clone()).collect();
        match crate::io::network::scene_networks(&src, &model, &given) {
            Ok(named) => {
                for t in named {
                    let file = model
                        .networks
                        .iter()
                        .find(|n| n.family() == t.name)
                        .and_then(|n| n.trained.as_ref())
                        .map_or(String::new(), |f| f.shown.clone());
                    from.push((t.name.clone(), file));
                    networks.push(t);
                }
            }
            Err(d) => {
                super::report(&src, &d);
                return ExitCode::from(1);
            }
        }
    }
    let seed = a.seed.unwrap_or(model.scene.seed);
    let provenance = crate::provenance::Provenance::of(&src, seed);
    let checkpoint_every = match &a.checkpoint_every {
        Some(t) => match super::interval::steps_of(t, model.scene.timestep) {
            Ok(n) => Some(n),
            Err(e) => {
                eprintln!("error: --checkpoint-every {e}");
                return ExitCode::from(2);
            }
        },
        None => None,
    };
    // A checkpoint of another run is refused before anything is written.
    let restart = match &a.restart {
        Some(p) => match runner::Checkpoint::read(p).and_then(|c| {
            c.check(p, &provenance, &model)?;
            Ok(c)
        }) {
            Ok(c) => Some(Box::new(c)),
            Err(e) => {
                eprintln!("error: {e}");
                eprintln!("  help: restart with the scene, --set, --seed, --run-index and --population of the run that wrote it");
                return ExitCode::from(2);
            }
        },
        None => None,
    };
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
        provenance: Some(provenance),
        checkpoint_every,
        restart,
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
                "{spinner} {wide_bar} {pos}/{len} steps  {rate}  eta {eta}",
            )
            .map(|s| {
                // indicatif's own `per_sec` prints "2,628.5988/s".
                s.with_key(
                    "rate",
                    |st: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                        let _ = write!(w, "{:.0} steps/s", st.per_sec());
                    },
                )
            })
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
            if a.json {
                return match serde_json::to_string_pretty(&s) {
                    Ok(text) => {
                        println!("{text}");
                        ExitCode::SUCCESS
                    }
                    Err(e) => {
                        eprintln!("error: cannot write the summary as JSON: {e}");
                        ExitCode::from(2)
                    }
                };
            }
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
                if let Some(why) = &s.stopped_by {
                    println!(
                        "  stopped at {} (step {} of {}): `{why}` held",
                        crate::units::format_quantity(s.time, crate::units::Dimension::TIME),
                        s.steps_done,
                        s.steps_planned
                    );
                }
                print!("{}", decisions(&s, &from, &model, a.untrained));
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
                RunError::Checkpoint(_) => eprintln!("error: {}: {e}", a.file.display()),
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
