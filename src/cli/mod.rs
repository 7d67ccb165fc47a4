//! The command-line interface. Thin: parse arguments, call the library,
//! print, and choose the exit code (0 valid, 1 scene errors, 2 usage or I/O).

mod bench;
mod check;
mod ensemble;
mod export;
mod import;
mod interval;
mod launch;
mod learn;
mod man;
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
        /// Scene files (`-`: standard input, its imports relative to the
        /// working folder).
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
        /// Print one JSON document for scripts instead: per file its status
        /// and diagnostics (code, message, file, line, column, label, help).
        #[arg(long)]
        json: bool,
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
    /// Print a shell's completion script: `dmp completions bash > /etc/bash_completion.d/dmp`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Write the manual pages: `dmp.1` and one per command (to standard
    /// output, `dmp.1` alone, without `--out`).
    Man {
        /// Folder for `dmp.1`, `dmp-run.1`, … (`man -l DIR/dmp.1` reads one).
        #[arg(long)]
        out: Option<PathBuf>,
    },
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
    // Rust ignores SIGPIPE, so that printing into a closed pipe
    // (`dmp model s.dmp | head`) panics; a command-line tool ends quietly
    // there instead, as `cat` does.
    #[cfg(unix)]
    // SAFETY: restoring a signal's default disposition before any thread
    // starts touches no memory.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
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
            json,
        } => {
            if json {
                check::json(&files, &set, untrained)
            } else {
                check::run(&files, &set, quiet, untrained)
            }
        }
        Command::Run(args) => run::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Ensemble(args) => ensemble::run(args),
        Command::Export(args) => export::run(args),
        Command::Import(args) => import::run(args),
        Command::Completions { shell } => {
            use clap::CommandFactory;
            let mut cmd = Cli::command();
            clap_complete::generate(shell, &mut cmd, "dmp", &mut std::io::stdout());
            ExitCode::SUCCESS
        }
        Command::Man { out } => man::run(out.as_deref()),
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
    match try_load(file, set) {
        Ok(s) => Ok(s),
        Err(Unloaded::Usage(why)) => {
            eprintln!("error: {why}");
            Err(ExitCode::from(2))
        }
        Err(Unloaded::Invalid(src, diags)) => {
            report(&src, &diags);
            Err(ExitCode::from(1))
        }
    }
}

/// Why a scene did not load.
enum Unloaded {
    /// An argument or a file that cannot be used (exit 2).
    Usage(String),
    /// The scene has errors (exit 1).
    Invalid(Box<SceneSource>, Vec<Diagnostic>),
}

/// [`load`] without printing anything.
fn try_load(file: &std::path::Path, set: &[String]) -> Result<SceneSource, Unloaded> {
    let sets = parse_sets(set).map_err(Unloaded::Usage)?;
    let loaded = if file == std::path::Path::new("-") {
        stdin_scene().map_err(Unloaded::Usage)?
    } else {
        model::load(file)
    };
    let mut src = match loaded {
        Ok(s) => s,
        Err(LoadError::Io(path, e)) => {
            return Err(Unloaded::Usage(format!(
                "cannot read {}: {e}",
                path.display()
            )));
        }
        Err(LoadError::Invalid(src, diags)) => return Err(Unloaded::Invalid(src, diags)),
    };
    if let Err(diags) = src.set_overrides(&sets) {
        return Err(Unloaded::Invalid(Box::new(src), diags));
    }
    Ok(src)
}

/// A scene read from standard input (`-`), named `<stdin>` in messages;
/// its imports are found from the working folder. At most
/// [`crate::limit::MAX_SOURCE_BYTES`], as a file.
fn stdin_scene() -> Result<Result<SceneSource, LoadError>, String> {
    use std::io::Read;
    let mut text = String::new();
    let limit = crate::limit::MAX_SOURCE_BYTES;
    match std::io::stdin().take(limit + 1).read_to_string(&mut text) {
        Ok(n) if n as u64 > limit => {
            return Err(format!(
                "standard input holds more than {limit} bytes; a scene file is at most that"
            ));
        }
        Ok(_) => {}
        Err(e) => return Err(format!("cannot read standard input: {e}")),
    }
    Ok(model::load_str("<stdin>", &text).map_err(|b| LoadError::Invalid(Box::new(b.0), b.1)))
}

/// Print diagnostics: fancy on a terminal, plain lines otherwise.
fn report(src: &SceneSource, diags: &[Diagnostic]) {
    let color = std::io::stderr().is_terminal();
    eprint!("{}", src.sources.render(diags, color));
    let n = diags.len();
    eprintln!("{n} error{}", if n == 1 { "" } else { "s" });
}
