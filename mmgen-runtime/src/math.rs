//! The one math shim every sine, cosine, arctangent, square root and rounding goes through, the
//! emitted models' included: `libm` by default, so results are the same on host and target;
//! `std`'s with the `std` feature.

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
