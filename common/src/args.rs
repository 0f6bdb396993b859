//! The flags every lesson shares.

use std::path::PathBuf;

use crate::render::MAX_RAYS;
use crate::switch::number_in;

/// Flags shared by every lesson.
#[derive(clap::Args, Clone, Debug)]
pub struct CommonArgs {
    /// Scene file to render (TOML, see scenes/README.md) [default: the lesson's own scene]
    #[arg(long, value_name = "PATH")]
    pub scene: Option<PathBuf>,
    /// Image width in pixels
    #[arg(long, default_value_t = 960, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub width: u32,
    /// Image height in pixels
    #[arg(long, default_value_t = 540, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub height: u32,
    /// Samples per pixel (stratified, fixed seed: the same image every run)
    #[arg(long, default_value_t = 1, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub spp: u32,
    /// Render threads [default: one per core]
    #[arg(long, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
    /// Write the image here (.png: sRGB, 8-bit; .exr: linear radiance) and open no window
    /// [default: out/<lesson>.png]
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Render once to a file even when a display is available
    #[arg(long)]
    pub no_window: bool,
    /// Print one line of JSON on stdout when done: ray counts, time, rays per second
    #[arg(long)]
    pub stats: bool,
    /// Refuse a render estimated (from a sample of its pixels) to cast more rays than this
    #[arg(long, value_name = "RAYS", default_value_t = MAX_RAYS,
          value_parser = number_in(1.0f64, 1.0e30))]
    pub max_rays: f64,
    /// Paint pixels where a ray hit its own surface (acne) in magenta (window and PNG; an EXR
    /// keeps the radiance)
    #[arg(long)]
    pub show_acne: bool,
    /// Render twice, as the command line says (A) and with these switches on top (B), e.g.
    /// --compare "--fresnel schlick"; write A, B and their heat-map side by side to --out (a
    /// .png) [default: out/<lesson>_compare.png] and print one line of JSON: mean_abs,
    /// max_abs, max_levels, frac_differ
    #[arg(long, value_name = "SWITCHES", allow_hyphen_values = true)]
    pub compare: Option<String>,
    /// Print the ray tree of pixel X,Y (column X and row Y, from 0,0 at the top left, of the
    /// image the other flags describe), one ray a line: what each ray met, the weight it
    /// carries to the pixel, what it brought back and what that adds; renders no image
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel,
          conflicts_with_all = ["compare", "stats", "out"])]
    pub explain: Option<(u32, u32)>,
    /// With --explain: print one JSON object instead of the indented tree
    #[arg(long, requires = "explain")]
    pub json: bool,
    /// No progress: no bar on the terminal, no progress lines for long renders
    #[arg(long)]
    pub quiet: bool,
    /// The size of the window's words, as a multiple of the size that reads from the back
    /// of a room (capital letters 2.5 % of the window's height)
    #[arg(long, value_name = "FACTOR", default_value_t = 1.0,
          value_parser = number_in(0.5f32, 4.0))]
    pub ui_scale: f32,
}

/// A pixel as `X,Y`: two whole numbers from 0, a comma between them.
fn parse_pixel(text: &str) -> Result<(u32, u32), String> {
    let expected =
        || format!("expected X,Y: a column and a row from 0, as in 480,270; got {text:?}");
    let (x, y) = text.split_once(',').ok_or_else(expected)?;
    match (x.trim().parse(), y.trim().parse()) {
        (Ok(x), Ok(y)) => Ok((x, y)),
        _ => Err(expected()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn max_rays_is_a_finite_count_of_at_least_one() {
        let parse = number_in(1.0f64, 1.0e30);
        assert_eq!(parse("1e10"), Ok(1e10));
        assert_eq!(parse(" 1 "), Ok(1.0));
        for bad in ["0", "0.5", "-3", "inf", "NaN", "many", "1e999"] {
            assert!(parse(bad).is_err(), "{bad}");
        }
        assert_eq!(
            parse("0").unwrap_err(),
            "expected a number from 1 to 1e30, found \"0\""
        );
    }
}
