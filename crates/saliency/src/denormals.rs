//! Flush-to-zero for training: subnormal floats (below 1.2e-38 in f32) are 20-100 times slower
//! to compute with on x86 CPUs, and a strongly regularised network (small C_param, paper
//! section 4.1) decays its weights, activations and Adam moments into that range: `tactile
//! train --c 10` ran six times slower per pass after 20 passes. With the guard, this thread's
//! MXCSR flushes subnormal results to zero (FTZ) and reads subnormal inputs as zero (DAZ) until
//! the guard drops, which restores it. Values of normal size round exactly as before, so a
//! training that never meets a subnormal (the shipped profiles) gives the same bytes.
//!
//! The mode is per thread: training takes a guard on its own thread and in each batch half,
//! which may run on another worker. On other architectures the guard does nothing.

#![allow(unsafe_code)]

/// While alive, subnormal floats are flushed to zero on this thread (x86_64).
pub struct FlushDenormals {
    #[cfg(target_arch = "x86_64")]
    saved: u32,
    /// The mode belongs to the thread that set it.
    _not_send: std::marker::PhantomData<*const ()>,
}

#[cfg(target_arch = "x86_64")]
const FTZ_DAZ: u32 = 0x8040;

impl FlushDenormals {
    #[allow(deprecated, clippy::new_without_default)]
    pub fn new() -> FlushDenormals {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: reads and writes only this thread's SSE control register; every x86_64
            // CPU has the FTZ and DAZ bits, and the guard puts the old value back on drop.
            unsafe {
                use std::arch::x86_64::{_mm_getcsr, _mm_setcsr};
                let saved = _mm_getcsr();
                _mm_setcsr(saved | FTZ_DAZ);
                FlushDenormals {
                    saved,
                    _not_send: std::marker::PhantomData,
                }
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        FlushDenormals {
            _not_send: std::marker::PhantomData,
        }
    }
}

impl Drop for FlushDenormals {
    #[allow(deprecated)]
    fn drop(&mut self) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: restores the value read in `new` on the same thread (the guard is not Send).
        unsafe {
            std::arch::x86_64::_mm_setcsr(self.saved);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subnormals_flush_inside_the_guard_only() {
        let tiny = std::hint::black_box(f32::MIN_POSITIVE);
        let half = std::hint::black_box(0.5f32);
        let before = tiny * half;
        assert!(
            before > 0.0 && !before.is_normal(),
            "a subnormal without the guard"
        );
        {
            let _g = FlushDenormals::new();
            let inside = std::hint::black_box(tiny) * std::hint::black_box(half);
            if cfg!(target_arch = "x86_64") {
                assert_eq!(inside, 0.0);
            }
            // Normal values are untouched.
            assert_eq!(std::hint::black_box(1.5f32) * half, 0.75);
        }
        assert_eq!(tiny * half, before, "restored after the guard");
    }
}
