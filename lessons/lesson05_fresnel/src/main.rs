//! `cargo run --release -p lesson05_fresnel -- --help` lists the flags and keys.

fn main() -> std::process::ExitCode {
    common::cli::main::<lesson05_fresnel::Switches>()
}
