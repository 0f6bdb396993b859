//! Which of the student's functions the swapped tracers call, and how often they did.
//!
//! One process-wide set: the checker hands over the student's functions ([`StandIns`]) and
//! switches on only exercises whose checks passed, renders, and reads back how many calls each
//! one answered, to say whether the render used it at all. The functions come in at run time,
//! so that editing them rebuilds the checker only, never the shim or the swapped lessons.

use std::sync::RwLock;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

use common::Vec3;
use common::optics::Fresnel;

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

/// The functions that can stand in for the workbook's, each with its stub's signature.
#[derive(Clone, Copy)]
pub struct StandIns {
    pub reflect: fn(Vec3, Vec3) -> Vec3,
    pub offset_fixed: fn(Vec3, Vec3, Vec3, f32) -> Vec3,
    pub offset_scaled: fn(Vec3, Vec3, Vec3, Vec3) -> Vec3,
    pub refract: fn(Vec3, Vec3, f32) -> Option<Vec3>,
    pub total_internal_reflection: fn(f32, f32) -> bool,
    pub fresnel: fn(f32, f32, f32) -> Fresnel,
    pub schlick: fn(f32, f32, f32) -> f32,
}

static ON: AtomicU32 = AtomicU32::new(0);
static STAND_INS: RwLock<Option<StandIns>> = RwLock::new(None);
static CALLS: [AtomicU64; Swap::ALL.len()] = [const { AtomicU64::new(0) }; Swap::ALL.len()];

/// Puts `stand_ins` in the workbook's place for exactly `swaps` (none: the swapped tracers are
/// the workbook's), and starts their call counts from 0.
pub fn switch_on(stand_ins: StandIns, swaps: &[Swap]) {
    let mask = swaps.iter().fold(0, |mask, swap| mask | swap.bit());
    ON.store(0, Ordering::SeqCst);
    *STAND_INS
        .write()
        .unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(stand_ins);
    for calls in &CALLS {
        calls.store(0, Ordering::SeqCst);
    }
    ON.store(mask, Ordering::SeqCst);
}

/// Puts the workbook's functions back everywhere.
pub fn switch_off() {
    ON.store(0, Ordering::SeqCst);
}

/// The stand-ins, when the one for `swap` is switched on; then the call is counted.
pub fn stand_in(swap: Swap) -> Option<StandIns> {
    if ON.load(Ordering::Relaxed) & swap.bit() == 0 {
        return None;
    }
    CALLS[swap as usize].fetch_add(1, Ordering::Relaxed);
    *STAND_INS
        .read()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// How many calls the stand-in for `swap` answered since [`switch_on`].
pub fn calls(swap: Swap) -> u64 {
    CALLS[swap as usize].load(Ordering::SeqCst)
}
