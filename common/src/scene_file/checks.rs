//! Checks of single values read from a scene file, each returning the value as the renderer
//! wants it (`f32`) or saying what was expected.
//!
//! Numbers are read as `f64` and checked before they become `f32`, so that a value `f32`
//! cannot hold is refused with its own words instead of turning into `inf` or `0`.

use std::ops::Range;

use glam::{DVec3, Vec3};
use toml::Spanned;

/// The largest coordinate, radius or size a scene may use. Intersection tests square lengths,
/// and an `f32` holds at most 3.4e38.
pub const MAX_LENGTH: f64 = 1.0e18;
/// The smallest radius or size; its square is still a normal `f32` (above 1.2e-38).
pub const MIN_LENGTH: f64 = 1.0e-18;
/// The largest colour channel of a light or the background.
pub const MAX_RADIANCE: f64 = 1.0e18;

/// A value that failed a check, and where it was written.
pub struct Invalid {
    pub span: Range<usize>,
    pub message: String,
}

pub type Checked<T> = Result<T, Invalid>;

pub fn invalid<T>(span: Range<usize>, message: String) -> Checked<T> {
    Err(Invalid { span, message })
}

/// A number as people write it: plain when moderate, in exponent form when huge or tiny.
pub fn number(v: f64) -> String {
    if v != 0.0 && !(1.0e-4..1.0e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Three numbers as written in a scene file.
pub fn triple(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", number(v[0]), number(v[1]), number(v[2]))
}

/// A position: three finite numbers within ±[`MAX_LENGTH`].
pub fn point(value: &Spanned<[f64; 3]>, what: &str) -> Checked<Vec3> {
    let v = *value.get_ref();
    if v.iter().all(|c| c.abs() <= MAX_LENGTH) {
        Ok(DVec3::from(v).as_vec3())
    } else {
        invalid(
            value.span(),
            format!(
                "{what} must be three numbers within ±{}, found {}",
                number(MAX_LENGTH),
                triple(v)
            ),
        )
    }
}

/// A direction: three finite numbers, not all zero; returned unit length.
pub fn direction(value: &Spanned<[f64; 3]>, what: &str) -> Checked<Vec3> {
    let v = DVec3::from(*value.get_ref());
    // Normalised in f64, where no length a scene file can hold overflows or underflows.
    let unit = v.normalize_or_zero();
    if v.is_finite() && unit != DVec3::ZERO {
        Ok(unit.as_vec3())
    } else {
        invalid(
            value.span(),
            format!(
                "{what} must be a direction: three finite numbers, not all zero, found {}",
                triple(*value.get_ref())
            ),
        )
    }
}

/// An RGB triple with every channel in `[0, max]`.
pub fn color(value: &Spanned<[f64; 3]>, what: &str, max: f64) -> Checked<Vec3> {
    let v = *value.get_ref();
    if v.iter().all(|c| (0.0..=max).contains(c)) {
        Ok(DVec3::from(v).as_vec3())
    } else {
        invalid(
            value.span(),
            format!(
                "{what} must be an RGB colour with channels in [0, {}], found {}",
                number(max),
                triple(v)
            ),
        )
    }
}

/// A length (radius, size): a number in [[`MIN_LENGTH`], [`MAX_LENGTH`]].
pub fn length(value: &Spanned<f64>, what: &str) -> Checked<f32> {
    let v = *value.get_ref();
    if (MIN_LENGTH..=MAX_LENGTH).contains(&v) {
        Ok(v as f32)
    } else {
        invalid(
            value.span(),
            format!(
                "{what} must be a number from {} to {}, found {}",
                number(MIN_LENGTH),
                number(MAX_LENGTH),
                number(v)
            ),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_naturally() {
        assert_eq!(number(0.0), "0");
        assert_eq!(number(-2.5), "-2.5");
        assert_eq!(number(1.0e39), "1e39");
        assert_eq!(number(1.0e-50), "1e-50");
        assert_eq!(triple([1.0, f64::NAN, f64::INFINITY]), "[1, NaN, inf]");
    }
}
