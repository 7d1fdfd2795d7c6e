//! Which vector instructions the force models' kernels use: the portable code or AVX2
//! with FMA, detected once per model at its construction. Both give the same bits.

/// Which instructions the step kernels use. The portable kernels are written with fused
/// multiply-adds (`f64::mul_add`, exactly rounded everywhere) and fixed lanes; the AVX2
/// kernels (`history_avx2`, `advance_avx2`) do the very same operations lane by lane
/// in registers, the advance gathering each lane's input by a permutation, so both give
/// the same numbers to the bit (a unit test and `tests/radiation_stepping.rs` check it);
/// only the speed differs. Without hardware FMA, `mul_add` is a (slow) library call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simd {
    Portable,
    Avx2Fma,
}

impl Simd {
    /// The widest this CPU supports.
    pub fn detect() -> Simd {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                return Simd::Avx2Fma;
            }
        }
        Simd::Portable
    }
}
