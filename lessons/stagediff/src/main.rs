//! `cargo run --release -p stagediff -- 03 04` diffs lesson 03's tracer against lesson 04's;
//! `--help` lists the flags.

fn main() -> std::process::ExitCode {
    stagediff::main()
}
