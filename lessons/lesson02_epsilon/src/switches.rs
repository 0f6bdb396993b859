//! The plumbing of lesson 02's switches: reading numbers from the command line, and how an
//! offset method is written.

use crate::Offset;

impl std::fmt::Display for Offset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Offset::Fixed => "fixed",
            Offset::Scaled => "scaled",
            Offset::Ulps => "ulps",
        })
    }
}

/// `--epsilon`: a finite number >= 0.
pub fn non_negative(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        Ok(v) if v >= 0.0 && v.is_finite() => Ok(v),
        _ => Err(format!("expected a finite number >= 0, found {text:?}")),
    }
}

/// `--scale`: a factor from 1e-6 to 1e6, which keeps the default scene well inside the
/// range where `f32` squares of its lengths are finite.
pub fn scale_factor(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        Ok(v) if (1.0e-6..=1.0e6).contains(&v) => Ok(v),
        _ => Err(format!("expected a number in [1e-6, 1e6], found {text:?}")),
    }
}
