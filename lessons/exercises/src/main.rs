//! `cargo run --release -p exercises -- check [NN]` checks your exercises; `watch` reruns on save.

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    exercises::cli::main(&args)
}
