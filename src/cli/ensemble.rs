//! `dmp ensemble`: run a scene's experiment, train its network, report.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::experiment::{self, EnsembleOptions};

/// Arguments of `dmp ensemble`.
#[derive(Debug, clap::Args)]
pub struct EnsembleArgs {
    /// Scene file with an `experiment`.
    file: PathBuf,
    /// Runs in all (default: the experiment's; at most 1e7); train and
    /// validate keep their proportions. For an experiment with a `reward`,
    /// the training episodes (0: evaluate the untrained policy and the
    /// baselines only).
    #[arg(long, value_parser = super::count(0, crate::limit::MAX_RUNS))]
    runs: Option<usize>,
    /// Simulations at once (default: all cores; at most 1024).
    #[arg(long, value_parser = super::count(1, crate::limit::MAX_THREADS))]
    jobs: Option<usize>,
    /// Output folder (default: out/<scene>/<experiment>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Seed (default: the scene's).
    #[arg(long)]
    seed: Option<u64>,
    /// Keep the runs already finished in the output folder.
    #[arg(long)]
    resume: bool,
    /// Override a parameter (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Evaluation episodes per controller, for an experiment with a
    /// `reward` (default: its `evaluate`).
    #[arg(long, value_parser = super::count(0, crate::limit::MAX_RUNS))]
    evaluate: Option<usize>,
    /// Draw no figures.
    #[arg(long)]
    no_figures: bool,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
    /// Measure the scale model across MPI ranks instead of running the
    /// ensemble: this many runs (or episodes) of each kind, one at a time,
    /// and rank 0's own work per record; the table goes to stdout and to
    /// OUT/scaling.md, the numbers to OUT/scaling.json.
    #[arg(long, value_name = "RUNS", value_parser = super::count(1, 1000))]
    measure_scaling: Option<usize>,
}

/// The network between ranks the scale model assumes, bytes/s (10 GbE).
const BANDWIDTH: f64 = 1.25e9;

/// Run `dmp ensemble`: alone, or as one rank of an MPI job (rank 0 runs
/// the experiment, the others serve it).
pub fn run(a: EnsembleArgs) -> ExitCode {
    let job = match super::launch::Job::join() {
        Ok(j) => j,
        Err(why) => {
            eprintln!("error: {why}");
            return ExitCode::from(2);
        }
    };
    let link = job.link();
    if let Some(l) = link.as_ref().filter(|l| l.rank() != 0) {
        return serve(&a, l.as_ref());
    }
    // However rank 0 ends, the other ranks are told to.
    let release = super::launch::Release(link.clone());
    let src = match super::load(&a.file, &a.set) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let nominal = match src.nominal() {
        Ok(m) => m,
        Err(d) => {
            super::report(&src, &d);
            return ExitCode::from(1);
        }
    };
    let learns = nominal.experiments.is_empty() && !nominal.learning.is_empty();
    let name = nominal
        .experiments
        .first()
        .map(|e| e.name.clone())
        .or_else(|| nominal.learning.first().map(|l| l.name.clone()))
        .unwrap_or_else(|| "experiment".to_string());
    // Zero training episodes evaluate a policy; a supervised ensemble has
    // nothing to do without runs: a usage error, as clap's ranges are.
    if !learns && a.runs == Some(0) {
        eprintln!(
            "error: invalid value '0' for '--runs <RUNS>': an experiment without a `reward` makes 1..={} runs",
            crate::limit::MAX_RUNS
        );
        return ExitCode::from(2);
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(&nominal.scene.output).join(&name));
    let opts = EnsembleOptions {
        runs: a.runs,
        out: out.clone(),
        seed: a.seed,
        resume: a.resume,
        figures: !a.no_figures,
        evaluate: a.evaluate,
        command: crate::provenance::recorded_command(std::env::args()),
        ranks: link,
    };
    if let Err(e) = crate::interrupt::install() {
        eprintln!("error: cannot catch SIGINT and SIGTERM: {e}");
        return ExitCode::from(2);
    }
    if let Some(sample) = a.measure_scaling {
        return measure_scaling(&src, &opts, sample);
    }
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(a.jobs.unwrap_or(0))
        .stack_size(crate::limit::WORKER_STACK)
        .build()
    {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot start the worker threads: {e}");
            return ExitCode::from(2);
        }
    };
    let show = !a.quiet && std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
    let bar = show.then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template(if learns {
                "{spinner} {wide_bar} {pos}/{len} episodes  eta {eta}"
            } else {
                "{spinner} {wide_bar} {pos}/{len} runs  eta {eta}"
            })
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    if learns {
        let result = pool.install(|| {
            experiment::learning::run(&src, &opts, |done, total| {
                if let Some(b) = &bar {
                    b.set_length(total as u64);
                    b.set_position(done as u64);
                }
            })
        });
        drop(release);
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        let result = result.and_then(|mut l| {
            if opts.figures {
                l.figures = crate::figures::draw_learning(&src, &opts, &l)?;
            }
            Ok(l)
        });
        return super::learn::finish(result, &out, a.quiet);
    }
    let result = pool.install(|| {
        experiment::run(&src, &opts, |done, total| {
            if let Some(b) = &bar {
                b.set_length(total as u64);
                b.set_position(done as u64);
            }
        })
    });
    drop(release);
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    // The figures replay runs through the experiment, so they are drawn
    // here, after it.
    let result = result.and_then(|mut e| {
        if opts.figures {
            let start = std::time::Instant::now();
            e.figures = crate::figures::draw(&src, &opts, &e)?;
            e.timing.figures = start.elapsed().as_secs_f64();
            e.timing.total += e.timing.figures;
            experiment::write_timing(&opts, &e.timing)?;
        }
        Ok(e)
    });
    match result {
        Ok(e) => {
            if let Some(note) = e.resumed.as_ref().and_then(|r| r.note()) {
                eprintln!("warning: {note}");
            }
            // Quiet means quiet: the report is in OUT/results.md.
            if a.quiet {
                return ExitCode::SUCCESS;
            }
            print!("{}", experiment::markdown(&e.report));
            let t = &e.timing;
            println!(
                "\n{} runs simulated in {:.1} s on {} thread{}: training runs {:.1} s, then training {:.2} s more (the trainer worked {:.2} s in all, in {} stage{}), validation runs {:.1} s, figures {:.1} s",
                t.simulated,
                t.total,
                t.threads,
                if t.threads == 1 { "" } else { "s" },
                t.training_runs,
                t.training_tail,
                t.training,
                t.stages.len(),
                if t.stages.len() == 1 { "" } else { "s" },
                t.validation_runs,
                t.figures
            );
            for f in &e.figures {
                println!("  figure {}", f.display());
            }
            println!("results in {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            let log = out.join("runs.jsonl");
            match &e {
                experiment::EnsembleError::Run { .. } | experiment::EnsembleError::Io(_) => {
                    eprintln!(
                        "  help: finished runs are kept in {}; run again with --resume",
                        log.display()
                    )
                }
                experiment::EnsembleError::Interrupted { .. } => eprintln!(
                    "  help: the runs finished before the interruption are kept in {}; run again with --resume",
                    log.display()
                ),
                _ => {}
            }
            ExitCode::from(e.exit_code())
        }
    }
}

/// A rank other than 0: serve rank 0 until it says the job is over, with
/// `--jobs` threads (all cores by default). Nothing is printed or written
/// here: rank 0 reports every error, this rank's included.
fn serve(a: &EnsembleArgs, link: &dyn crate::cluster::Link) -> ExitCode {
    // A signal ends the runs in hand as interrupted (rank 0 hears of it);
    // the rank itself ends when rank 0 says so, so that rank 0 can still
    // write its summary.
    let _ = crate::interrupt::install();
    let threads = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let src = super::try_load(&a.file, &a.set).map_err(|u| match u {
        super::Unloaded::Usage(why) => why,
        super::Unloaded::Invalid(src, diags) => src.sources.render(&diags, false),
    });
    experiment::ranks::serve(src.as_ref().map_err(String::clone), link, threads);
    ExitCode::SUCCESS
}

/// `dmp ensemble FILE --measure-scaling K`: the scale model's numbers.
fn measure_scaling(
    src: &crate::model::SceneSource,
    opts: &EnsembleOptions,
    sample: usize,
) -> ExitCode {
    let measured = experiment::scaling::measure(src, opts, sample).and_then(|s| {
        let md = experiment::scaling::markdown(&s, &[1, 10, 100, 1000], BANDWIDTH);
        let json = serde_json::to_vec_pretty(&s).map_err(std::io::Error::other)?;
        crate::io::atomic::write(&opts.out.join("scaling.json"), &json)?;
        crate::io::atomic::write(&opts.out.join("scaling.md"), md.as_bytes())?;
        Ok(md)
    });
    match measured {
        Ok(md) => {
            print!("{md}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
