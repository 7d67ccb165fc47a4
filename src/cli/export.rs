//! `dmp export lammps`: write a scene as a LAMMPS data file and input script.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::interop::lammps::export;
use crate::model::Realization;

/// Arguments of `dmp export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    #[command(subcommand)]
    to: To,
}

#[derive(Debug, clap::Subcommand)]
enum To {
    /// Write DIR/data.lammps and DIR/in.lammps (units si); `lmp -in
    /// in.lammps` in DIR runs the scene and dumps the state at step 0 and
    /// after the last step.
    Lammps {
        /// Scene file.
        file: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Run this many steps instead of the scene's (at most 1e12).
        #[arg(long, value_parser = clap::value_parser!(u64).range(0..=crate::limit::MAX_STEPS))]
        steps: Option<u64>,
        /// Override a parameter (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Build run `I` (distributions sampled) instead of the nominal model.
        #[arg(long)]
        run_index: Option<u64>,
        /// Seed (default: the scene's).
        #[arg(long)]
        seed: Option<u64>,
    },
}

/// Run `dmp export`.
pub fn run(a: ExportArgs) -> ExitCode {
    let To::Lammps {
        file,
        out,
        steps,
        set,
        run_index,
        seed,
    } = a.to;
    let src = match super::load(&file, &set) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let realization = Realization {
        seed,
        run_index,
        population: None,
    };
    let model = match src.build(&realization) {
        Ok(m) => m,
        Err(d) => {
            super::report(&src, &d);
            return ExitCode::from(1);
        }
    };
    let e = match export::export(&src, &model, steps) {
        Ok(e) => e,
        Err(d) => {
            super::report(&src, &d);
            eprintln!(
                "{}: not exported: LAMMPS cannot run the constructs above as dmp does",
                file.display()
            );
            return ExitCode::from(1);
        }
    };
    for (name, text) in [("data.lammps", &e.data), ("in.lammps", &e.input)] {
        let path = out.join(name);
        if let Err(err) = crate::io::atomic::write(&path, text.as_bytes()) {
            eprintln!("error: cannot write the export: {err}");
            return ExitCode::from(2);
        }
    }
    for n in &e.notes {
        eprintln!("note: {n}");
    }
    println!(
        "{}: {} particles as {} LAMMPS atom types; wrote {}/data.lammps and {}/in.lammps (run: cd {} && lmp -in in.lammps)",
        file.display(),
        model.particles.len(),
        e.types.iter().max().copied().unwrap_or(0),
        out.display(),
        out.display(),
        out.display()
    );
    ExitCode::SUCCESS
}
