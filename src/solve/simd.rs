//! Instruction-set variants chosen at run time, as faer does: the crate is compiled for the
//! baseline x86-64, and each hot loop is compiled again with AVX-512 and with AVX2 and FMA,
//! the widest the processor has being called. Every variant runs the same source, so the same
//! operations in the same order: the results are identical to the bit on every processor
//! (Rust never contracts a multiply and an add into a fused one unless the code asks).

/// Defines `fn $name(args) -> ret`: its body (or the function `$kernel`) compiled for AVX-512
/// (with AVX2 and FMA), or for AVX2 and FMA, or, on a processor with neither, as compiled for the
/// baseline (`$fallback` if given, else the same). The body is an `#[inline(always)]` inner
/// function, so that it is compiled into each variant (a `$kernel` should be too).
macro_rules! simd_variants {
    (@base $kernel:path) => { $kernel };
    (@base $kernel:path, $fallback:path) => { $fallback };
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block
    ) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn kernel($($arg: $ty),*) $(-> $ret)? $body
            simd_variants!(@dispatch kernel, kernel; $($arg: $ty),*; $($ret)?)
        }
    };
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)?
            => $kernel:path $(, fallback $fallback:path)?;
    ) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            simd_variants!(
                @dispatch $kernel, simd_variants!(@base $kernel $(, $fallback)?);
                $($arg: $ty),*; $($ret)?
            )
        }
    };
    (@dispatch $kernel:path, $base:expr; $($arg:ident: $ty:ty),*; $($ret:ty)?) => {{
        #[cfg(target_arch = "x86_64")]
        {
            #[target_feature(enable = "avx512f,avx2,fma")]
            #[allow(clippy::too_many_arguments)]
            unsafe fn wide($($arg: $ty),*) $(-> $ret)? {
                $kernel($($arg),*)
            }
            #[target_feature(enable = "avx2,fma")]
            #[allow(clippy::too_many_arguments)]
            unsafe fn narrow($($arg: $ty),*) $(-> $ret)? {
                $kernel($($arg),*)
            }
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                // SAFETY: the processor has AVX-512F, AVX2 and FMA, the features `wide` enables.
                return unsafe { wide($($arg),*) };
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                // SAFETY: the processor has AVX2 and FMA, the features `narrow` enables.
                return unsafe { narrow($($arg),*) };
            }
        }
        ($base)($($arg),*)
    }};
}
pub(crate) use simd_variants;
