//! The sines and cosines of all a state's joint angles at once: one kernel, written so that the
//! compiler vectorises it over the angles (in chunks of 4: one AVX register, or two SSE2 ones
//! where it is called without AVX, as its tests do), accurate to less than 1 ulp for
//! |x| ≤ [`KERNEL_LIMIT`], and `libm`'s (or `std`'s) beyond, for NaN and ±∞, and for ±0.
//!
//! Every emitted model computes its joints' sines and cosines with [`sin_cos`]: the kernel on a
//! target with AVX, [`crate::math::sin_cos`] per angle on the baseline target or with the
//! `trig-shim` feature ([`KERNEL`] says which).
//!
//! # The kernel
//! 1. **Range reduction** (Cody–Waite): `k = round(x · 2/π)` by the magic-number trick (adding
//!    and subtracting 1.5·2⁵², which rounds to the nearest integer; `round` is not in `core`)
//!    and `r = x − k·π/2 = r_hi + r_lo`, a double-double, in one of two ways:
//!    - *two parts* (every lane): π/2 = `P1 + P1T` with P1 of 30 significant bits, so that
//!      `k·P1` is exact for |k| < 2²³ and `x − k·P1` is exact (Sterbenz: x and k·P1 are within
//!      a factor 2 for k ≠ 0); `r_hi = (x − k·P1) − k·P1T` and its error by Fast2Sum. π/2 is
//!      carried to 85 bits and `k·P1T` rounded once, an absolute error below 2⁻⁷⁰ for
//!      |k| < 2¹³: good to 2⁻⁵⁸ relative while |x − k·P1| ≥ [`EXACT_BELOW`];
//!    - *four parts* (the rare lane closer to a multiple of π/2 than that): π/2 =
//!      `P1 + P2 + P3 + P4`, the first three of 30 bits, the next two subtractions exact sums
//!      of two doubles (Knuth's TwoSum), `k·P4` with their errors the low part; π/2 to 147
//!      bits, so even the doubles nearest a multiple of π/2 (where r cancels to ~2⁻⁶⁰ of x)
//!      keep their relative accuracy. The tests run every one of them for |x| ≤ 10⁴.
//! 2. **Polynomials** in `z = r_hi²`, minimax (Remez) of degree 5 on |r| ≤ π/4 + 10⁻⁹:
//!    `sin r = r + r³ S(z)`, `cos r = 1 − z/2 + z² C(z)`, with the low part's first-order terms
//!    (`r_lo (1 − z/2)` and `−r_lo r_hi`) and, in the cosine, the rounding error of `1 − z/2`
//!    recovered exactly. `mmgen-runtime/tools/trig_constants.py` derives every constant with
//!    mpmath; the polynomials' own errors (with their coefficients rounded) are below 0.13 and
//!    0.01 of 2⁻⁵³.
//! 3. **Quadrant**: the low two bits of k (read off the magic sum's bits) swap sine and cosine
//!    and flip their signs, by bit masks.
//!
//! Every step is branch-free arithmetic on each lane; one test over the lanes then sends the
//! lanes outside the kernel's range to the shim and those too close to a multiple of π/2 to the
//! four-part reduction. With the `std` feature on a target with the `fma` feature the
//! polynomials use fused multiply-adds ([`crate::math::mul_add`]), which changes the last bit
//! of some results; both forms are tested against double-double sines.

use crate::math::mul_add;

/// The largest |x| the kernel takes; beyond it (and for NaN, ±∞ and ±0) the shim does.
pub const KERNEL_LIMIT: f64 = 1.0e4;

/// Below this |x − k·P1| (k ≠ 0) the two-part reduction is not accurate enough and the
/// four-part one takes the lane (x within 2.4·10⁻⁴ of a nonzero multiple of π/2).
pub const EXACT_BELOW: f64 = 1.0 / 4096.0;

// π/2 = P1 + P1T, to 2⁻⁸⁵; and π/2 = P1 + P2 + P3 + P4 (P1..P3 of 30 significant bits each),
// to 2⁻¹⁴⁷.
const P1: f64 = 1.570_796_327_665_448_2;
const P1T: f64 = -8.705_515_695_504_166e-10;
const P2: f64 = -8.705_515_692_000_731e-10;
const P3: f64 = -3.503_434_396_954_818e-19;
const P4: f64 = -1.135_111_860_752_220_2e-28;
const TWO_OVER_PI: f64 = core::f64::consts::FRAC_2_PI;
/// 1.5·2⁵²: adding it rounds a double of magnitude below 2⁵¹ to an integer, which then sits in
/// the sum's low mantissa bits.
const SHIFTER: f64 = 6_755_399_441_055_744.0;

// sin r = r + r³ S(z), z = r², minimax on z ≤ (π/4 + 10⁻⁹)².
const S0: f64 = -0.166_666_666_666_666_66;
const S1: f64 = 0.008_333_333_333_330_95;
const S2: f64 = -0.000_198_412_698_367_610_08;
const S3: f64 = 2.755_731_610_365_746e-6;
const S4: f64 = -2.505_113_204_972_231_3e-8;
const S5: f64 = 1.591_814_256_934_740_5e-10;
// cos r = 1 − z/2 + z² C(z).
const C0: f64 = 0.041_666_666_666_666_664;
const C1: f64 = -0.001_388_888_888_888_739_8;
const C2: f64 = 2.480_158_729_876_704e-5;
const C3: f64 = -2.755_731_727_234_413e-7;
const C4: f64 = 2.087_614_638_221_704_4e-9;
const C5: f64 = -1.138_263_980_553_339_2e-11;

/// `(a + b)` and its rounding error, exactly (Knuth's TwoSum, any magnitudes).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `k` (a whole number) and the magic sum whose low bits are k's two's complement.
#[inline(always)]
fn quadrant_of(x: f64) -> (f64, u64) {
    let shifted = x * TWO_OVER_PI + SHIFTER;
    (shifted - SHIFTER, shifted.to_bits())
}

/// Whether the lane needs the four-part reduction: close to a multiple of π/2 other than 0
/// (for k = 0 the two-part reduction is exact, r = x).
#[inline(always)]
fn needs_exact(x: f64) -> bool {
    let (k, _) = quadrant_of(x);
    (k != 0.0) & ((x - k * P1).abs() < EXACT_BELOW)
}

/// One lane of the kernel, for |x| ≤ [`KERNEL_LIMIT`]: `(sin x, cos x)`, by the four-part
/// reduction if `exact`, else the two-part one (accurate where `!needs_exact(x)`).
#[inline(always)]
fn kernel(x: f64, exact: bool) -> (f64, f64) {
    let (k, quadrant) = quadrant_of(x);
    let r1 = x - k * P1;
    let (r, r_lo) = if exact {
        let (s, e1) = two_sum(r1, -(k * P2));
        let (hi, e2) = two_sum(s, -(k * P3));
        let tail = (e1 + e2) - k * P4;
        let r = hi + tail;
        (r, tail - (r - hi))
    } else {
        let w = k * P1T;
        let r = r1 - w;
        (r, (r1 - r) - w)
    };

    let z = r * r;
    let z2 = z * z;
    // Estrin's scheme: (c0 + c1 z) + z²((c2 + c3 z) + z² (c4 + c5 z)), three levels deep where
    // Horner's is five.
    let estrin = |c: [f64; 6]| {
        let high = mul_add(z2, mul_add(c[5], z, c[4]), mul_add(c[3], z, c[2]));
        mul_add(z2, high, mul_add(c[1], z, c[0]))
    };
    let sz = estrin([S0, S1, S2, S3, S4, S5]);
    let half_z = 0.5 * z;
    let sine = r + mul_add(r * z, sz, r_lo - half_z * r_lo);
    let cz = estrin([C0, C1, C2, C3, C4, C5]);
    let w = 1.0 - half_z;
    let cosine = w + (((1.0 - w) - half_z) + mul_add(z2, cz, -(r * r_lo)));

    // Quadrant 1: (cos, −sin); 2: (−sin, −cos); 3: (−cos, sin). Selected by bit masks, not a
    // branch, so that the lanes stay in vector registers.
    let (sine, cosine) = (sine.to_bits(), cosine.to_bits());
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let a = (sine & !swap) | (cosine & swap);
    let b = (cosine & !swap) | (sine & swap);
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (f64::from_bits(a ^ sin_sign), f64::from_bits(b ^ cos_sign))
}

/// Angles per chunk of the batch: 4 doubles, one AVX register or two SSE2 ones. (8, one
/// AVX-512 register, measured slower for 7 angles: one chunk is one long dependency chain,
/// where two chunks of 4 keep two in flight.)
const LANES: usize = 4;

/// Chunks in the largest batch: mmgen's robots have at most 16 joints.
const MAX_CHUNKS: usize = 4;

/// The kernel on `LANES` angles at once, by the two-part reduction, and whether every lane's
/// result is final (in the kernel's range, not too close to a multiple of π/2).
#[inline(always)]
fn kernel_lanes(x: [f64; LANES]) -> ([f64; LANES], [f64; LANES], bool) {
    let out: [(f64, f64); LANES] = core::array::from_fn(|l| kernel(x[l], false));
    let fine = x.iter().fold(true, |all, &x| all & final_lane(x));
    (out.map(|o| o.0), out.map(|o| o.1), fine)
}

/// Whether the two-part kernel's result for `x` is final (`&`, not `&&`: no branch per lane).
#[inline(always)]
fn final_lane(x: f64) -> bool {
    in_kernel(x) & !needs_exact(x)
}

/// Whether the kernel takes `x`; NaN is not taken.
#[inline(always)]
fn in_kernel(x: f64) -> bool {
    let a = x.abs();
    (a <= KERNEL_LIMIT) & (a != 0.0)
}

/// Whether [`sin_cos`] runs the kernel: on a target with AVX (`-C target-cpu=native` on any
/// x86-64 since 2011), unless the `trig-shim` feature is on. On the baseline x86-64 target
/// (SSE2, two lanes) the kernel alone measured 13 % faster than `libm`'s per-angle `sincos`
/// (whose arguments below 9π/4 skip the range reduction), but the emitted functions with it
/// no faster, and the smaller robots' 15–35 % slower; so there the batch is the shim's, and
/// the default build computes the same bits as a `no_std` target's.
pub const KERNEL: bool = cfg!(all(target_feature = "avx", not(feature = "trig-shim")));

/// `(sin x, cos x)` of every entry of `x`, element by element: the kernel's ([`KERNEL`]) or the
/// shim's ([`crate::math::sin_cos`], one call per angle).
#[inline]
#[must_use]
pub fn sin_cos<const K: usize>(x: [f64; K]) -> ([f64; K], [f64; K]) {
    if KERNEL {
        kernel_batch(x)
    } else {
        let mut sin = [0.0; K];
        let mut cos = [0.0; K];
        for i in 0..K {
            (sin[i], cos[i]) = crate::math::sin_cos(x[i]);
        }
        (sin, cos)
    }
}

/// `(sin x, cos x)` of every entry of `x` by the kernel for 0 < |x| ≤ [`KERNEL_LIMIT`]
/// (< 1 ulp), by the shim ([`crate::math::sin_cos`]) otherwise: [`sin_cos`] where [`KERNEL`]
/// holds; public for its tests, which run on every target.
#[doc(hidden)]
#[inline(always)]
#[must_use]
pub fn kernel_batch<const K: usize>(x: [f64; K]) -> ([f64; K], [f64; K]) {
    const {
        assert!(
            K <= LANES * MAX_CHUNKS,
            "at most 16 angles (mmgen's joint limit)"
        )
    };
    // Whole chunks of LANES angles, each lane the same straight-line arithmetic, which the
    // compiler turns into vector instructions. The last chunk ends at the last angle (it
    // overlaps the one before, recomputing the shared lanes to the same bits): a partly filled
    // chunk measured twice as slow as a full one. Fewer than LANES angles are padded.
    let chunks = K.div_ceil(LANES);
    let start = |chunk: usize| (chunk * LANES).min(K.saturating_sub(LANES));
    let mut fine = true;
    let mut out = [([0.0; LANES], [0.0; LANES]); MAX_CHUNKS];
    for (chunk, o) in out.iter_mut().enumerate().take(chunks) {
        let s0 = start(chunk);
        let lanes: [f64; LANES] = core::array::from_fn(|l| x.get(s0 + l).copied().unwrap_or(1.0));
        let (s, c, f) = kernel_lanes(lanes);
        fine &= f;
        *o = (s, c);
    }
    // Each angle from the first chunk that holds it (lane by lane, so that the results stay in
    // registers rather than going through overlapping stores).
    let pick = |i: usize| {
        let chunk = (i / LANES).min(chunks - 1);
        (chunk, i - start(chunk))
    };
    let mut sin: [f64; K] = core::array::from_fn(|i| {
        let (c, l) = pick(i);
        out[c].0[l]
    });
    let mut cos: [f64; K] = core::array::from_fn(|i| {
        let (c, l) = pick(i);
        out[c].1[l]
    });
    // One test of every lane (no branch per lane); the shim where one is out of range, the
    // four-part reduction where one is too close to a multiple of π/2.
    if !fine {
        for i in 0..K {
            if !in_kernel(x[i]) {
                (sin[i], cos[i]) = crate::math::sin_cos(x[i]);
            } else if needs_exact(x[i]) {
                (sin[i], cos[i]) = kernel(x[i], true);
            }
        }
    }
    (sin, cos)
}

/// The kernel alone on one argument in its range, the reduction chosen as [`kernel_batch`]
/// does, for the tests of its error bound.
#[doc(hidden)]
#[must_use]
pub fn kernel_sin_cos(x: f64) -> (f64, f64) {
    kernel(x, needs_exact(x))
}
