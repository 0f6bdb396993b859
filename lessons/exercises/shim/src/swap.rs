//! Which of the student's functions the swapped tracers call, and how often they did.
//!
//! One process-wide set: the checker switches on only exercises whose checks passed, renders,
//! and reads back how many calls each one answered, to say whether the render used it at all.

use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

/// A function of `yours.rs` that a lesson's tracer calls through `common::`, and so can be
/// put in the place of the workbook's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Swap {
    Reflect,
    OffsetFixed,
    OffsetScaled,
    Refract,
    TotalInternalReflection,
    Fresnel,
    Schlick,
}

impl Swap {
    /// Every swap, in lesson order.
    pub const ALL: [Swap; 7] = [
        Swap::Reflect,
        Swap::OffsetFixed,
        Swap::OffsetScaled,
        Swap::Refract,
        Swap::TotalInternalReflection,
        Swap::Fresnel,
        Swap::Schlick,
    ];

    fn bit(self) -> u32 {
        1 << self as u32
    }
}

static ON: AtomicU32 = AtomicU32::new(0);
static CALLS: [AtomicU64; Swap::ALL.len()] = [const { AtomicU64::new(0) }; Swap::ALL.len()];

/// Puts exactly `swaps` in the workbook's place (none: the swapped tracers are the workbook's),
/// and starts their call counts from 0.
pub fn switch_on(swaps: &[Swap]) {
    let mask = swaps.iter().fold(0, |mask, swap| mask | swap.bit());
    ON.store(mask, Ordering::SeqCst);
    for calls in &CALLS {
        calls.store(0, Ordering::SeqCst);
    }
}

/// True when the student's function stands in for `swap`; then the call is counted.
pub fn in_use(swap: Swap) -> bool {
    let on = ON.load(Ordering::Relaxed) & swap.bit() != 0;
    if on {
        CALLS[swap as usize].fetch_add(1, Ordering::Relaxed);
    }
    on
}

/// How many calls the student's function answered for `swap` since [`switch_on`].
pub fn calls(swap: Swap) -> u64 {
    CALLS[swap as usize].load(Ordering::SeqCst)
}
