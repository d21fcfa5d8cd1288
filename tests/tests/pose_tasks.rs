//! Orientation tasks on the emitted crates: the UR5 on its base with a full pose task
//! (`robots/ur5_ridgeback.toml`, TASK = 6) and the PUMA 560 on the XR4000 with a planar pose
//! (`robots/puma560_xr4000.toml`: x, y and the heading of link 6's x axis, a tool that tilts,
//! so the heading row is combined at run time from the angular kinematics).
//!
//! Expected values come from outside the code under test: the PUMA's heading from the
//! independent DH kinematics of `common::rnea` (atan2 of its tool rotation) and finite
//! differences of it; orientation errors from nalgebra's rotation logarithm; the closed loop's
//! error from the solution of ë + K_d ė + K_p e = 0. (The UR5's tool rotation and its angular
//! rows are checked against the independent URDF model in `urdf_robots.rs`.)

#![allow(clippy::needless_range_loop)]

mod common;

use std::f64::consts::PI;

use common::{Rng, d1, d2, rnea, shifted, unit};
use mmgen_runtime::{PlanarPose, Pose, Reference};

use common::{M3, mat3_mul as mul, mat3_transpose as transpose, rotation_log as log};

/// The rotation by `angle` about the unit `axis`, by nalgebra.
fn about(axis: [f64; 3], angle: f64) -> M3 {
    let r = nalgebra::Rotation3::from_axis_angle(
        &nalgebra::Unit::new_normalize(nalgebra::Vector3::from(axis)),
        angle,
    );
    std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)]))
}

fn wrap(a: f64) -> f64 {
    let e = a.rem_euclid(2.0 * PI);
    if e > PI { e - 2.0 * PI } else { e }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

// ---------------------------------------------------------------------------------------------
// The PUMA's planar pose against its independent DH kinematics.

#[test]
fn planar_pose_heading_row_matches_the_independent_kinematics() {
    use puma560_xr4000 as g;
    let robot = common::robot("puma560_xr4000");
    let n = g::N;
    let a = |v: &[f64]| -> [f64; g::N] { v.try_into().unwrap() };
    // Task coordinates near `at`: the tool point, and the heading unwrapped about at's.
    let x = |at: &[f64], q: &[f64]| {
        let heading = |q: &[f64]| {
            let r = rnea::tool_rotation(&robot, q);
            r[1][0].atan2(r[0][0])
        };
        let mut x = rnea::task_position(&robot, q);
        x.push(heading(at) + wrap(heading(q) - heading(at)));
        x
    };
    let mut rng = Rng::new(0x5eed_0001);
    let (mut checked, mut worst) = (0, [0.0f64; 4]);
    for _ in 0..10_000 {
        if checked == 200 {
            break;
        }
        let q = rng.vector(n, -PI, PI);
        let qd = rng.vector(n, -1.5, 1.5);
        let r = rnea::tool_rotation(&robot, &q);
        // Away from the heading's singularity (the tool's x axis vertical, D = 0).
        if r[0][0].powi(2) + r[1][0].powi(2) < 0.25 {
            continue;
        }
        checked += 1;
        let st = g::State::new(&a(&q));
        for (got, expected) in [(g::tool_rotation(&a(&q)), r), (st.tool_rotation(), r)] {
            assert!(
                max_abs(
                    &(0..9)
                        .map(|k| got[k / 3][k % 3] - expected[k / 3][k % 3])
                        .collect::<Vec<_>>()
                ) < 1e-12
            );
        }
        let pose: PlanarPose = st.task_pose();
        let x0 = x(&q, &q);
        assert!(
            (pose.position[0] - x0[0]).abs() < 1e-12 && (pose.position[1] - x0[1]).abs() < 1e-12
        );
        assert!(wrap(pose.heading - x0[2]).abs() < 1e-12);
        let (h1, h2) = (1e-3, 2e-3);
        let j = st.jacobian();
        let jdqd = st.jacobian_dot_qd(&a(&qd));
        let jdot = st.jacobian_dot(&a(&qd));
        let j_free = g::jacobian(&a(&q));
        assert_eq!(j, j_free, "free and State agree exactly");
        let jd_fd = d2(|s| x(&q, &shifted(&q, &qd, s)), h2);
        for c in 0..n {
            let col = d1(|s| x(&q, &shifted(&q, &unit(n, c), s)), h1);
            let col_dot = d1(
                |s| {
                    let qs = shifted(&q, &qd, s);
                    d1(|u| x(&qs, &shifted(&qs, &unit(n, c), u)), h2)
                },
                h2,
            );
            for row in 0..3 {
                worst[0] = worst[0].max((j[row][c] - col[row]).abs());
                worst[2] = worst[2].max((jdot[row][c] - col_dot[row]).abs());
            }
        }
        for row in 0..3 {
            worst[1] = worst[1].max((jdqd[row] - jd_fd[row]).abs() / (1.0 + jd_fd[row].abs()));
            let jdot_qd: f64 = (0..n).map(|k| jdot[row][k] * qd[k]).sum();
            worst[3] = worst[3].max((jdot_qd - jdqd[row]).abs() / (1.0 + jdqd[row].abs()));
        }
    }
    // Fourth-order differences with steps 1–2 mm: truncation ~h⁴, rounding ~ε/h².
    println!(
        "J {:.1e}, J̇q̇ {:.1e}, J̇ {:.1e}, J̇·q̇ − J̇q̇ {:.1e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert_eq!(
        checked, 200,
        "too few states away from the heading's singularity"
    );
    assert!(worst[0] < 1e-8, "J vs FD: {}", worst[0]);
    assert!(worst[1] < 1e-6, "J̇ q̇ vs FD: {}", worst[1]);
    assert!(worst[2] < 1e-6, "J̇ vs FD: {}", worst[2]);
    assert!(worst[3] < 1e-12, "J̇ · q̇ vs J̇ q̇: {}", worst[3]);
}

// ---------------------------------------------------------------------------------------------
// The controller: J q̈_c + J̇ q̇ is the commanded task acceleration, for both kinds of pose.

/// `(ẋ_c, J q̈_c + J̇ q̇)` at a random state of crate `$g`, with its error `$error` computed
/// independently.
macro_rules! task_acceleration_is_realised {
    ($name:ident, $g:ident, $reference:expr, $error:expr) => {
        #[test]
        fn $name() {
            use $g as g;
            let mut rng = Rng::new(0x5eed_0002);
            let controller = g::Combined::new(g::CONFIG, [0.0; g::P]);
            let (kp, kd) = (g::CONFIG.kp, g::CONFIG.kd);
            let mut checked = 0;
            for _ in 0..10_000 {
                if checked == 100 {
                    break;
                }
                let q: [f64; g::N] = rng.vector(g::N, -PI, PI).try_into().unwrap();
                let qd: [f64; g::N] = rng.vector(g::N, -1.0, 1.0).try_into().unwrap();
                let model = g::State::new(&q);
                let reference: g::Reference = $reference(&mut rng, &model);
                let (qdd, status) = controller.acceleration(&model, &qd, &reference, None);
                if status.singular {
                    continue;
                }
                checked += 1;
                let e: [f64; g::TASK] = $error(&reference, &model);
                let (j, jdqd) = (model.jacobian(), model.jacobian_dot_qd(&qd));
                for i in 0..g::TASK {
                    let xd: f64 = (0..g::N).map(|k| j[i][k] * qd[k]).sum();
                    let expected = reference.rdd[i] + kd[i] * (reference.rd[i] - xd) + kp[i] * e[i];
                    let got: f64 = (0..g::N).map(|k| j[i][k] * qdd[k]).sum::<f64>() + jdqd[i];
                    assert!(
                        (got - expected).abs() < 1e-9 * (1.0 + expected.abs()),
                        "row {i}: {got} vs {expected} at q = {q:?}"
                    );
                }
            }
            assert_eq!(checked, 100, "too few regular states");
        }
    };
}

task_acceleration_is_realised!(
    pose_task_acceleration_is_realised,
    ur5_ridgeback,
    |rng: &mut Rng, model: &ur5_ridgeback::State| {
        let now = model.task_pose();
        Reference {
            r: Pose {
                position: std::array::from_fn(|i| now.position[i] + rng.uniform(-0.1, 0.1)),
                rotation: mul(
                    &about(
                        std::array::from_fn(|_| rng.uniform(-1.0, 1.0)),
                        rng.uniform(0.0, 3.0),
                    ),
                    &now.rotation,
                ),
            },
            rd: std::array::from_fn(|_| rng.uniform(-1.0, 1.0)),
            rdd: std::array::from_fn(|_| rng.uniform(-1.0, 1.0)),
        }
    },
    |reference: &ur5_ridgeback::Reference, model: &ur5_ridgeback::State| {
        let (p, r) = (model.forward_kinematics(), model.tool_rotation());
        let o = log(&mul(&reference.r.rotation, &transpose(&r)));
        let d = reference.r.position;
        [d[0] - p[0], d[1] - p[1], d[2] - p[2], o[0], o[1], o[2]]
    }
);

task_acceleration_is_realised!(
    planar_pose_task_acceleration_is_realised,
    puma560_xr4000,
    |rng: &mut Rng, _model: &puma560_xr4000::State| Reference {
        r: PlanarPose {
            position: [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
            heading: rng.uniform(-10.0, 10.0),
        },
        rd: std::array::from_fn(|_| rng.uniform(-1.0, 1.0)),
        rdd: std::array::from_fn(|_| rng.uniform(-1.0, 1.0)),
    },
    |reference: &puma560_xr4000::Reference, model: &puma560_xr4000::State| {
        let (p, r) = (model.forward_kinematics(), model.tool_rotation());
        let heading = r[1][0].atan2(r[0][0]);
        [
            reference.r.position[0] - p[0],
            reference.r.position[1] - p[1],
            wrap(reference.r.heading - heading),
        ]
    }
);

// ---------------------------------------------------------------------------------------------
// The closed loop on an ideal plant: the platform realises its commanded acceleration (an ideal
// velocity loop), the arm moves by the full model under the commanded torques.

/// One semi-implicit Euler step of the UR5 on its base under `command`, by the full model's
/// arm rows: H_mm q̈_m = τ_m − H_mp q̈_p − (C q̇ + g)_m, solved by nalgebra.
fn ur5_plant_step(q: &mut [f64; 9], qd: &mut [f64; 9], command: &ur5_ridgeback::Command, dt: f64) {
    use ur5_ridgeback as g;
    let (h, c, grav) = (g::mass_matrix(q), g::coriolis_qd(q, qd), g::gravity(q));
    let mut qdd = [0.0; g::N];
    qdd[..g::P].copy_from_slice(&command.acceleration[..g::P]);
    let a = nalgebra::SMatrix::<f64, { g::M }, { g::M }>::from_fn(|r, k| h[g::P + r][g::P + k]);
    let b = nalgebra::SVector::<f64, { g::M }>::from_fn(|r, _| {
        let i = g::P + r;
        command.arm_torque[r] - (0..g::P).map(|k| h[i][k] * qdd[k]).sum::<f64>() - c[i] - grav[i]
    });
    let arm = a.cholesky().expect("H_m is positive definite").solve(&b);
    qdd[g::P..].copy_from_slice(arm.as_slice());
    for i in 0..g::N {
        qd[i] += dt * qdd[i];
        q[i] += dt * qd[i];
    }
}

/// `[position error; θu of R_d Rᵀ]` of the UR5's tool against `reference`.
fn ur5_error(reference: &Pose, q: &[f64; 9]) -> [f64; 6] {
    let (p, r) = (
        ur5_ridgeback::forward_kinematics(q),
        ur5_ridgeback::tool_rotation(q),
    );
    let o = log(&mul(&reference.rotation, &transpose(&r)));
    let d = reference.position;
    [d[0] - p[0], d[1] - p[1], d[2] - p[2], o[0], o[1], o[2]]
}

/// A configuration of the UR5 away from its singularities, on the base at the origin.
const UR5_START: [f64; 9] = [0.0, 0.0, 0.0, 0.3, -1.4, 1.5, -1.6, -1.4, 0.2];

#[test]
fn small_pose_errors_decay_as_3_11() {
    use ur5_ridgeback as g;
    let (mut q, mut qd) = (UR5_START, [0.0; g::N]);
    let now = g::task_pose(&q);
    // 1 cm and 10 mrad off, about a skew axis.
    let reference = Reference::at(Pose {
        position: [
            now.position[0] + 0.01,
            now.position[1] - 0.008,
            now.position[2] + 0.005,
        ],
        rotation: mul(&about([0.3, -0.5, 0.8], 0.01), &now.rotation),
    });
    let e0 = ur5_error(&reference.r, &q);
    let mut controller = g::Combined::new(g::CONFIG, [0.0; g::P]);
    // Critically damped: K_d² = 4 K_p, e(t) = e₀ (1 + ω t) e^{−ωt}, ω = √K_p.
    let omega = g::CONFIG.kp[0].sqrt();
    assert!((g::CONFIG.kd[0] - 2.0 * omega).abs() < 1e-12);
    let dt = 2e-4;
    let mut worst = [0.0f64; 2];
    for step in 1..=2500 {
        let command = controller.step(&q, &qd, &reference, None, dt);
        assert_eq!(command.status.fault, None);
        ur5_plant_step(&mut q, &mut qd, &command, dt);
        let t = f64::from(step) * dt;
        let e = ur5_error(&reference.r, &q);
        for i in 0..6 {
            let expected = e0[i] * (1.0 + omega * t) * (-omega * t).exp();
            worst[i / 3] = worst[i / 3].max((e[i] - expected).abs());
        }
    }
    let scale = [max_abs(&e0[..3]), max_abs(&e0[3..])];
    println!(
        "worst deviation from (3.11): position {:.2e} of e₀, orientation {:.2e} of e₀",
        worst[0] / scale[0],
        worst[1] / scale[1]
    );
    // The integration's error is of order ω·dt = 4·10⁻³ of e₀; the rotation vector's rate is
    // ω_d − ω only to first order in the error (10⁻² rad here).
    assert!(worst[0] < 1e-2 * scale[0], "position: {worst:?}");
    assert!(worst[1] < 2e-2 * scale[1], "orientation: {worst:?}");
}

#[test]
fn a_170_degree_orientation_error_converges() {
    use ur5_ridgeback as g;
    let (mut q, mut qd) = (UR5_START, [0.0; g::N]);
    let now = g::task_pose(&q);
    // 170° about the tool's own z axis (world coordinates: R's third column).
    let z = [now.rotation[0][2], now.rotation[1][2], now.rotation[2][2]];
    let reference = Reference::at(Pose {
        position: now.position,
        rotation: mul(&about(z, 170f64.to_radians()), &now.rotation),
    });
    let start = ur5_error(&reference.r, &q);
    let norm = (start[3] * start[3] + start[4] * start[4] + start[5] * start[5]).sqrt();
    assert!((norm - 170f64.to_radians()).abs() < 1e-9, "{start:?}");
    // A half turn at K_p = 400 /s² spins the wrist past twice its speed limit, which the safe
    // hold would (rightly) stop: on this ideal plant only the non-finite checks stay.
    let config = g::Config {
        hold: g::Hold::NON_FINITE_ONLY,
        ..g::CONFIG
    };
    let mut controller = g::Combined::new(config, [0.0; g::P]);
    let dt = 1e-3;
    for _ in 0..3000 {
        let command = controller.step(&q, &qd, &reference, None, dt);
        assert_eq!(command.status.fault, None);
        assert!(command.arm_torque.iter().all(|t| t.is_finite()));
        ur5_plant_step(&mut q, &mut qd, &command, dt);
    }
    let e = ur5_error(&reference.r, &q);
    let angle = (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt();
    println!(
        "after 3 s: orientation error {angle:.2e} rad, position error {:.2e} m",
        max_abs(&e[..3])
    );
    assert!(angle < 1e-4, "orientation error after 3 s: {angle} rad");
    assert!(max_abs(&e[..3]) < 1e-4, "position error after 3 s: {e:?}");
}
