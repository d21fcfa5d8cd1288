//! The emitted xr4000_arm4 crate against the numeric Newton–Euler baseline, on the same states.
//! Run with `cargo bench -p mmgen-tests --bench generated`.

use divan::{Bencher, black_box};
use xr4000_arm4 as g;

#[allow(dead_code)]
#[path = "../tests/common/rnea.rs"]
mod rnea;

fn main() {
    divan::main();
}

/// How many states the benchmarks cycle through (a power of two: the index wraps by a mask,
/// not a division, so the loop overhead stays negligible).
const STATES: usize = 64;

/// Deterministic pseudo-random states, cycled so that nothing folds into constants.
fn states() -> Vec<([f64; g::N], [f64; g::N], [f64; g::N])> {
    let mut x: u64 = 0x2545_f491;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    };
    (0..64)
        .map(|_| {
            (
                core::array::from_fn(|_| next()),
                core::array::from_fn(|_| next()),
                core::array::from_fn(|_| next()),
            )
        })
        .collect()
}

fn params() -> rnea::Params {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/xr4000_arm4.toml");
    rnea::Params::new(&mmgen::Robot::from_path(std::path::Path::new(path)).unwrap())
}

#[divan::bench]
fn arm_torque(b: Bencher) {
    let s = states();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        g::arm_torque(black_box(&s[i].0), black_box(&s[i].1), black_box(&s[i].2))
    });
}

#[divan::bench]
fn arm_torque_on_state(b: Bencher) {
    let s = states();
    let st: Vec<g::State> = s.iter().map(|x| g::State::new(&x.0)).collect();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        black_box(&st[i]).arm_torque(black_box(&s[i].1), black_box(&s[i].2))
    });
}

#[divan::bench]
fn state_new(b: Bencher) {
    let s = states();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        g::State::new(black_box(&s[i].0))
    });
}

#[divan::bench]
fn five_sin_cos_floor(b: Bencher) {
    let s = states();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        let q = black_box(&s[i].0);
        [
            libm::sincos(q[2]),
            libm::sincos(q[3]),
            libm::sincos(q[4]),
            libm::sincos(q[5]),
            libm::sincos(q[6]),
        ]
    });
}

#[divan::bench]
fn mass_matrix(b: Bencher) {
    let s = states();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        g::mass_matrix(black_box(&s[i].0))
    });
}

#[divan::bench]
fn c_pmm_qd(b: Bencher) {
    let s = states();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        g::c_pmm_qd(black_box(&s[i].0), black_box(&s[i].1))
    });
}

#[divan::bench]
fn baseline_rnea_arm_torque(b: Bencher) {
    let (s, p) = (states(), params());
    let mut out = [0.0; g::M];
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        p.arm_torque_into(
            black_box(&s[i].0),
            black_box(&s[i].1),
            black_box(&s[i].2),
            &mut out,
        );
        out
    });
}

#[divan::bench]
fn baseline_rnea_mass_matrix(b: Bencher) {
    let (s, p) = (states(), params());
    let mut out = [0.0; g::N * g::N];
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        p.mass_matrix_into(black_box(&s[i].0), &mut out);
        out
    });
}

#[divan::bench]
fn baseline_rnea_c_pmm_qd(b: Bencher) {
    // C q̇ by the recursion with q̈ = 0 and no gravity: its arm rows are C_pmm q̇.
    let (s, p) = (states(), params());
    let zero = [0.0; g::N];
    let mut out = [0.0; g::M];
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        p.arm_torque_into(black_box(&s[i].0), black_box(&s[i].1), &zero, &mut out);
        out
    });
}

#[divan::bench]
fn five_sin_cos_std(b: Bencher) {
    let s = states();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        let q = black_box(&s[i].0);
        [
            q[2].sin_cos(),
            q[3].sin_cos(),
            q[4].sin_cos(),
            q[5].sin_cos(),
            q[6].sin_cos(),
        ]
    });
}

/// One full combined-controller step (3.2)–(3.8): trigonometry, kinematics, the weighted
/// inverse with exact Ṅ, the platform velocity reference and the arm torques.
#[divan::bench]
fn combined_step(b: Bencher) {
    let s = states();
    let mut controller = g::Combined::new(g::CONFIG, [0.0; g::P]);
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        let q = &s[i].0;
        let x = g::forward_kinematics(q);
        let reference = g::Reference {
            r: [x[0] + 0.01, x[1] - 0.01],
            rd: [0.1, 0.0],
            rdd: [0.0; 2],
        };
        controller.step(
            black_box(q),
            black_box(&s[i].1),
            black_box(&reference),
            None,
            0.002,
        )
    });
}

/// The same step with a null-space reference, which adds `N φ̈` and `Ṅ φ̇` (3.4).
#[divan::bench]
fn combined_step_with_null_reference(b: Bencher) {
    let s = states();
    let mut controller = g::Combined::new(g::CONFIG, [0.0; g::P]);
    let null = g::NullReference {
        phid: [0.01; g::N],
        phidd: [0.0; g::N],
    };
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        let q = &s[i].0;
        let x = g::forward_kinematics(q);
        let reference = g::Reference {
            r: [x[0] + 0.01, x[1] - 0.01],
            rd: [0.1, 0.0],
            rdd: [0.0; 2],
        };
        controller.step(
            black_box(q),
            black_box(&s[i].1),
            black_box(&reference),
            Some(&null),
            0.002,
        )
    });
}
