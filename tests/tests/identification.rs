//! Identification: the emitted base regressor and base parameters reproduce the arm torques,
//! NB is the numeric rank of an independent regressor, the regrouping formulas hold for any
//! parameters and are Khalil & Dombre's on their planar 2R arm, and the payload regressor adds
//! a payload exactly as merging its body into the task link does.

mod common;

use common::{Rng, assert_close, rnea::Params};
use mmgen::{BaseParameters, Rational, Robot};

macro_rules! base_regressor_reproduces_arm_torque {
    ($krate:ident) => {
        #[test]
        fn $krate() {
            use $krate as g;
            let mut rng = Rng::new(0x1d3a ^ g::NB as u64);
            let array = |v: Vec<f64>| -> [f64; g::N] { v.try_into().unwrap() };
            for _ in 0..1000 {
                let q = array(rng.vector(g::N, -3.0, 3.0));
                let qd = array(rng.vector(g::N, -2.0, 2.0));
                let qdd = array(rng.vector(g::N, -5.0, 5.0));
                let st = g::State::new(&q);
                for y in [
                    g::base_regressor(&q, &qd, &qdd),
                    st.base_regressor(&qd, &qdd),
                ] {
                    let tau: Vec<f64> = y
                        .iter()
                        .map(|row| {
                            row.iter()
                                .zip(&g::BASE_PARAMETERS)
                                .map(|(a, b)| a * b)
                                .sum()
                        })
                        .collect();
                    assert_close(&tau, &g::arm_torque(&q, &qd, &qdd), 1e-12, "Y_β β vs τ_m");
                }
            }
        }
    };
}

mod base_regressor_times_base_parameters {
    use super::*;
    base_regressor_reproduces_arm_torque!(arm4_fixed);
    base_regressor_reproduces_arm_torque!(planar2r_vertical);
    base_regressor_reproduces_arm_torque!(puma560_xr4000);
    base_regressor_reproduces_arm_torque!(scara_lift);
    base_regressor_reproduces_arm_torque!(xr4000_arm4);
    base_regressor_reproduces_arm_torque!(xr4000_arm4_relative);
    base_regressor_reproduces_arm_torque!(xr4000_arm4_perturbed);
    base_regressor_reproduces_arm_torque!(ur5_ridgeback);
    base_regressor_reproduces_arm_torque!(ur5_ridgeback_perturbed);
    base_regressor_reproduces_arm_torque!(ur5_differential);
    base_regressor_reproduces_arm_torque!(panda_mobile);
}

/// A random state of `robot`.
fn state(rng: &mut Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        rng.vector(n, -3.0, 3.0),
        rng.vector(n, -2.0, 2.0),
        rng.vector(n, -5.0, 5.0),
    )
}

/// The tests' own standard regressor (Newton–Euler, linear in each body's ten parameters),
/// M × 10·m at one state, columns in the order link by link, each XX … M.
fn numeric_regressor(
    params: &Params,
    robot: &Robot,
    x: &(Vec<f64>, Vec<f64>, Vec<f64>),
) -> Vec<Vec<f64>> {
    let (p, m) = (robot.p(), robot.m());
    let columns: Vec<Vec<f64>> = (p..robot.n())
        .flat_map(|link| (0..10).map(move |k| (link, k)))
        .map(|(link, k)| params.standard_column(link, k, &x.0, &x.1, &x.2))
        .collect();
    (0..m)
        .map(|r| columns.iter().map(|c| c[r]).collect())
        .collect()
}

/// The index of standard parameter (joint, k) in [`numeric_regressor`]'s columns.
fn numeric_index(robot: &Robot, (link, parameter): mmgen::StandardId) -> usize {
    10 * (link - robot.p()) + parameter as usize
}

#[test]
fn nb_is_the_rank_of_an_independent_regressor_and_the_formulas_regroup_any_parameters() {
    for (name, robot) in common::dh_robots() {
        let base = BaseParameters::new(&robot);
        let params = Params::new(&robot);
        let mut rng = Rng::new(0x5eed ^ robot.n() as u64);
        let states: Vec<_> = (0..40).map(|_| state(&mut rng, robot.n())).collect();
        let stacked: Vec<Vec<f64>> = states
            .iter()
            .flat_map(|x| numeric_regressor(&params, &robot, x))
            .collect();
        let cols = 10 * robot.m();
        let a = nalgebra::DMatrix::from_fn(stacked.len(), cols, |i, j| stacked[i][j]);
        let sigma = a.singular_values();
        let largest = sigma.max();
        let rank = sigma.iter().filter(|s| **s > 1e-9 * largest).count();
        assert_eq!(
            base.len(),
            rank,
            "{name}: NB vs the numeric rank (σ = {sigma:?})"
        );
        // The regrouping: for random standard parameters π, Y π = Y_β β(π).
        for _ in 0..5 {
            let pi: Vec<f64> = rng.vector(cols, -1.0, 1.0);
            let beta: Vec<f64> = base
                .formulas
                .iter()
                .map(|terms| {
                    terms
                        .iter()
                        .map(|(j, c)| c.to_f64() * pi[numeric_index(&robot, base.standard[*j])])
                        .sum()
                })
                .collect();
            let kept: Vec<usize> = base
                .kept()
                .into_iter()
                .map(|s| numeric_index(&robot, s))
                .collect();
            for x in states.iter().take(10) {
                let y = numeric_regressor(&params, &robot, x);
                let full: Vec<f64> = y
                    .iter()
                    .map(|row| row.iter().zip(&pi).map(|(a, b)| a * b).sum())
                    .collect();
                let reduced: Vec<f64> = y
                    .iter()
                    .map(|row| kept.iter().zip(&beta).map(|(&k, b)| row[k] * b).sum())
                    .collect();
                assert_close(&reduced, &full, 1e-10, &format!("{name}: Y_β β(π) vs Y π"));
            }
        }
        // The description's own parameters through the numeric regressor: its arm torques.
        let pi: Vec<f64> = (robot.p()..robot.n())
            .flat_map(|l| params.standard_parameters(l))
            .collect();
        for x in states.iter().take(5) {
            let y = numeric_regressor(&params, &robot, x);
            let tau: Vec<f64> = y
                .iter()
                .map(|row| row.iter().zip(&pi).map(|(a, b)| a * b).sum())
                .collect();
            let expected = &params.inverse_dynamics(&x.0, &x.1, &x.2, 1.0)[robot.p()..];
            assert_close(
                &tau,
                expected,
                1e-10,
                &format!("{name}: numeric Y π vs τ_m"),
            );
        }
    }
}

/// The URDF robots' NB against the SVD rank of a regressor from the tests' own URDF
/// Newton–Euler (each body in its URDF link frame: the rank does not depend on the frame).
#[test]
fn nb_of_the_urdf_robots_is_the_rank_of_an_independent_regressor() {
    use common::urdf_model::Body;
    for (name, model) in [
        (
            "ur5_ridgeback",
            common::urdf_robots::ur5_ridgeback_model(common::urdf_robots::UR5),
        ),
        ("panda_mobile", common::urdf_robots::panda_mobile_model()),
    ] {
        let robot = common::robot(name);
        let (p, n) = (model.p(), model.n());
        let mut rng = Rng::new(0x0bad ^ n as u64);
        let states: Vec<_> = (0..40).map(|_| state(&mut rng, n)).collect();
        let unit = |i: usize,
                    (mass, com, inertia): (f64, [f64; 3], [[f64; 3]; 3]),
                    x: &(Vec<f64>, Vec<f64>, Vec<f64>)| {
            let body = Body { mass, com, inertia };
            model
                .with_only_body(i, body)
                .inverse_dynamics(&x.0, &x.1, &x.2)[p..]
                .to_vec()
        };
        let bodies = common::rnea::unit_bodies();
        let mut stacked: Vec<Vec<f64>> = Vec::new();
        for x in &states {
            let mut columns: Vec<Vec<f64>> = Vec::new();
            for i in p..n {
                let mass = unit(i, bodies[9].0, x);
                for &(body, less_unit_mass) in &bodies {
                    let with = unit(i, body, x);
                    columns.push(if less_unit_mass {
                        with.iter().zip(&mass).map(|(a, b)| a - b).collect()
                    } else {
                        with
                    });
                }
            }
            for r in 0..n - p {
                stacked.push(columns.iter().map(|c| c[r]).collect());
            }
        }
        let cols = 10 * (n - p);
        let a = nalgebra::DMatrix::from_fn(stacked.len(), cols, |i, j| stacked[i][j]);
        let sigma = a.singular_values();
        let rank = sigma.iter().filter(|s| **s > 1e-9 * sigma.max()).count();
        assert_eq!(
            BaseParameters::new(&robot).len(),
            rank,
            "{name}: NB vs the numeric rank"
        );
    }
}

/// Khalil & Dombre's planar 2R arm (*Modeling, Identification and Control of Robots*, 2002,
/// §12.4 example): modified DH (joint 2 at `d₂ = L₁` along x₁), inertias about the link frames.
fn planar_2r(gravity: &str) -> Robot {
    let text = format!(
        r#"
name = "kd_2r"
dh = "modified"
gravity = {gravity}
[platform]
dof = 0
[arm]
convention = "relative"
[task]
kind = "planar"
link = "q2"
[[joint]]
name = "q1"
type = "revolute"
alpha = 0
a = 0
theta = 0
d = 0
mass = 2
com = [0.15, 0.01, 0]
inertia = {{ xx = 0.01, yy = 0.02, zz = 0.03 }}
[[joint]]
name = "q2"
type = "revolute"
alpha = 0
a = 0.3
theta = 0
d = 0
mass = 1.5
com = [0.12, -0.02, 0]
inertia = {{ xx = 0.005, yy = 0.006, zz = 0.007 }}
"#
    );
    Robot::from_toml("kd_2r.toml", &text).unwrap()
}

/// A constant angle between joint axes (α = 0.3) is flagged: the set is exact (Y_β β = τ) but
/// may hold more than the numeric rank, as the module documentation of the elimination says.
#[test]
fn a_constant_angle_between_axes_is_flagged() {
    let text = r#"
name = "tilted"
dh = "standard"
gravity = [0, 0, -9.81]
[platform]
dof = 0
[arm]
convention = "relative"
[task]
kind = "position"
link = "q3"
[[joint]]
name = "q1"
type = "revolute"
alpha = 0.3
a = 0.2
theta = 0
d = 0.1
mass = 2
com = [-0.1, 0.01, 0.02]
inertia = { xx = 0.01, yy = 0.02, zz = 0.025 }
[[joint]]
name = "q2"
type = "revolute"
alpha = -0.7
a = 0.25
theta = 0
d = 0
mass = 1.5
com = [-0.12, 0.0, 0.01]
inertia = { xx = 0.004, yy = 0.006, zz = 0.007 }
[[joint]]
name = "q3"
type = "revolute"
alpha = 0
a = 0.1
theta = 0
d = 0
mass = 0.5
com = [-0.05, 0.01, 0]
inertia = { xx = 0.001, yy = 0.002, zz = 0.0025 }
"#;
    let robot = Robot::from_toml("tilted.toml", text).unwrap();
    let base = BaseParameters::new(&robot);
    assert!(base.may_not_be_minimal);
    let params = Params::new(&robot);
    let mut rng = Rng::new(0x711);
    let stacked: Vec<Vec<f64>> = (0..40)
        .flat_map(|_| numeric_regressor(&params, &robot, &state(&mut rng, robot.n())))
        .collect();
    let a = nalgebra::DMatrix::from_fn(stacked.len(), 10 * robot.m(), |i, j| stacked[i][j]);
    let sigma = a.singular_values();
    let rank = sigma.iter().filter(|s| **s > 1e-9 * sigma.max()).count();
    assert!(
        base.len() >= rank,
        "NB {} below the rank {rank}",
        base.len()
    );
}

/// β's formulas as (kept parameter, [(regrouped parameter, coefficient)]).
fn formulas(robot: &Robot, base: &BaseParameters) -> Vec<(String, Vec<(String, Rational)>)> {
    base.formulas
        .iter()
        .map(|terms| {
            (
                base.name(robot, terms[0].0),
                terms[1..]
                    .iter()
                    .map(|(j, c)| (base.name(robot, *j), c.clone()))
                    .collect(),
            )
        })
        .collect()
}

#[test]
fn planar_2r_has_khalil_and_dombres_base_parameters() {
    let l1 = Rational::parse_decimal("0.3").unwrap();
    let l1_sq = &l1 * &l1;
    let s = |x: &str| x.to_owned();
    // Gravity normal to the plane of motion: ZZR1 = ZZ1 + L1² M2, ZZ2, MX2, MY2.
    let robot = planar_2r("[0, 0, -9.81]");
    let base = BaseParameters::new(&robot);
    assert_eq!(
        formulas(&robot, &base),
        vec![
            (s("ZZ[q1]"), vec![(s("M[q2]"), l1_sq.clone())]),
            (s("ZZ[q2]"), vec![]),
            (s("MX[q2]"), vec![]),
            (s("MY[q2]"), vec![]),
        ]
    );
    // Gravity in the plane adds MXR1 = MX1 + L1 M2 and MY1.
    let robot = planar_2r("[0, -9.81, 0]");
    let base = BaseParameters::new(&robot);
    assert_eq!(
        formulas(&robot, &base),
        vec![
            (s("ZZ[q1]"), vec![(s("M[q2]"), l1_sq)]),
            (s("MX[q1]"), vec![(s("M[q2]"), l1)]),
            (s("MY[q1]"), vec![]),
            (s("ZZ[q2]"), vec![]),
            (s("MX[q2]"), vec![]),
            (s("MY[q2]"), vec![]),
        ]
    );
}

#[test]
fn the_thesis_arm_identifies_twelve_on_the_platform_and_ten_on_a_fixed_base() {
    assert_eq!(BaseParameters::new(&common::robot("xr4000_arm4")).len(), 12);
    assert_eq!(
        BaseParameters::new(&common::robot("xr4000_arm4_relative")).len(),
        12
    );
    assert_eq!(BaseParameters::new(&common::robot("arm4_fixed")).len(), 10);
}

/// A payload (mass, centre of mass and inertia about it, in the task link's frame) merged into
/// the task link's body, by the parallel-axis theorem: the tests' "second description".
fn merged(params: &Params, link: usize, payload: (f64, [f64; 3], [[f64; 3]; 3])) -> Params {
    let (m0, c0, i0) = params.body(link);
    let (mp, cp, ip) = payload;
    let m = m0 + mp;
    let c: [f64; 3] = core::array::from_fn(|a| (m0 * c0[a] + mp * cp[a]) / m);
    let shift = |mass: f64, d: [f64; 3], a: usize, b: usize| {
        let d2: f64 = d.iter().map(|x| x * x).sum();
        mass * (if a == b { d2 } else { 0.0 } - d[a] * d[b])
    };
    let (d0, dp): ([f64; 3], [f64; 3]) = (
        core::array::from_fn(|a| c0[a] - c[a]),
        core::array::from_fn(|a| cp[a] - c[a]),
    );
    let inertia = core::array::from_fn(|a| {
        core::array::from_fn(|b| i0[a][b] + shift(m0, d0, a, b) + ip[a][b] + shift(mp, dp, a, b))
    });
    params.with_body(link, m, c, inertia)
}

macro_rules! payload_is_a_merged_body {
    ($krate:ident) => {
        #[test]
        fn $krate() {
            use $krate as g;
            let robot = common::robot(stringify!($krate));
            let params = Params::new(&robot);
            let mass = 0.7;
            let com = [0.03, -0.02, 0.05];
            let inertia = [
                [2e-3, 1e-4, -2e-4],
                [1e-4, 3e-3, 5e-5],
                [-2e-4, 5e-5, 1.5e-3],
            ];
            let with = merged(&params, robot.task.link, (mass, com, inertia));
            // π: inertia about the link frame's origin, m·c, m.
            let c2: f64 = com.iter().map(|x| x * x).sum();
            let io = |a: usize, b: usize| {
                inertia[a][b] + mass * (if a == b { c2 } else { 0.0 } - com[a] * com[b])
            };
            let pi = [
                io(0, 0),
                io(0, 1),
                io(0, 2),
                io(1, 1),
                io(1, 2),
                io(2, 2),
                mass * com[0],
                mass * com[1],
                mass * com[2],
                mass,
            ];
            let mut rng = Rng::new(0x9a71 ^ g::N as u64);
            let array = |v: Vec<f64>| -> [f64; g::N] { v.try_into().unwrap() };
            for _ in 0..200 {
                let (q, qd, qdd) = state(&mut rng, g::N);
                let (q, qd, qdd) = (array(q), array(qd), array(qdd));
                let st = g::State::new(&q);
                let expected = &with.inverse_dynamics(&q, &qd, &qdd, 1.0)[g::P..];
                for y in [
                    g::payload_regressor(&q, &qd, &qdd),
                    st.payload_regressor(&qd, &qdd),
                ] {
                    let tau: Vec<f64> = g::arm_torque(&q, &qd, &qdd)
                        .iter()
                        .zip(&y)
                        .map(|(t, row)| t + row.iter().zip(&pi).map(|(a, b)| a * b).sum::<f64>())
                        .collect();
                    assert_close(&tau, expected, 1e-12, "arm_torque + Y_payload π vs merged");
                }
            }
        }
    };
}

mod payload_regressor {
    use super::*;
    payload_is_a_merged_body!(xr4000_arm4);
    payload_is_a_merged_body!(xr4000_arm4_relative);
    payload_is_a_merged_body!(puma560_xr4000);
    payload_is_a_merged_body!(planar2r_vertical);
    payload_is_a_merged_body!(arm4_fixed);
}

/// The controller's payload (`Config::payload`): its share of H and Ḣ (the weight's) from the
/// emitted body Jacobian equals the merged body's, and the step's arm torques carry it.
macro_rules! controller_payload_is_a_merged_body {
    ($krate:ident) => {
        #[test]
        fn $krate() {
            use mmgen_runtime::{Model, Payload};
            use $krate as g;
            let robot = common::robot(stringify!($krate));
            let params = Params::new(&robot);
            let (mass, com) = (0.9, [0.02, 0.04, -0.03]);
            let inertia = [[3e-3, -2e-4, 1e-4], [-2e-4, 2e-3, 3e-4], [1e-4, 3e-4, 4e-3]];
            let payload = Payload::new(mass, com, inertia);
            let with = merged(&params, robot.task.link, (mass, com, inertia));
            let n = g::N;
            let h_of = |p: &Params, q: &[f64]| {
                let mut out = vec![0.0; n * n];
                p.mass_matrix_into(q, &mut out);
                out
            };
            let mut rng = Rng::new(0x7a1 ^ n as u64);
            let array = |v: Vec<f64>| -> [f64; g::N] { v.try_into().unwrap() };
            for _ in 0..100 {
                let (q, qd, qdd) = state(&mut rng, n);
                let (q, qd, qdd) = (array(q), array(qd), array(qdd));
                let st = g::State::new(&q);
                // H: Jᵀ M J against the merged body's H less the robot's own.
                let extra: Vec<f64> = h_of(&with, &q)
                    .iter()
                    .zip(h_of(&params, &q))
                    .map(|(a, b)| a - b)
                    .collect();
                let ours = payload.mass_matrix(&st);
                assert_close(ours.as_flattened(), &extra, 1e-10, "payload H");
                // Ḣ: against a central difference of the merged body's share along q̇.
                let h = 1e-5;
                let at = |s: f64| -> Vec<f64> {
                    let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
                    h_of(&with, &qs)
                        .iter()
                        .zip(h_of(&params, &qs))
                        .map(|(a, b)| a - b)
                        .collect()
                };
                let fd: Vec<f64> = at(h)
                    .iter()
                    .zip(at(-h))
                    .map(|(a, b)| (a - b) / (2.0 * h))
                    .collect();
                let ours = payload.mass_matrix_dot(&st, &qd);
                assert_close(ours.as_flattened(), &fd, 1e-6, "payload Ḣ");
                // (3.8): the payload's torques are its regressor's.
                let expected = &with.inverse_dynamics(&q, &qd, &qdd, 1.0)[g::P..];
                let tau: Vec<f64> = st
                    .arm_torque(&qd, &qdd)
                    .iter()
                    .zip(payload.arm_torque(&st, &qd, &qdd))
                    .map(|(a, b)| a + b)
                    .collect();
                assert_close(&tau, expected, 1e-10, "arm torque with the payload");
            }
            // The step: the same torques as the model with the payload at its commanded
            // acceleration (a moving state and an accelerating reference, so that every term
            // is exercised).
            let q = array(rng.vector(n, -1.0, 1.0));
            let qd = array(rng.vector(n, -0.5, 0.5));
            let st = g::State::new(&q);
            let reference = mmgen_runtime::Reference {
                r: st.pose(),
                rd: [0.1; g::TASK],
                rdd: [0.5; g::TASK],
            };
            let mut config = g::CONFIG;
            config.limits = mmgen_runtime::Limits::OFF;
            config.payload = Some(payload);
            let mut controller = g::Combined::new(config, [0.0; g::P]);
            let command = controller.step(&q, &qd, &reference, None, 1e-3);
            let expected = &with.inverse_dynamics(&q, &qd, &command.acceleration, 1.0)[g::P..];
            assert!(command.acceleration.iter().any(|a| a.abs() > 1e-3));
            assert_close(&command.arm_torque, expected, 1e-10, "the step's torques");
            // The safe hold compensates the payload's weight too: after a valid step at q_h
            // at rest, a non-finite measurement holds g_m of the merged body at q_h.
            let mut controller = g::Combined::new(config, [0.0; g::P]);
            let rest = [0.0; g::N];
            let _ = controller.step(&q, &rest, &reference, None, 1e-3);
            let mut broken = q;
            broken[g::P] = f64::NAN;
            let hold = controller.step(&broken, &rest, &reference, None, 1e-3);
            assert!(hold.status.fault.is_some());
            let gravity = &with.inverse_dynamics(&q, &rest, &rest, 1.0)[g::P..];
            // Absolute where gravity vanishes (an arm in the floor plane).
            for (a, b) in hold.arm_torque.iter().zip(gravity) {
                assert!(
                    (a - b).abs() <= 1e-10 * (1.0 + b.abs()),
                    "the hold's gravity: {a} vs {b}"
                );
            }
        }
    };
}

mod controller_payload {
    use super::*;
    controller_payload_is_a_merged_body!(xr4000_arm4);
    controller_payload_is_a_merged_body!(puma560_xr4000);
    controller_payload_is_a_merged_body!(arm4_fixed);
    controller_payload_is_a_merged_body!(planar2r_vertical);
}
