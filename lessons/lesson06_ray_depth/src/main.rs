//! `cargo run --release -p lesson06_ray_depth -- --help` lists the flags and keys.

fn main() -> std::process::ExitCode {
    common::cli::main::<lesson06_ray_depth::Switches>()
}
