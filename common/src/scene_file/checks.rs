//! Checks of single values read from a scene file, each returning the value as the renderer
//! wants it (`f32`) or saying what was expected.
//!
//! Numbers are read as `f64` and checked before they become `f32`, so that a value `f32`
//! cannot hold is refused with its own words instead of turning into `inf` or `0`.

use std::fmt;
use std::ops::Range;

use glam::{DVec3, Vec3};
use serde::de::{self, Deserialize, Deserializer, IgnoredAny, SeqAccess, Visitor};
use toml::Spanned;

/// The largest coordinate, radius or size a scene may use. Intersection tests square lengths,
/// and an `f32` holds at most 3.4e38.
pub const MAX_LENGTH: f64 = 1.0e18;
/// The smallest radius or size; its square is still a normal `f32` (above 1.2e-38).
pub const MIN_LENGTH: f64 = 1.0e-18;
/// The largest colour channel of a light or the background.
pub const MAX_RADIANCE: f64 = 1.0e18;

/// The smallest camera `vfov`, in degrees. The camera works in `f32`: half the field of view
/// in radians goes through `tan`, and below about 1.4e-36 degrees that is no longer a normal
/// `f32` (1.2e-38), and soon 0, so that every pixel would see along the same ray.
pub const MIN_VFOV: f64 = 1.0e-35;

/// Three numbers as written in a scene file, `[x, y, z]`: a position, a direction or a colour.
///
/// Read by hand because serde's `[f64; 3]`, under `toml`, takes the first three elements and
/// ignores any after them, so `[1, 2, 3, 4]` would load as `[1, 2, 3]`. Here an array of any
/// other length is refused, too long as too short, with the same words: "invalid length N,
/// expected an array of length 3 (3 numbers)".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triple(pub [f64; 3]);

impl<'de> Deserialize<'de> for Triple {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_seq(TripleVisitor)
    }
}

struct TripleVisitor;

impl<'de> Visitor<'de> for TripleVisitor {
    type Value = Triple;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an array of length 3 (3 numbers)")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Triple, A::Error> {
        let mut numbers = [0.0; 3];
        for (read, number) in numbers.iter_mut().enumerate() {
            *number = seq
                .next_element()?
                .ok_or_else(|| de::Error::invalid_length(read, &self))?;
        }
        // Count what follows, whatever it is, to say how long the array is.
        let mut length = 3;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            length += 1;
        }
        if length != 3 {
            return Err(de::Error::invalid_length(length, &self));
        }
        Ok(Triple(numbers))
    }
}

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

/// True when `written`, a TOML number as the file writes it, is exactly a whole number: no
/// digit but 0 after the point once the exponent has moved it (`12.0`, `1.5e1`, `-3`, `1_000`),
/// whatever the `f64` it reads as (`1000.0000000000001` reads as 1000). Hex, octal and binary
/// integers are whole.
pub fn written_whole(written: &str) -> bool {
    let text: String = written
        .trim_start_matches(['+', '-'])
        .chars()
        .filter(|&c| c != '_')
        .collect();
    if text.starts_with("0x") || text.starts_with("0o") || text.starts_with("0b") {
        return true;
    }
    let (mantissa, exponent) = match text.split_once(['e', 'E']) {
        Some((mantissa, exponent)) => match exponent.parse::<i64>() {
            Ok(exponent) => (mantissa, exponent),
            Err(_) => return false,
        },
        None => (text.as_str(), 0),
    };
    let (whole_part, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits: Vec<char> = whole_part.chars().chain(fraction.chars()).collect();
    if digits.is_empty() || !digits.iter().all(char::is_ascii_digit) {
        return false;
    }
    // Where the point stands among the digits once the exponent has moved it: every digit
    // after it must be 0.
    let point = (whole_part.len() as i64).saturating_add(exponent).max(0);
    let after = usize::try_from(point)
        .unwrap_or(usize::MAX)
        .min(digits.len());
    digits[after..].iter().all(|&c| c == '0')
}

/// Three numbers as written in a scene file.
pub fn triple(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", number(v[0]), number(v[1]), number(v[2]))
}

/// A position: three finite numbers within ±[`MAX_LENGTH`].
pub fn point(value: &Spanned<Triple>, what: &str) -> Checked<Vec3> {
    let v = value.get_ref().0;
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
///
/// Any finite, non-zero triple is a direction, however long or short: `[0, 1e300, 0]` and
/// `[0, 1e-200, 0]` both mean +Y. Squaring such components overflows or underflows even in
/// `f64` (`normalize` of them gives zero), so the triple is first divided by its largest
/// component's magnitude, which is exact enough (one rounding per component) and leaves
/// components in [-1, 1] with one of them ±1: a length in [1, √3], which `normalize` handles.
pub fn direction(value: &Spanned<Triple>, what: &str) -> Checked<Vec3> {
    let v = DVec3::from(value.get_ref().0);
    let largest = v.abs().max_element();
    if v.is_finite() && largest > 0.0 {
        Ok((v / largest).normalize().as_vec3())
    } else {
        invalid(
            value.span(),
            format!(
                "{what} must be a direction: three finite numbers, not all zero, found {}",
                triple(value.get_ref().0)
            ),
        )
    }
}

/// An RGB triple with every channel in `[0, max]`.
pub fn color(value: &Spanned<Triple>, what: &str, max: f64) -> Checked<Vec3> {
    let v = value.get_ref().0;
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

    #[test]
    fn a_number_is_whole_as_written_not_as_rounded() {
        for whole in [
            "0", "-3", "+12", "12.0", "1_000", "1.5e1", "15E0", "1e3", "0x10", "0o17", "0b101",
            "0.0e-5", "150e-1",
        ] {
            assert!(written_whole(whole), "{whole}");
        }
        for not in [
            "1.5",
            "1000.0000000000001",
            "1.25e1",
            "15e-1",
            "5e-1",
            "nan",
            "inf",
            "1e",
        ] {
            assert!(!written_whole(not), "{not}");
        }
    }
}
