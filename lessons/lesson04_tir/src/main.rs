//! `cargo run --release -p lesson04_tir -- --help` lists the flags and keys.

fn main() -> std::process::ExitCode {
    common::cli::main::<lesson04_tir::Switches>()
}
