//! `dmp man`: the manual pages, from the same definitions as `--help`.

use std::path::Path;
use std::process::ExitCode;

use clap::CommandFactory;

/// Write `dmp.1` and `dmp-COMMAND.1` into `out`, or `dmp.1` to standard
/// output.
pub fn run(out: Option<&Path>) -> ExitCode {
    let cmd = super::Cli::command();
    let Some(dir) = out else {
        let mut page = Vec::new();
        if let Err(e) = clap_mangen::Man::new(cmd).render(&mut page) {
            eprintln!("error: cannot write the manual page: {e}");
            return ExitCode::from(2);
        }
        use std::io::Write;
        return match std::io::stdout().write_all(&page) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: cannot write the manual page: {e}");
                ExitCode::from(2)
            }
        };
    };
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("error: cannot make {}: {e}", dir.display());
        return ExitCode::from(2);
    }
    let mut pages = vec![("dmp".to_string(), cmd.clone())];
    for sub in cmd.get_subcommands() {
        let name = format!("dmp-{}", sub.get_name());
        pages.push((name.clone(), sub.clone().name(name)));
    }
    for (name, page) in pages {
        let mut bytes = Vec::new();
        let path = dir.join(format!("{name}.1"));
        let written = clap_mangen::Man::new(page)
            .render(&mut bytes)
            .and_then(|_| crate::io::atomic::write(&path, &bytes));
        if let Err(e) = written {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(2);
        }
        println!("{}", path.display());
    }
    ExitCode::SUCCESS
}
