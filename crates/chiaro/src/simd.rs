//! The instruction set of the wide loops, chosen at run time, and the one
//! place in chiaro where `unsafe` is allowed. `wide(f)` runs `f` inlined
//! into a copy compiled for AVX2 and FMA when the CPU has them, or as
//! compiled (baseline x86-64: SSE2) otherwise; the tile passes go through
//! it, so the lane types of `lanes` become 256-bit instructions there.
//!
//! The environment variable `CHIARO_SIMD=baseline` (read once) or `force`
//! keeps the baseline, so the suite can run every path on one machine.

#![allow(unsafe_code)]

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::OnceLock;

/// An instruction set the wide loops are compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// What every x86-64 (or other) CPU runs.
    Baseline,
    /// x86-64 with AVX2 and FMA.
    Avx2Fma,
}

impl Isa {
    /// Its name, as `CHIARO_SIMD` and `chiaro bench` spell it.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2Fma => "avx2+fma",
        }
    }
}

/// 0: not forced; otherwise 1 + the forced `Isa` as `forced_code` numbers it.
static FORCED: AtomicU8 = AtomicU8::new(0);

fn forced_code(isa: Isa) -> u8 {
    match isa {
        Isa::Baseline => 1,
        Isa::Avx2Fma => 2,
    }
}

/// The widest instruction set this CPU has.
pub fn detected() -> Isa {
    static DETECTED: OnceLock<Isa> = OnceLock::new();
    *DETECTED.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            return Isa::Avx2Fma;
        }
        Isa::Baseline
    })
}

/// The instruction set the wide loops run on: the forced one (`force`),
/// else the baseline when `CHIARO_SIMD=baseline`, else `detected()`.
pub fn active() -> Isa {
    static FROM_ENV: OnceLock<bool> = OnceLock::new();
    match FORCED.load(Ordering::Relaxed) {
        1 => return Isa::Baseline,
        2 => return detected(),
        _ => {}
    }
    if *FROM_ENV.get_or_init(|| std::env::var("CHIARO_SIMD").is_ok_and(|v| v == "baseline")) {
        Isa::Baseline
    } else {
        detected()
    }
}

/// Makes every later frame run on `isa` (at most what the CPU has: forcing
/// `Avx2Fma` on a CPU without it gives the baseline), or on `active()`'s
/// choice again with `None`. For comparing the paths in one process.
pub fn force(isa: Option<Isa>) {
    FORCED.store(isa.map_or(0, forced_code), Ordering::Relaxed);
}

/// `f()`, compiled for the `active()` instruction set. `f` should be a
/// closure calling an `#[inline(always)]` function, so that all of that
/// function's body is compiled into each copy.
#[inline(always)]
pub fn wide<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if active() == Isa::Avx2Fma {
        // SAFETY: `active()` gives Avx2Fma only when `detected()` found
        // both features on this CPU, which is all `avx2_fma` requires.
        return unsafe { avx2_fma(f) };
    }
    f()
}

/// `f()`, compiled with AVX2 and FMA enabled.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn avx2_fma<R>(f: impl FnOnce() -> R) -> R {
    f()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forcing_the_baseline_wins_and_none_restores_the_choice() {
        let before = active();
        force(Some(Isa::Baseline));
        assert_eq!(active(), Isa::Baseline);
        force(Some(Isa::Avx2Fma));
        assert_eq!(active(), detected());
        force(None);
        assert_eq!(active(), before);
    }

    #[test]
    fn both_paths_compute_the_same_lane_sum() {
        let xs: Vec<f32> = (0..1000).map(|i| i as f32 * 0.37).collect();
        let sum = || xs.iter().map(|x| x * x).sum::<f32>();
        assert_eq!(wide(sum).to_bits(), sum().to_bits());
    }
}
