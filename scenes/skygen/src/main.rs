//! Writes the workbook's sky environment map (see `skygen::sky_radiance`):
//!
//! ```text
//! cargo run --release -p skygen -- scenes/envmaps/sky.hdr
//! ```
//!
//! The extension picks the format: `.exr` or `.hdr` (linear), `.png` (sRGB, clipped at 1).

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let (Some(path), None) = (args.next(), args.next()) else {
        common::note!("usage: skygen PATH.exr|PATH.hdr|PATH.png");
        return ExitCode::from(2);
    };
    match skygen::make_envmap(&PathBuf::from(path)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            common::note!("error: {err:#}");
            ExitCode::from(common::cli::exit_code(&err))
        }
    }
}
