//! `cargo run --release -p lesson03_snell -- --help` lists the flags and keys.

fn main() -> std::process::ExitCode {
    common::cli::main::<lesson03_snell::Switches>()
}
