//! The one math shim every sine, cosine, arctangent, square root and rounding goes through:
//! `libm` by default, so results are the same on host and target; `std`'s with the `std`
//! feature. The emitted models compute their joint angles' sines and cosines through
//! [`crate::trig::sin_cos`]: on a target with AVX the vectorised kernel there (which falls
//! back on [`sin_cos`] here beyond its range), else [`sin_cos`] here per angle; and they write
//! their multiply-adds as [`mul_add`] computes them.

/// `(sin x, cos x)`.
#[cfg(not(feature = "std"))]
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// `(sin x, cos x)`.
#[cfg(feature = "std")]
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

/// `arctan x`.
#[cfg(not(feature = "std"))]
#[inline]
#[must_use]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// `arctan x`.
#[cfg(feature = "std")]
#[inline]
#[must_use]
pub fn atan(x: f64) -> f64 {
    x.atan()
}

/// `√x`.
#[cfg(not(feature = "std"))]
#[inline]
#[must_use]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// `√x`.
#[cfg(feature = "std")]
#[inline]
#[must_use]
pub fn sqrt(x: f64) -> f64 {
    x.sqrt()
}

/// `atan2(y, x)`, the angle of the point (x, y) in (−π, π].
#[cfg(not(feature = "std"))]
#[inline]
#[must_use]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// `atan2(y, x)`, the angle of the point (x, y) in (−π, π].
#[cfg(feature = "std")]
#[inline]
#[must_use]
pub fn atan2(y: f64, x: f64) -> f64 {
    y.atan2(x)
}

/// `x` rounded to the nearest integer, halves away from zero.
#[cfg(not(feature = "std"))]
#[inline]
#[must_use]
pub fn round(x: f64) -> f64 {
    libm::round(x)
}

/// `x` rounded to the nearest integer, halves away from zero.
#[cfg(feature = "std")]
#[inline]
#[must_use]
pub fn round(x: f64) -> f64 {
    x.round()
}

/// `a·b + c`: one fused multiply-add (a single rounding) with the `std` feature on a target
/// with the `fma` feature (`-C target-cpu=native` on most x86-64 machines since 2013, or
/// `-C target-feature=+fma`), else a multiplication and an addition (two roundings; `libm`'s
/// `fma` is a software routine, far slower than the two). The two forms differ in the last
/// bits, so results differ between targets by that much.
#[cfg(all(feature = "std", target_feature = "fma"))]
#[inline]
#[must_use]
pub fn mul_add(a: f64, b: f64, c: f64) -> f64 {
    a.mul_add(b, c)
}

/// `a·b + c`: one fused multiply-add (a single rounding) with the `std` feature on a target
/// with the `fma` feature (`-C target-cpu=native` on most x86-64 machines since 2013, or
/// `-C target-feature=+fma`), else a multiplication and an addition (two roundings; `libm`'s
/// `fma` is a software routine, far slower than the two). The two forms differ in the last
/// bits, so results differ between targets by that much.
#[cfg(not(all(feature = "std", target_feature = "fma")))]
#[inline]
#[must_use]
pub fn mul_add(a: f64, b: f64, c: f64) -> f64 {
    a * b + c
}

/// `a·b + c` in emitted code, as [`mul_add`] computes it, but written out by a macro rather
/// than called: the emitted models hold thousands of them, and a call each would nest as many
/// inlined scopes in the debug information of an optimised build (which overflows rustc's
/// stack on the Panda's kinematics).
#[cfg(all(feature = "std", target_feature = "fma"))]
#[doc(hidden)]
#[macro_export]
macro_rules! __mul_add {
    ($a:expr, $b:expr, $c:expr) => {
        f64::mul_add($a, $b, $c)
    };
}

/// `a·b + c` in emitted code, as [`mul_add`] computes it, but written out by a macro rather
/// than called: the emitted models hold thousands of them, and a call each would nest as many
/// inlined scopes in the debug information of an optimised build (which overflows rustc's
/// stack on the Panda's kinematics).
#[cfg(not(all(feature = "std", target_feature = "fma")))]
#[doc(hidden)]
#[macro_export]
macro_rules! __mul_add {
    ($a:expr, $b:expr, $c:expr) => {
        $a * $b + $c
    };
}
