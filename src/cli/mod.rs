//! The command-line interface. Thin: parse arguments, call the library,
//! print, and choose the exit code (0 valid, 1 scene errors, 2 usage or I/O).

mod bench;
mod check;
mod ensemble;
mod export;
mod import;
mod learn;
mod run;

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::diagnostics::Diagnostic;
use crate::model::{self, LoadError, SceneSource};

/// Deep multiphysics: check and run `.dmp` scenes.
#[derive(Debug, Parser)]
#[command(name = "dmp", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Parse and validate scenes; print a summary of each.
    Check {
        /// Scene files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Override a parameter: `--set k_cell=2e-15J` (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Print only errors.
        #[arg(long, short)]
        quiet: bool,
        /// Do not read the trained networks the scenes name (`trained "…"`).
        #[arg(long)]
        untrained: bool,
    },
    /// Run one realization of a scene and write its outputs.
    Run(run::RunArgs),
    /// Run a scene's experiment: many runs, train the network, report.
    Ensemble(ensemble::EnsembleArgs),
    /// Time the engine: particle-steps per second on the sorter and on soft-disk gases.
    Bench(bench::BenchArgs),
    /// Write a scene from another tool's input: `dmp import lammps DATA --input IN --out SCENE.dmp`.
    Import(import::ImportArgs),
    /// Write a scene as another tool's input: `dmp export lammps SCENE --out DIR`.
    Export(export::ExportArgs),
    /// Print the typed model of a scene as JSON.
    Model {
        /// Scene file.
        file: PathBuf,
        /// Override a parameter (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Seed (default: the scene's).
        #[arg(long)]
        seed: Option<u64>,
        /// Build run `I` (distributions sampled) instead of the nominal model.
        #[arg(long)]
        run_index: Option<u64>,
        /// Build for this population of the scene's experiment.
        #[arg(long)]
        population: Option<String>,
    },
}

/// Entry point of the binary: the arguments are read here, and the command
/// runs on a thread of [`crate::limit::WORKER_STACK`] bytes of stack, as
/// the run and ensemble workers do, not on the main thread (whose stack the
/// system sets, 8 MiB here): checking and building recurse through nested
/// selections and brackets, and the deepest input within the limits needs
/// more than that.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let worker = std::thread::Builder::new()
        .name("dmp".into())
        .stack_size(crate::limit::WORKER_STACK)
        .spawn(move || command(cli));
    match worker {
        Ok(w) => match w.join() {
            Ok(code) => code,
            // The panic has printed its message.
            Err(_) => ExitCode::from(101),
        },
        Err(e) => {
            eprintln!("error: cannot start the thread that runs the command: {e}");
            ExitCode::from(2)
        }
    }
}

fn command(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Check {
            files,
            set,
            quiet,
            untrained,
        } => check::run(&files, &set, quiet, untrained),
        Command::Run(args) => run::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Ensemble(args) => ensemble::run(args),
        Command::Export(args) => export::run(args),
        Command::Import(args) => import::run(args),
        Command::Model {
            file,
            set,
            seed,
            run_index,
            population,
        } => {
            let realization = model::Realization {
                seed,
                run_index,
                population,
            };
            match load(&file, &set) {
                Ok(src) => match src.build(&realization) {
                    Ok(m) => match serde_json::to_string_pretty(&m) {
                        Ok(json) => {
                            println!("{json}");
                            ExitCode::SUCCESS
                        }
                        Err(e) => {
                            eprintln!("error: cannot write the model as JSON: {e}");
                            ExitCode::from(2)
                        }
                    },
                    Err(diags) => {
                        report(&src, &diags);
                        ExitCode::from(1)
                    }
                },
                Err(code) => code,
            }
        }
    }
}

/// A parser for a count option in `lo..=hi` (see [`crate::limit`]): a value
/// outside is refused by clap with the range named, exit code 2.
fn count(lo: u64, hi: usize) -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(lo..=hi as u64)
}

/// Split `NAME=VALUE` arguments.
fn parse_sets(set: &[String]) -> Result<Vec<(String, String)>, String> {
    set.iter()
        .map(|s| match s.split_once('=') {
            Some((n, v)) if !n.trim().is_empty() => {
                Ok((n.trim().to_string(), v.trim().to_string()))
            }
            _ => Err(format!(
                "`--set {s}`: expected NAME=VALUE, e.g. `--set k_cell=2e-15J`"
            )),
        })
        .collect()
}

/// Load a scene and apply `--set`; on failure, print why and give the exit code.
fn load(file: &std::path::Path, set: &[String]) -> Result<SceneSource, ExitCode> {
    let sets = parse_sets(set).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })?;
    let mut src = match model::load(file) {
        Ok(s) => s,
        Err(LoadError::Io(path, e)) => {
            eprintln!("error: cannot read {}: {e}", path.display());
            return Err(ExitCode::from(2));
        }
        Err(LoadError::Invalid(src, diags)) => {
            report(&src, &diags);
            return Err(ExitCode::from(1));
        }
    };
    if let Err(diags) = src.set_overrides(&sets) {
        report(&src, &diags);
        return Err(ExitCode::from(1));
    }
    Ok(src)
}

/// Print diagnostics: fancy on a terminal, plain lines otherwise.
fn report(src: &SceneSource, diags: &[Diagnostic]) {
    let color = std::io::stderr().is_terminal();
    eprint!("{}", src.sources.render(diags, color));
    let n = diags.len();
    eprintln!("{n} error{}", if n == 1 { "" } else { "s" });
}
