//! `dmp ensemble` on an experiment with a `reward`: what it prints when
//! the policy has learnt, or why it stopped.

use std::path::Path;
use std::process::ExitCode;

use crate::experiment::learning::{report, Learned};
use crate::experiment::EnsembleError;

/// Print the report of a reinforcement-learning experiment (not when
/// `quiet`), or its error.
pub fn finish(result: Result<Learned, EnsembleError>, out: &Path, quiet: bool) -> ExitCode {
    match result {
        Ok(l) => {
            if let Some(note) = l.resumed.as_ref().and_then(|r| r.note()) {
                eprintln!("warning: {}", note.replace("runs.jsonl", "episodes.jsonl"));
            }
            // Quiet means quiet: the report is in OUT/results.md.
            if quiet {
                return ExitCode::SUCCESS;
            }
            print!("{}", report::markdown(&l.report));
            println!(
                "\n{} episodes simulated in {:.1} s on {} thread{} (training {:.1} s, evaluation {:.1} s)",
                l.simulated,
                l.seconds,
                l.threads,
                if l.threads == 1 { "" } else { "s" },
                l.training_seconds,
                l.seconds - l.training_seconds
            );
            for f in &l.figures {
                println!("  figure {}", f.display());
            }
            println!("results in {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            let log = out.join("episodes.jsonl");
            if matches!(
                e,
                EnsembleError::Run { .. }
                    | EnsembleError::Io(_)
                    | EnsembleError::Interrupted { .. }
            ) {
                eprintln!(
                    "  help: the episodes finished are kept in {}; run again with --resume",
                    log.display()
                );
            }
            ExitCode::from(e.exit_code())
        }
    }
}
