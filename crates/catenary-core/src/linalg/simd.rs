//! Run-time CPU feature detection for the band kernels (x86-64: AVX2 + FMA).

/// True when the CPU has AVX2 and FMA (detected once, then a cached atomic load).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(super) fn avx2_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}
