//! The `dmp` command.

fn main() -> std::process::ExitCode {
    dmp::cli::main()
}
