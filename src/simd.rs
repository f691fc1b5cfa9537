//! Which instructions the lane kernels run with: the f64 conductor reference at every
//! nanometre (`brdf::conductor::batch`) and the camera-ray packets (`geometry::packet`).
//!
//! Each kernel is compiled twice on x86-64, for the SSE2 baseline every x86-64 CPU has and for
//! AVX2; [`level`] picks AVX2 where the CPU has it (`is_x86_feature_detected!`) unless
//! [`set_baseline_only`] asked for the baseline (`prism render --simd baseline`). Neither copy
//! uses FMA and both perform the scalar code's IEEE operations in its order, so an image has
//! the same bits whichever copy ran (tests/cli_simd.rs renders both ways). Elsewhere (aarch64:
//! NEON is its baseline) there is one copy.

use std::sync::atomic::{AtomicBool, Ordering};

/// The instructions a lane kernel uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// The target's baseline (x86-64: SSE2, two f64 lanes; aarch64: NEON).
    Baseline,
    /// AVX2: four f64 lanes.
    Avx2,
}

impl Level {
    /// The name `--stats` and `--simd` use.
    pub fn name(self) -> &'static str {
        match self {
            Level::Baseline => "baseline",
            Level::Avx2 => "avx2",
        }
    }
}

static BASELINE_ONLY: AtomicBool = AtomicBool::new(false);

/// Use the baseline copies even where the CPU has AVX2 (for the whole process).
pub fn set_baseline_only(on: bool) {
    BASELINE_ONLY.store(on, Ordering::Relaxed);
}

/// The level the kernels run with now.
#[inline]
pub fn level() -> Level {
    if avx2() { Level::Avx2 } else { Level::Baseline }
}

/// Whether the kernels take their AVX2 copies: the CPU has AVX2 and the baseline was not asked for.
#[inline(always)]
pub fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        !BASELINE_ONLY.load(Ordering::Relaxed) && std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
