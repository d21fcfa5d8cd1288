//! The one math shim every sine, cosine, arctangent and square root goes through, the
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
