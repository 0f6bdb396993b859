//! `cargo run --release -p lesson02_epsilon -- --help` lists the flags and keys.

fn main() -> std::process::ExitCode {
    common::cli::main::<lesson02_epsilon::Switches>()
}
