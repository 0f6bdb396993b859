//! The plumbing of lesson 02's switches: reading numbers from the command line, the steps
//! the E key takes, and how an offset method is written.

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

/// The epsilons the `E` key steps through, smallest first; after the largest comes 0.
const EPSILON_STEPS: [f32; 7] = [1.0e-6, 1.0e-5, 1.0e-4, 1.0e-3, 1.0e-2, 1.0e-1, 0.0];

/// The next epsilon up (or down, with Shift) in [`EPSILON_STEPS`], wrapping around.
pub fn step_epsilon(epsilon: f32, down: bool) -> f32 {
    let n = EPSILON_STEPS.len();
    // The step nearest the current value (by ratio; 0 is its own step).
    let current = EPSILON_STEPS
        .iter()
        .position(|&e| e == epsilon)
        .or_else(|| {
            (epsilon > 0.0).then(|| {
                let log = epsilon.log10().round();
                ((log + 6.0).clamp(0.0, 5.0)) as usize
            })
        })
        .unwrap_or(n - 1);
    let next = if down {
        (current + n - 1) % n
    } else {
        (current + 1) % n
    };
    EPSILON_STEPS[next]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn epsilon_key_steps_by_ten_and_wraps_through_zero() {
        assert_eq!(step_epsilon(1.0e-3, false), 1.0e-2);
        assert_eq!(step_epsilon(1.0e-1, false), 0.0);
        assert_eq!(step_epsilon(0.0, false), 1.0e-6);
        assert_eq!(step_epsilon(1.0e-6, true), 0.0);
        assert_eq!(step_epsilon(0.0, true), 1.0e-1);
        assert_eq!(step_epsilon(3.0e-3, false), 1.0e-2);
    }
}
