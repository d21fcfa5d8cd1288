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
fn base_regressor(b: Bencher) {
    let s = states();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        g::base_regressor(black_box(&s[i].0), black_box(&s[i].1), black_box(&s[i].2))
    });
}

#[divan::bench]
fn payload_regressor(b: Bencher) {
    let s = states();
    let mut i = 0;
    b.bench_local(|| {
        i = (i + 1) & (STATES - 1);
        g::payload_regressor(black_box(&s[i].0), black_box(&s[i].1), black_box(&s[i].2))
    });
}

/// The step of [`combined_step`] with a payload on the task link: its torques, and its share
/// of H and Ḣ in the weight.
#[divan::bench]
fn combined_step_with_payload(b: Bencher) {
    let s = states();
    let mut config = g::CONFIG;
    config.payload = Some(mmgen_runtime::Payload::new(
        0.3,
        [-0.05, 0.0, 0.0],
        [[1e-4, 0.0, 0.0], [0.0, 2e-4, 0.0], [0.0, 0.0, 2e-4]],
    ));
    let mut controller = g::Combined::new(config, [0.0; g::P]);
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

/// One controller step and the forward dynamics of each robot at a fixed, regular state:
/// the platform off the origin and turned, the arm a little off its rest posture, moving
/// slowly (well inside every limit, so the safe hold's checks pass and the law runs). States
/// drawn as above would put the Panda beyond its joint limits, where the step is the hold,
/// and any robot now and then near a singularity, where J W⁻¹ Jᵀ is damped after a bisection.
mod fixed_state {
    /// The benches of one emitted crate at the state `q`, `qd`.
    macro_rules! robot {
        ($robot:ident, $q:expr, $qd:expr) => {
            mod $robot {
                use ::$robot as g;
                use divan::{Bencher, black_box};

                const Q: [f64; g::N] = $q;
                const QD: [f64; g::N] = $qd;

                /// `Combined::step` at `q`, `qd`, towards the pose of `q` moved by `offset`
                /// per joint and held still, with `config`; `check` looks at the first step's
                /// status (what the bench measures), and no step may be the hold.
                fn step(
                    b: Bencher,
                    config: g::Config,
                    qd: &[f64; g::N],
                    offset: f64,
                    check: impl Fn(&g::Status) -> bool,
                ) {
                    let target: [f64; g::N] = core::array::from_fn(|i| Q[i] + offset);
                    let reference = mmgen_runtime::Reference::at(g::task_pose(&target));
                    // At rest: `[0.0; P]`, or a differential drive's (v, ω) = 0.
                    let mut controller = g::Combined::new(config, Default::default());
                    let first = controller.step(&Q, qd, &reference, None, 0.002);
                    assert!(check(&first.status), "{:?}", first.status);
                    b.bench_local(|| {
                        controller.step(
                            black_box(&Q),
                            black_box(qd),
                            black_box(&reference),
                            None,
                            0.002,
                        )
                    });
                    assert!(controller.fault().is_none(), "the bench measured the hold");
                }

                /// `Combined::step` with the crate's `CONFIG` (its posture law, its default
                /// hold, every limit kept): the checks, `State::new`, the acceleration
                /// (3.2)–(3.4) within the limits and the arm torques (3.8), towards a pose held
                /// still 0.01 rad per joint away. At this state the platform's acceleration
                /// limits bind on all three robots (the arm's speeds damped at K_d = 40/s ask
                /// for more), and the Panda's task is scaled to 0.52 by its joint 2 (7.5 rad/s²).
                #[divan::bench]
                fn combined_step(b: Bencher) {
                    step(b, g::CONFIG, &QD, 0.01, |s| {
                        s.fault.is_none() && !s.singular
                    });
                }

                /// The same step with `Limits::OFF`: against `combined_step`, what keeping
                /// the limits costs where they bind.
                #[divan::bench]
                fn combined_step_limits_off(b: Bencher) {
                    let config = g::Config {
                        limits: g::Limits::OFF,
                        ..g::CONFIG
                    };
                    step(b, config, &QD, 0.01, |s| !s.limits.any());
                }

                /// The step with every limit kept where none binds: at rest, the pose held
                /// where it is, so the command is the law's (the bounds and the checks only).
                #[divan::bench]
                fn combined_step_at_rest(b: Bencher) {
                    step(b, g::CONFIG, &[0.0; g::N], 0.0, |s| !s.limits.any());
                }

                /// The step where limits bind: a pose held 0.3 rad per joint away asks for
                /// accelerations beyond the limits, and the saturation in the null space runs.
                #[divan::bench]
                fn combined_step_limits_binding(b: Bencher) {
                    step(b, g::CONFIG, &QD, 0.3, |s| s.limits.any());
                }

                /// `forward_dynamics` (2.6): `State::new`, `H`, `C q̇`, `g` and the Cholesky
                /// solve.
                #[divan::bench]
                fn forward_dynamics(b: Bencher) {
                    let tau: [f64; g::N] = core::array::from_fn(|i| 0.5 - 0.1 * i as f64);
                    b.bench_local(|| {
                        g::forward_dynamics(black_box(&Q), black_box(&QD), black_box(&tau))
                    });
                }
            }
        };
    }

    // The arm elbow-up, reaching forward (the sim's starting shape; absolute angles).
    robot!(
        xr4000_arm4,
        [0.3, -0.2, 0.4, 0.9, 0.3, -0.3, -0.9],
        [0.1, -0.05, 0.05, 0.2, -0.1, 0.15, -0.2]
    );
    // Near the description's rest posture, the upright UR5 with its wrist down.
    robot!(
        ur5_ridgeback,
        [0.3, -0.2, 0.4, 0.1, -1.4708, 1.4708, -1.6708, -1.4708, 0.1],
        [0.1, -0.05, 0.05, 0.2, -0.1, 0.15, -0.2, 0.1, -0.15]
    );
    // The same UR5 on a differential drive: the controller in u = (v, ω, 0, q̇_m), the same
    // joint coordinates and speeds (the slot 0), against `ur5_ridgeback`'s step.
    robot!(
        ur5_differential,
        [0.3, -0.2, 0.4, 0.1, -1.4708, 1.4708, -1.6708, -1.4708, 0.1],
        [0.1, -0.05, 0.0, 0.2, -0.1, 0.15, -0.2, 0.1, -0.15]
    );
    // Near Franka's ready pose, the description's rest posture.
    robot!(
        panda_mobile,
        [
            0.3, -0.2, 0.4, 0.1, -0.6854, -0.1, -2.2562, 0.1, 1.4708, 0.8854
        ],
        [0.1, -0.05, 0.05, 0.2, -0.1, 0.15, -0.2, 0.1, -0.15, 0.2]
    );
}

/// The sine/cosine kernel on 7 angles (the UR5 on its platform: yaw and six arm joints)
/// against 7 calls of the shims it replaces: `libm::sincos` (the runtime's default shim) and
/// std's `sin_cos` (glibc's, the `std` feature's).
mod trig {
    use divan::{Bencher, black_box};

    fn angles() -> Vec<[f64; 7]> {
        (0..64)
            .map(|i| core::array::from_fn(|j| 3.0 * (((i * 7 + j) as f64) * 0.37).sin()))
            .collect()
    }

    #[divan::bench]
    fn kernel_7(b: Bencher) {
        let x = angles();
        let mut i = 0;
        b.bench_local(|| {
            i = (i + 1) & 63;
            mmgen_runtime::trig::kernel_batch(black_box(x[i]))
        });
    }

    #[divan::bench]
    fn libm_7(b: Bencher) {
        let x = angles();
        let mut i = 0;
        b.bench_local(|| {
            i = (i + 1) & 63;
            black_box(x[i]).map(libm::sincos)
        });
    }

    #[divan::bench]
    fn std_7(b: Bencher) {
        let x = angles();
        let mut i = 0;
        b.bench_local(|| {
            i = (i + 1) & 63;
            black_box(x[i]).map(f64::sin_cos)
        });
    }
}

/// The runtime-parameter form (`xr4000_arm4_runtime`, the same robot with β an argument)
/// beside the specialised functions above, at the description's values hidden from the
/// optimiser (`black_box`), so that nothing folds back into constants.
mod runtime_parameters {
    use super::*;
    use xr4000_arm4_runtime as r;

    fn parameters() -> r::Parameters {
        black_box(r::Parameters::DESCRIPTION)
    }

    #[divan::bench]
    fn arm_torque(b: Bencher) {
        let (s, p) = (states(), parameters());
        let mut i = 0;
        b.bench_local(|| {
            i = (i + 1) & (STATES - 1);
            r::arm_torque(
                black_box(&s[i].0),
                black_box(&s[i].1),
                black_box(&s[i].2),
                black_box(&p),
            )
        });
    }

    #[divan::bench]
    fn mass_matrix(b: Bencher) {
        let (s, p) = (states(), parameters());
        let mut i = 0;
        b.bench_local(|| {
            i = (i + 1) & (STATES - 1);
            r::mass_matrix(black_box(&s[i].0), black_box(&p))
        });
    }

    #[divan::bench]
    fn h_m(b: Bencher) {
        let (s, p) = (states(), parameters());
        let mut i = 0;
        b.bench_local(|| {
            i = (i + 1) & (STATES - 1);
            r::h_m(black_box(&s[i].0), black_box(&p))
        });
    }

    #[divan::bench]
    fn specialised_h_m(b: Bencher) {
        let s = states();
        let mut i = 0;
        b.bench_local(|| {
            i = (i + 1) & (STATES - 1);
            g::h_m(black_box(&s[i].0))
        });
    }

    #[divan::bench]
    fn combined_step(b: Bencher) {
        let s = states();
        let mut controller = r::Combined::new(r::CONFIG, [0.0; r::P]);
        controller.parameters = Some(parameters());
        let mut i = 0;
        b.bench_local(|| {
            i = (i + 1) & (STATES - 1);
            let q = &s[i].0;
            let x = r::forward_kinematics(q);
            let reference = r::Reference {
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
}
