//! What the timing examples share: the robots they time, the states they draw and the clock
//! they read.

/// `$m!(…)` with the emitted crate of every robot in `robots/` (the report checks the list
/// against the directory).
#[macro_export]
macro_rules! each_robot {
    ($m:ident $(, $arg:expr)*) => {
        $m!($($arg,)* xr4000_arm4, xr4000_arm4_relative, ur5_ridgeback, panda_mobile,
            puma560_xr4000, arm4_fixed, planar2r_vertical, scara_lift, xr4000_arm4_perturbed,
            ur5_ridgeback_perturbed, ur5_differential)
    };
}

use std::hint::black_box;
use std::time::Instant;

/// xorshift64*: the same states on every run.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        lo + (hi - lo) * ((x >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// One state: q, q̇, q̈.
pub type Sample<const N: usize> = ([f64; N], [f64; N], [f64; N]);

/// `count` states: q in ±π (the platform's x and y, where it has them, in ±1 m), q̇ and q̈ in
/// ±1; from the seed 0x9e3779b97f4a7c15, so every run and every peer sees the same ones.
pub fn states<const N: usize>(count: usize, platform: bool) -> Vec<Sample<N>> {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let pi = core::f64::consts::PI;
    (0..count)
        .map(|_| {
            let q = core::array::from_fn(|i| {
                if platform && i < 2 {
                    rng.uniform(-1.0, 1.0)
                } else {
                    rng.uniform(-pi, pi)
                }
            });
            let qd = core::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            let qdd = core::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            (q, qd, qdd)
        })
        .collect()
}

/// ns per call of `call` on every sample: the median over 15 rounds after a warm-up round.
pub fn time<R, const N: usize>(
    samples: &[Sample<N>],
    mut call: impl FnMut(&Sample<N>) -> R,
) -> f64 {
    for s in samples {
        black_box(call(black_box(s)));
    }
    let mut rounds: Vec<f64> = (0..15)
        .map(|_| {
            let t0 = Instant::now();
            for s in samples {
                black_box(call(black_box(s)));
            }
            t0.elapsed().as_nanos() as f64 / samples.len() as f64
        })
        .collect();
    rounds.sort_by(f64::total_cmp);
    rounds[rounds.len() / 2]
}
