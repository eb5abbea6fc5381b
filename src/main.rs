//! The `vibrobed` command line: parses arguments and hands over to `vibrobed::cli`.

use clap::Parser;

fn main() -> std::process::ExitCode {
    vibrobed::cli::main(vibrobed::cli::Cli::parse())
}
