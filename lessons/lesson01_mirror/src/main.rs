//! `cargo run --release -p lesson01_mirror -- --help` lists the flags and keys.

fn main() -> std::process::ExitCode {
    common::cli::main::<lesson01_mirror::Switches>()
}
