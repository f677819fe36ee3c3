//! The `vantage` command: see `vantage --help`.

mod cli;

fn main() -> std::process::ExitCode {
    cli::run()
}
