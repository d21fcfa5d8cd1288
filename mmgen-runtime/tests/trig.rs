//! The sine/cosine kernel's error bound (`mmgen_runtime::trig`): below 1 ulp against a
//! double-double reference on 10⁶ random arguments and on every double nearest a multiple of
//! π/2 (and its neighbours) for |x| ≤ 10⁴, the hard cases of range reduction; the batch
//! function's fallbacks beyond the kernel's range.
//!
//! The reference is independent of the kernel: π/2 from its published hexadecimal digits (the
//! digits of Blowfish's P-array), reduced exactly (Shewchuk's expansions of error-free sums
//! and products), then Taylor series in double-double arithmetic. Run it in both forms: the
//! default, and `--features std` with `RUSTFLAGS="-C target-feature=+fma"` (fused
//! multiply-adds in the kernel).

use mmgen_runtime::trig::{
    EXACT_BELOW, KERNEL, KERNEL_LIMIT, kernel_batch, kernel_sin_cos, sin_cos,
};

/// π − 3 in hexadecimal, 512 bits.
const PI_FRACTION_HEX: &str = "243F6A8885A308D313198A2E03707344A4093822299F31D0082EFA98EC4E6C89452821E638D01377BE5466CF34E90C6CC0AC29B7C97C50DD3F84D5B5B5470917";

/// π/2 as five non-overlapping doubles of 53 bits each (its binary expansion cut into pieces).
fn half_pi_parts() -> [f64; 5] {
    // The bits of π after the binary point "11." — π/2 is the same bits one place lower.
    let mut bits = vec![1u8, 1];
    for c in PI_FRACTION_HEX.chars() {
        let d = c.to_digit(16).unwrap();
        bits.extend((0..4).rev().map(|b| ((d >> b) & 1) as u8));
    }
    // bits[i] is the coefficient of 2^(1 − i) in π, so of 2^(−i) in π/2.
    core::array::from_fn(|part| {
        (part * 53..(part + 1) * 53)
            .filter(|&i| bits[i] == 1)
            .map(|i| 2f64.powi(-(i as i32)))
            .sum()
    })
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// A double-double `hi + lo`, |lo| ≤ ulp(hi)/2.
#[derive(Clone, Copy, Debug)]
struct Dd(f64, f64);

impl Dd {
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.0, o.0);
        let (t, f) = two_sum(self.1, o.1);
        let (s, e) = two_sum(s, e + t);
        let (s, e) = two_sum(s, e + f);
        Dd(s, e)
    }
    fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_prod(self.0, o.0);
        let (p, e) = two_sum(p, e + (self.0 * o.1 + self.1 * o.0));
        Dd(p, e)
    }
    fn div_f64(self, d: f64) -> Dd {
        let q = self.0 / d;
        let (p, e) = two_prod(q, d);
        let r = ((self.0 - p) - e + self.1) / d;
        let (q, r) = two_sum(q, r);
        Dd(q, r)
    }
    fn neg(self) -> Dd {
        Dd(-self.0, -self.1)
    }
}

/// Σ `terms` exactly as a non-overlapping expansion (Shewchuk's Grow-Expansion), then rounded
/// to a double-double by adding its components from the smallest up.
fn exact_sum(terms: &[f64]) -> Dd {
    let mut expansion: Vec<f64> = Vec::new();
    for &t in terms {
        let mut q = t;
        let mut next = Vec::with_capacity(expansion.len() + 1);
        for &e in &expansion {
            let (s, h) = two_sum(q, e);
            if h != 0.0 {
                next.push(h);
            }
            q = s;
        }
        next.push(q);
        expansion = next;
    }
    expansion
        .iter()
        .fold(Dd(0.0, 0.0), |acc, &c| acc.add(Dd(c, 0.0)))
}

/// `x − k·π/2` to ~2⁻¹⁰⁶ relative, whatever the cancellation, and k mod 4.
fn reduce(x: f64) -> (Dd, i64) {
    let k = (x * core::f64::consts::FRAC_2_PI).round();
    let mut terms = vec![x];
    for c in half_pi_parts() {
        let (p, e) = two_prod(k, c);
        terms.push(-p);
        terms.push(-e);
    }
    (exact_sum(&terms), (k as i64).rem_euclid(4))
}

/// sin r and cos r by their Taylor series in double-double arithmetic, |r| ≤ 0.8.
fn taylor(r: Dd) -> (Dd, Dd) {
    let z = r.mul(r);
    let (mut sin, mut cos) = (r, Dd(1.0, 0.0));
    let (mut s_term, mut c_term) = (r, Dd(1.0, 0.0));
    for n in 1..=16 {
        let n = f64::from(n);
        s_term = s_term.mul(z).div_f64((2.0 * n) * (2.0 * n + 1.0)).neg();
        c_term = c_term.mul(z).div_f64((2.0 * n - 1.0) * (2.0 * n)).neg();
        sin = sin.add(s_term);
        cos = cos.add(c_term);
    }
    (sin, cos)
}

/// The reference `(sin x, cos x)` as double-doubles.
fn reference(x: f64) -> (Dd, Dd) {
    let (r, quadrant) = reduce(x);
    let (s, c) = taylor(r);
    match quadrant {
        0 => (s, c),
        1 => (c, s.neg()),
        2 => (s.neg(), c.neg()),
        _ => (c.neg(), s),
    }
}

/// |y − exact| in units of the exact value's ulp (the smaller ulp at a power of two).
fn ulps(y: f64, exact: Dd) -> f64 {
    let a = exact.0.abs();
    let up = f64::from_bits(a.to_bits() + 1) - a;
    let down = if a.to_bits() & ((1 << 52) - 1) == 0 {
        up / 2.0
    } else {
        up
    };
    ((y - exact.0) - exact.1).abs() / down.min(up)
}

/// The worst errors of sine and cosine over `xs`, with the arguments.
fn worst(xs: impl IntoIterator<Item = f64>) -> [(f64, f64); 2] {
    let mut w = [(0.0, 0.0); 2];
    for x in xs {
        let (s, c) = kernel_sin_cos(x);
        let (rs, rc) = reference(x);
        for (k, e) in [ulps(s, rs), ulps(c, rc)].into_iter().enumerate() {
            if e > w[k].0 {
                w[k] = (e, x);
            }
        }
    }
    w
}

/// xorshift64*.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn assert_below_one_ulp(what: &str, w: [(f64, f64); 2]) {
    eprintln!(
        "{what}: worst sine {:.3} ulp at x = {:e}, cosine {:.3} ulp at x = {:e}",
        w[0].0, w[0].1, w[1].0, w[1].1
    );
    for (name, (e, x)) in ["sin", "cos"].iter().zip(w) {
        assert!(e < 1.0, "{what}: {name}({x:e}) is {e} ulp off");
    }
}

#[test]
fn the_reference_is_pi() {
    let parts = half_pi_parts();
    // The leading part is π/2 truncated to 53 bits: std's π/2 or one ulp below it.
    let ulp = f64::EPSILON;
    assert!((parts[0] - core::f64::consts::FRAC_PI_2).abs() <= ulp);
    // sin(π as a double) = π − fl(π) to first order: 1.2246467991473532e-16, the published
    // value; its double-double must agree with the difference of the two expansions of π.
    let (s, _) = reference(core::f64::consts::PI);
    assert_eq!(s.0, 1.224_646_799_147_353_2e-16);
    // sin² + cos² = 1 to double-double accuracy on a few arguments.
    for x in [0.3, 1.0, 2.5, 100.0, 9_999.0] {
        let (s, c) = reference(x);
        let one = s.mul(s).add(c.mul(c));
        assert!((one.0 - 1.0 + one.1).abs() < 1e-30, "{x}: {one:?}");
    }
}

#[test]
fn below_one_ulp_on_a_million_random_arguments() {
    let mut rng = Rng(0x853c_49e6_748f_ea9b);
    // Uniform in ±10⁴, and log-uniform magnitudes from 2⁻³⁰ to 10⁴ (the small angles of a
    // joint near zero), each half of the draws.
    let xs = (0..1_000_000).map(|i| {
        let sign = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
        if i % 2 == 0 {
            sign * KERNEL_LIMIT * rng.unit()
        } else {
            sign * (2f64.ln() * -30.0 + rng.unit() * (KERNEL_LIMIT.ln() + 30.0 * 2f64.ln())).exp()
        }
    });
    assert_below_one_ulp("random", worst(xs));
}

#[test]
fn below_one_ulp_at_every_double_nearest_a_multiple_of_half_pi() {
    let parts = half_pi_parts();
    let kmax = (KERNEL_LIMIT / core::f64::consts::FRAC_PI_2) as i64;
    let mut xs = Vec::new();
    for k in -kmax..=kmax {
        if k == 0 {
            continue;
        }
        // The double nearest k·π/2: the exact sum's leading double.
        let k = k as f64;
        let mut terms = Vec::new();
        for c in parts {
            let (p, e) = two_prod(k, c);
            terms.extend([p, e]);
        }
        let nearest = exact_sum(&terms).0;
        let mut x = nearest;
        xs.push(x);
        // Two neighbours on each side.
        for _ in 0..2 {
            x = f64::from_bits(x.to_bits() + 1);
            xs.push(x);
        }
        x = nearest;
        for _ in 0..2 {
            x = f64::from_bits(x.to_bits() - 1);
            xs.push(x);
        }
        // Just far enough for the two-part reduction, where it is least accurate.
        for d in [1.0001, 1.5] {
            xs.push(nearest + d * EXACT_BELOW);
            xs.push(nearest - d * EXACT_BELOW);
        }
    }
    assert!(xs.len() > 100_000);
    assert_below_one_ulp("nearest k·π/2", worst(xs.iter().copied()));
}

/// The kernel's batch of K angles equals the kernel on each, and `sin_cos` is the batch or
/// the shim as [`KERNEL`] says.
fn batch_matches_the_kernel<const K: usize>(rng: &mut Rng, rounds: usize) {
    for round in 0..rounds {
        // Mostly joint-sized angles; every tenth batch with a lane on a multiple of π/2.
        let mut x: [f64; K] = core::array::from_fn(|_| 8.0 * (rng.unit() - 0.5));
        if round % 10 == 0 {
            x[round % K] = (round % 5) as f64 * core::f64::consts::FRAC_PI_2;
        }
        let (s, c) = kernel_batch(x);
        let (ss, cc) = sin_cos(x);
        for i in 0..K {
            let shim = mmgen_runtime::math::sin_cos(x[i]);
            let (es, ec) = if x[i] == 0.0 {
                shim
            } else {
                kernel_sin_cos(x[i])
            };
            assert_eq!(
                (s[i].to_bits(), c[i].to_bits()),
                (es.to_bits(), ec.to_bits()),
                "{x:?}"
            );
            let (es, ec) = if KERNEL { (es, ec) } else { shim };
            assert_eq!(
                (ss[i].to_bits(), cc[i].to_bits()),
                (es.to_bits(), ec.to_bits()),
                "{x:?}"
            );
        }
    }
}

#[test]
fn the_batch_is_the_kernel_lane_by_lane() {
    // Fewer angles than a chunk, a chunk and a part, whole chunks, the most a robot has.
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    batch_matches_the_kernel::<1>(&mut rng, 2_000);
    batch_matches_the_kernel::<3>(&mut rng, 2_000);
    batch_matches_the_kernel::<5>(&mut rng, 2_000);
    batch_matches_the_kernel::<7>(&mut rng, 10_000);
    batch_matches_the_kernel::<8>(&mut rng, 2_000);
    batch_matches_the_kernel::<13>(&mut rng, 2_000);
    batch_matches_the_kernel::<16>(&mut rng, 2_000);
}

#[test]
fn the_batch_takes_the_shim_beyond_the_kernel() {
    let xs = [
        0.0,
        -0.0,
        KERNEL_LIMIT,
        -KERNEL_LIMIT,
        f64::from_bits(KERNEL_LIMIT.to_bits() + 1),
        1e300,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        f64::MIN_POSITIVE / 4.0,
        0.7,
        -3.0,
    ];
    let (s, c) = kernel_batch(xs);
    for (i, x) in xs.iter().enumerate() {
        let inside = x.abs() <= KERNEL_LIMIT && *x != 0.0;
        let (es, ec) = if inside {
            kernel_sin_cos(*x)
        } else {
            mmgen_runtime::math::sin_cos(*x)
        };
        assert_eq!(
            (s[i].to_bits(), c[i].to_bits()),
            (es.to_bits(), ec.to_bits()),
            "{x}"
        );
    }
    // Signed zero and NaN as libm gives them.
    assert!(s[1] == 0.0 && s[1].is_sign_negative());
    assert!(s[8].is_nan() && c[8].is_nan() && s[6].is_nan());
}
