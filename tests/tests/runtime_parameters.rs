//! Runtime parameters (`[model] parameters = "runtime"`): with the description's base
//! parameters every function equals the specialised model's; with the base parameters β(π) of
//! other standard parameters π, the arm rows equal the tests' own Newton–Euler with π's bodies,
//! and the platform's rows and block stay the description's; the controller applies the
//! parameters it is given. On `xr4000_arm4_runtime` (against `xr4000_arm4`, an arm in the
//! floor plane) and on `planar2r_vertical`'s runtime form (expanded here by
//! `mobile_manipulator!`; gravity acts on its arm).

mod common;

use common::{Rng, rnea::Params};
use mmgen::{BaseParameters, Robot};
use mmgen_runtime::Model;

mmgen_runtime::mobile_manipulator!(
    path = "descriptions/valid/planar2r_vertical_runtime.toml",
    mod = planar2r_vertical_runtime
);

/// `|a_i − b_i| ≤ rel · max_j |b_j|`: normwise, as rounding bounds a sum whose terms are
/// larger than the result (the platform's 180 kg beside the arm's grams).
fn assert_close(a: &[f64], b: &[f64], rel: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = b.iter().fold(f64::MIN_POSITIVE, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= rel * scale,
            "{what}[{i}]: {x} vs {y} (scale {scale})"
        );
    }
}

fn array<const K: usize>(v: Vec<f64>) -> [f64; K] {
    v.try_into().unwrap()
}

/// The robot with every arm body changed at random (mass ±50 %, centre of mass moved off
/// its axes, another inertia about it, positive definite): the tests' own chain, bodies as
/// mass, centre and inertia about the centre.
fn perturbed(params: &Params, robot: &Robot, rng: &mut Rng) -> Params {
    let mut out = params.clone();
    for link in robot.p()..robot.n() {
        let (mass, com, _) = params.body(link);
        let mass = mass * rng.uniform(0.5, 1.5);
        let com = com.map(|c| c + rng.uniform(-0.05, 0.05));
        // A Aᵀ + 1e-4 E: symmetric positive definite.
        let a: [[f64; 3]; 3] =
            core::array::from_fn(|_| core::array::from_fn(|_| rng.uniform(-0.05, 0.05)));
        let inertia = core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                (0..3).map(|k| a[i][k] * a[j][k]).sum::<f64>() + if i == j { 1e-4 } else { 0.0 }
            })
        });
        out = out.with_body(link, mass, com, inertia);
    }
    out
}

/// β(π): the regrouping formulas applied to the standard parameters of `params`' bodies.
fn beta(base: &BaseParameters, params: &Params) -> Vec<f64> {
    base.formulas
        .iter()
        .map(|terms| {
            terms
                .iter()
                .map(|(j, c)| {
                    let (link, parameter) = base.standard[*j];
                    c.to_f64() * params.standard_parameters(link)[parameter.index()]
                })
                .sum()
        })
        .collect()
}

fn mass_matrix(params: &Params, q: &[f64]) -> Vec<Vec<f64>> {
    let n = q.len();
    let mut flat = vec![0.0; n * n];
    params.mass_matrix_into(q, &mut flat);
    flat.chunks(n).map(<[f64]>::to_vec).collect()
}

fn random_state<const N: usize>(rng: &mut Rng) -> ([f64; N], [f64; N], [f64; N]) {
    (
        array(rng.vector(N, -3.0, 3.0)),
        array(rng.vector(N, -2.0, 2.0)),
        array(rng.vector(N, -5.0, 5.0)),
    )
}

macro_rules! runtime_parameters {
    ($name:ident, $runtime:path, $specialised:ident, $description:literal) => {
        mod $name {
            use super::*;
            use ::$specialised as spec;
            use $runtime as g;
            const N: usize = g::N;
            const P: usize = g::P;
            const M: usize = g::M;

            fn robot() -> Robot {
                let path = concat!(env!("CARGO_MANIFEST_DIR"), "/", $description);
                Robot::from_path(std::path::Path::new(path)).unwrap()
            }

            fn parameters(values: Vec<f64>) -> g::Parameters {
                g::Parameters {
                    base: array(values),
                }
            }

            #[test]
            fn the_description_s_parameters_give_the_specialised_model() {
                let mut rng = Rng::new(0x7a11);
                let p = g::Parameters::DESCRIPTION;
                assert_eq!(p, g::Parameters::default());
                assert_eq!(p.base, spec::BASE_PARAMETERS);
                for _ in 0..300 {
                    let (q, qd, qdd) = random_state::<N>(&mut rng);
                    let (st, sp) = (g::State::new(&q), spec::State::new(&q));
                    let platform: [f64; P] = core::array::from_fn(|i| qdd[i]);
                    let tau_arm: [f64; M] = core::array::from_fn(|i| qdd[P + i] * 10.0);
                    let pairs: [(&str, Vec<f64>, Vec<f64>); 13] = [
                        (
                            "h_pm",
                            g::h_pm(&q, &p).as_flattened().to_vec(),
                            spec::h_pm(&q).as_flattened().to_vec(),
                        ),
                        (
                            "h_m",
                            g::h_m(&q, &p).as_flattened().to_vec(),
                            spec::h_m(&q).as_flattened().to_vec(),
                        ),
                        (
                            "c_pmm",
                            g::c_pmm(&q, &qd, &p).as_flattened().to_vec(),
                            spec::c_pmm(&q, &qd).as_flattened().to_vec(),
                        ),
                        (
                            "c_pmm_qd",
                            g::c_pmm_qd(&q, &qd, &p).to_vec(),
                            spec::c_pmm_qd(&q, &qd).to_vec(),
                        ),
                        ("g_m", g::g_m(&q, &p).to_vec(), spec::g_m(&q).to_vec()),
                        (
                            "arm_torque",
                            g::arm_torque(&q, &qd, &qdd, &p).to_vec(),
                            spec::arm_torque(&q, &qd, &qdd).to_vec(),
                        ),
                        (
                            "mass_matrix",
                            g::mass_matrix(&q, &p).as_flattened().to_vec(),
                            spec::mass_matrix(&q).as_flattened().to_vec(),
                        ),
                        (
                            "mass_matrix_dot",
                            g::mass_matrix_dot(&q, &qd, &p).as_flattened().to_vec(),
                            spec::mass_matrix_dot(&q, &qd).as_flattened().to_vec(),
                        ),
                        (
                            "coriolis_qd",
                            g::coriolis_qd(&q, &qd, &p).to_vec(),
                            spec::coriolis_qd(&q, &qd).to_vec(),
                        ),
                        (
                            "gravity",
                            g::gravity(&q, &p).to_vec(),
                            spec::gravity(&q).to_vec(),
                        ),
                        (
                            "inverse_dynamics",
                            g::inverse_dynamics(&q, &qd, &qdd, &p).to_vec(),
                            spec::inverse_dynamics(&q, &qd, &qdd).to_vec(),
                        ),
                        (
                            "forward_dynamics",
                            g::forward_dynamics(&q, &qd, &qdd, &p).to_vec(),
                            spec::forward_dynamics(&q, &qd, &qdd).to_vec(),
                        ),
                        (
                            "State::arm_torque",
                            st.arm_torque(&qd, &qdd).to_vec(),
                            sp.arm_torque(&qd, &qdd).to_vec(),
                        ),
                    ];
                    for (what, a, b) in pairs {
                        assert_close(&a, &b, 1e-12, what);
                    }
                    assert_close(
                        st.mass_matrix_dot(&qd).as_flattened(),
                        sp.mass_matrix_dot(&qd).as_flattened(),
                        1e-12,
                        "State::mass_matrix_dot",
                    );
                    assert_close(
                        &st.arm_acceleration(&qd, &platform, &tau_arm),
                        &sp.arm_acceleration(&qd, &platform, &tau_arm),
                        1e-12,
                        "State::arm_acceleration",
                    );
                }
            }

            #[test]
            fn other_parameters_give_the_arm_rows_of_those_bodies_and_the_description_s_platform() {
                let robot = robot();
                let base = BaseParameters::new(&robot);
                let nominal = Params::new(&robot);
                let mut rng = Rng::new(0xbe7a);
                for _ in 0..5 {
                    let other = perturbed(&nominal, &robot, &mut rng);
                    let b = parameters(beta(&base, &other));
                    assert!(
                        b.base
                            .iter()
                            .zip(&g::BASE_PARAMETERS)
                            .any(|(x, y)| (x - y).abs() > 1e-3),
                        "the bodies changed β"
                    );
                    for _ in 0..60 {
                        let (q, qd, qdd) = random_state::<N>(&mut rng);
                        let st = g::State::with_parameters(&q, &b);
                        assert_eq!(st.parameters(), &b);
                        let zero = [0.0; N];
                        let h_other = mass_matrix(&other, &q);
                        let h_nominal = mass_matrix(&nominal, &q);
                        // The arm rows: the other bodies' torques, H rows, C q̇ and g.
                        let tau = &other.inverse_dynamics(&q, &qd, &qdd, 1.0)[P..];
                        assert_close(
                            &g::arm_torque(&q, &qd, &qdd, &b),
                            tau,
                            1e-11,
                            "arm_torque(β)",
                        );
                        assert_close(
                            &st.arm_torque(&qd, &qdd),
                            tau,
                            1e-11,
                            "State::arm_torque(β)",
                        );
                        let c = &other.inverse_dynamics(&q, &qd, &zero, 0.0)[P..];
                        assert_close(&g::c_pmm_qd(&q, &qd, &b), c, 1e-11, "c_pmm_qd(β)");
                        let c_matrix = g::c_pmm(&q, &qd, &b);
                        let c_times_qd: Vec<f64> = c_matrix
                            .iter()
                            .map(|row| row.iter().zip(&qd).map(|(x, y)| x * y).sum())
                            .collect();
                        assert_close(&c_times_qd, c, 1e-11, "c_pmm(β) q̇");
                        let grav = &other.inverse_dynamics(&q, &zero, &zero, 1.0)[P..];
                        for (x, y) in g::g_m(&q, &b).iter().zip(grav) {
                            assert!((x - y).abs() <= 1e-11 * (1.0 + y.abs()), "g_m(β)");
                        }
                        let h_m: Vec<f64> =
                            h_other[P..].iter().flat_map(|r| r[P..].to_vec()).collect();
                        assert_close(g::h_m(&q, &b).as_flattened(), &h_m, 1e-11, "h_m(β)");
                        let h_pm: Vec<f64> =
                            h_other[P..].iter().flat_map(|r| r[..P].to_vec()).collect();
                        assert_close(g::h_pm(&q, &b).as_flattened(), &h_pm, 1e-11, "h_pm(β)");
                        // The full model: arm rows and columns of the other bodies, H_pp of the
                        // description's; the platform rows of C q̇ and g the description's.
                        let h = g::mass_matrix(&q, &b);
                        for i in 0..N {
                            for j in 0..N {
                                let expected = if i < P && j < P {
                                    h_nominal[i][j]
                                } else {
                                    h_other[i][j]
                                };
                                assert!(
                                    (h[i][j] - expected).abs() <= 1e-11 * (1.0 + expected.abs()),
                                    "mass_matrix(β)[{i}][{j}]: {} vs {expected}",
                                    h[i][j]
                                );
                            }
                        }
                        let rows = |platform: &[f64], arm: &[f64]| -> Vec<f64> {
                            platform[..P].iter().chain(&arm[P..]).copied().collect()
                        };
                        let c_full = rows(
                            &nominal.inverse_dynamics(&q, &qd, &zero, 0.0),
                            &other.inverse_dynamics(&q, &qd, &zero, 0.0),
                        );
                        assert_close(
                            &g::coriolis_qd(&q, &qd, &b),
                            &c_full,
                            1e-11,
                            "coriolis_qd(β)",
                        );
                        let g_full = rows(
                            &nominal.inverse_dynamics(&q, &zero, &zero, 1.0),
                            &other.inverse_dynamics(&q, &zero, &zero, 1.0),
                        );
                        for (x, y) in g::gravity(&q, &b).iter().zip(&g_full) {
                            assert!((x - y).abs() <= 1e-11 * (1.0 + y.abs()), "gravity(β)");
                        }
                        // τ = H q̈ + C q̇ + g of those, and the forward dynamics inverts it.
                        let tau_full: Vec<f64> = (0..N)
                            .map(|i| {
                                (0..N).map(|j| h[i][j] * qdd[j]).sum::<f64>()
                                    + g::coriolis_qd(&q, &qd, &b)[i]
                                    + g::gravity(&q, &b)[i]
                            })
                            .collect();
                        let id = g::inverse_dynamics(&q, &qd, &qdd, &b);
                        assert_close(&id, &tau_full, 1e-11, "inverse_dynamics(β)");
                        // Its rows independently: the arm's those of the other bodies; the
                        // platform's the description's with the arm at rest, plus H_pm q̈_m
                        // of the other bodies.
                        let at_rest: Vec<f64> =
                            (0..N).map(|i| if i < P { qdd[i] } else { 0.0 }).collect();
                        let platform = nominal.inverse_dynamics(&q, &qd, &at_rest, 1.0);
                        let expected: Vec<f64> = (0..N)
                            .map(|i| {
                                if i < P {
                                    platform[i]
                                        + (P..N).map(|j| h_other[i][j] * qdd[j]).sum::<f64>()
                                } else {
                                    tau[i - P]
                                }
                            })
                            .collect();
                        assert_close(&id, &expected, 1e-11, "inverse_dynamics(β) by rows");
                        // Every State method with β: the free function's.
                        let platform_qdd: [f64; P] = core::array::from_fn(|i| qdd[i]);
                        let tau_arm: [f64; M] = core::array::from_fn(|i| tau[i]);
                        let methods: [(&str, Vec<f64>, Vec<f64>); 8] = [
                            (
                                "h_pm",
                                st.h_pm().as_flattened().to_vec(),
                                g::h_pm(&q, &b).as_flattened().to_vec(),
                            ),
                            (
                                "h_m",
                                st.h_m().as_flattened().to_vec(),
                                g::h_m(&q, &b).as_flattened().to_vec(),
                            ),
                            (
                                "c_pmm",
                                st.c_pmm(&qd).as_flattened().to_vec(),
                                g::c_pmm(&q, &qd, &b).as_flattened().to_vec(),
                            ),
                            ("g_m", st.g_m().to_vec(), g::g_m(&q, &b).to_vec()),
                            (
                                "mass_matrix",
                                st.mass_matrix().as_flattened().to_vec(),
                                h.as_flattened().to_vec(),
                            ),
                            (
                                "mass_matrix_dot",
                                st.mass_matrix_dot(&qd).as_flattened().to_vec(),
                                g::mass_matrix_dot(&q, &qd, &b).as_flattened().to_vec(),
                            ),
                            (
                                "forward_dynamics",
                                st.forward_dynamics(&qd, &id).to_vec(),
                                g::forward_dynamics(&q, &qd, &id, &b).to_vec(),
                            ),
                            (
                                "arm_acceleration",
                                st.arm_acceleration(&qd, &platform_qdd, &tau_arm).to_vec(),
                                g::arm_acceleration(&q, &qd, &platform_qdd, &tau_arm, &b).to_vec(),
                            ),
                        ];
                        for (what, a, bb) in methods {
                            assert_close(&a, &bb, 1e-12, what);
                        }
                        // arm_acceleration(β) inverts arm_torque(β) for the other bodies.
                        let arm_qdd: Vec<f64> = qdd[P..].to_vec();
                        assert_close(
                            &g::arm_acceleration(&q, &qd, &platform_qdd, &tau_arm, &b),
                            &arm_qdd,
                            1e-8,
                            "arm_acceleration(β)",
                        );
                        assert_close(
                            &st.inverse_dynamics(&qd, &qdd),
                            &tau_full,
                            1e-11,
                            "State::inverse_dynamics(β)",
                        );
                        assert_close(
                            &g::forward_dynamics(&q, &qd, &id, &b),
                            &qdd,
                            1e-8,
                            "forward_dynamics(β)",
                        );
                        // Ḣ along q̇: a central difference of H(β).
                        let step = 1e-6;
                        let at = |s: f64| -> Vec<f64> {
                            let qs: [f64; N] = core::array::from_fn(|i| q[i] + s * qd[i]);
                            g::mass_matrix(&qs, &b).as_flattened().to_vec()
                        };
                        let fd: Vec<f64> = at(step)
                            .iter()
                            .zip(at(-step))
                            .map(|(x, y)| (x - y) / (2.0 * step))
                            .collect();
                        assert_close(
                            g::mass_matrix_dot(&q, &qd, &b).as_flattened(),
                            &fd,
                            1e-6,
                            "mass_matrix_dot(β)",
                        );
                    }
                }
            }

            #[test]
            fn the_controller_applies_its_parameters() {
                let robot = robot();
                let base = BaseParameters::new(&robot);
                let nominal = Params::new(&robot);
                let mut rng = Rng::new(0xc0de);
                let other = perturbed(&nominal, &robot, &mut rng);
                let b = parameters(beta(&base, &other));
                for _ in 0..20 {
                    let q: [f64; N] = array(rng.vector(N, -1.0, 1.0));
                    let qd: [f64; N] = array(rng.vector(N, -0.5, 0.5));
                    let reference = mmgen_runtime::Reference {
                        r: g::State::new(&q).pose(),
                        rd: [0.1; g::TASK],
                        rdd: [0.5; g::TASK],
                    };
                    let mut config = g::CONFIG;
                    config.limits = mmgen_runtime::Limits::OFF;
                    // The description's parameters, given or not: the specialised controller's commands.
                    let mut specialised = spec::Combined::new(spec::CONFIG, [0.0; P]);
                    specialised.config.limits = mmgen_runtime::Limits::OFF;
                    let expected = specialised.step(&q, &qd, &reference, None, 1e-3);
                    for parameters in [None, Some(g::Parameters::DESCRIPTION)] {
                        let mut controller = g::Combined::new(config, [0.0; P]);
                        controller.parameters = parameters;
                        let command = controller.step(&q, &qd, &reference, None, 1e-3);
                        assert_close(&command.arm_torque, &expected.arm_torque, 1e-12, "torques");
                        assert_close(&command.acceleration, &expected.acceleration, 1e-12, "q̈_c");
                    }
                    // Other parameters: the other bodies' torques at the commanded acceleration (3.8).
                    let mut controller = g::Combined::new(config, [0.0; P]);
                    controller.parameters = Some(b);
                    let command = controller.step(&q, &qd, &reference, None, 1e-3);
                    let tau = &other.inverse_dynamics(&q, &qd, &command.acceleration, 1.0)[P..];
                    assert_close(&command.arm_torque, tau, 1e-10, "the step's torques with β");
                    assert!(
                        command
                            .arm_torque
                            .iter()
                            .zip(&expected.arm_torque)
                            .any(|(x, y)| (x - y).abs() > 1e-3 * (1.0 + y.abs())),
                        "β changed the torques"
                    );
                }
            }
        }
    };
}

runtime_parameters!(
    xr4000_arm4,
    xr4000_arm4_runtime,
    xr4000_arm4,
    "../robots/xr4000_arm4_runtime.toml"
);
runtime_parameters!(
    planar2r_vertical,
    crate::planar2r_vertical_runtime,
    planar2r_vertical,
    "descriptions/valid/planar2r_vertical_runtime.toml"
);
