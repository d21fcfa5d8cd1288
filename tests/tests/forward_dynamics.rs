//! The emitted `forward_dynamics` (2.6) and `arm_acceleration` (2.24) of every generated crate,
//! free functions and `State` methods: (a) they undo the emitted inverse dynamics, (b) they
//! agree with the forward dynamics of the independent Newton–Euler models (`common::rnea` for
//! the DH robots, `common::urdf_model` for the URDF ones), H built column by column from their
//! recursion and solved by nalgebra's LU, and (c) `arm_acceleration` agrees with the arm rows
//! of that independent model under an imposed platform acceleration.
//!
//! Expected values come from the random accelerations themselves (a) or from the independent
//! models (b, c), never from the code under test. One macro line per crate
//! ([`forward_dynamics_tests!`]); a test checks that the list is every crate in `generated/`.
//!
//! # Error measure
//!
//! Every comparison is the relative Euclidean norm `‖got − expected‖₂ / ‖expected‖₂` of the
//! whole acceleration vector (joints in rad/s² and m/s² alike), at most [`REL`] = 10⁻¹⁰. A
//! solve amplifies the rounding of its right-hand side by up to the condition number of the
//! inertia matrix (a heavy platform against light wrist links); the worst errors seen are
//! below 10⁻¹² (puma560_xr4000 against Newton–Euler, 9.7·10⁻¹³; the round trips ≤ 10⁻¹³),
//! printed per robot with `--nocapture`.

// Matrix code reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

mod common;

use std::f64::consts::PI;

use common::urdf_model::UrdfModel;
use common::{Rng, rnea, urdf_robots};

/// The tolerance of every comparison (see the module documentation).
const REL: f64 = 1e-10;

/// States of the round trips (a), per receiver.
const ROUND_TRIPS: usize = 1000;

/// States of the comparisons with the independent models (b, c), per receiver.
const STATES: usize = 300;

type Matrix = Vec<Vec<f64>>;
/// `(q, q̇, q̈) ↦ τ`.
type InverseDynamics = fn(&[f64], &[f64], &[f64]) -> Vec<f64>;
/// `(q, q̇, τ) ↦ q̈`.
type ForwardDynamics = fn(&[f64], &[f64], &[f64]) -> Vec<f64>;
/// `(q, q̇, q̈_p, τ_m) ↦ q̈_m`.
type ArmAcceleration = fn(&[f64], &[f64], &[f64], &[f64]) -> Vec<f64>;

/// One generated crate's functions as closures over slices: the inverse dynamics it emits, and
/// the two functions under test through both receivers (the free function, the `State` method).
struct Emitted {
    name: &'static str,
    n: usize,
    p: usize,
    mass_matrix: fn(&[f64]) -> Matrix,
    coriolis_qd: fn(&[f64], &[f64]) -> Vec<f64>,
    gravity: fn(&[f64]) -> Vec<f64>,
    arm_torque: InverseDynamics,
    forward_dynamics: [(&'static str, ForwardDynamics); 2],
    arm_acceleration: [(&'static str, ArmAcceleration); 2],
}

fn rows<const C: usize>(m: &[[f64; C]]) -> Matrix {
    m.iter().map(|r| r.to_vec()).collect()
}

/// The [`Emitted`] functions of the generated crate `$krate`.
macro_rules! emitted {
    ($krate:ident $(, $p:expr)?) => {{
        use ::$krate as g;
        fn a<const K: usize>(v: &[f64]) -> [f64; K] {
            v.try_into().expect("as many entries as the crate's array")
        }
        Emitted {
            name: stringify!($krate),
            n: g::N,
            p: g::P,
            mass_matrix: |q| rows(&g::mass_matrix(&a(q) $(, $p)?)),
            coriolis_qd: |q, qd| g::coriolis_qd(&a(q), &a(qd) $(, $p)?).to_vec(),
            gravity: |q| g::gravity(&a(q) $(, $p)?).to_vec(),
            arm_torque: |q, qd, qdd| g::arm_torque(&a(q), &a(qd), &a(qdd) $(, $p)?).to_vec(),
            forward_dynamics: [
                ("free", |q, qd, tau| {
                    g::forward_dynamics(&a(q), &a(qd), &a(tau) $(, $p)?).to_vec()
                }),
                ("State", |q, qd, tau| {
                    g::State::new(&a(q))
                        .forward_dynamics(&a(qd), &a(tau))
                        .to_vec()
                }),
            ],
            arm_acceleration: [
                ("free", |q, qd, qdd_p, tau_m| {
                    g::arm_acceleration(&a(q), &a(qd), &a(qdd_p), &a(tau_m) $(, $p)?).to_vec()
                }),
                ("State", |q, qd, qdd_p, tau_m| {
                    g::State::new(&a(q))
                        .arm_acceleration(&a(qd), &a(qdd_p), &a(tau_m))
                        .to_vec()
                }),
            ],
        }
    }};
}

/// An independent inverse dynamics: the generalised forces `τ(q, q̇, q̈)` with gravity, and H
/// from the same recursion, column j its forces for a unit `q̈_j` at rest without gravity.
trait Independent {
    fn mass_matrix(&self, q: &[f64]) -> Matrix;
    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64>;
}

impl Independent for rnea::Params {
    fn mass_matrix(&self, q: &[f64]) -> Matrix {
        let n = q.len();
        let mut flat = vec![0.0; n * n];
        self.mass_matrix_into(q, &mut flat);
        flat.chunks(n).map(<[f64]>::to_vec).collect()
    }

    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        rnea::Params::inverse_dynamics(self, q, qd, qdd, 1.0)
    }
}

impl Independent for UrdfModel {
    fn mass_matrix(&self, q: &[f64]) -> Matrix {
        UrdfModel::mass_matrix(self, q)
    }

    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        UrdfModel::inverse_dynamics(self, q, qd, qdd)
    }
}

/// The DH Newton–Euler of the description `robots/<name>.toml`.
fn dh(name: &str) -> rnea::Params {
    rnea::Params::new(&common::robot(name))
}

/// The most joints of a generated crate that [`lu_solve`] takes.
const MAX: usize = 16;

/// `x` with `a x = b` (`k × k`, k ≤ [`MAX`]), by nalgebra's LU with partial pivoting (not the
/// code under test's Cholesky). nalgebra is built without `alloc` here, so the system is solved
/// as the fixed-size `[a 0; 0 I]`: the identity rows are zero in a's columns, so partial
/// pivoting never picks them there, and the arithmetic on a's block is that of a's own LU.
fn lu_solve(a: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let k = b.len();
    assert!(k <= MAX, "{k} joints");
    let padded = nalgebra::SMatrix::<f64, MAX, MAX>::from_fn(|r, c| match (r < k, c < k) {
        (true, true) => a[r][c],
        _ if r == c => 1.0,
        _ => 0.0,
    });
    let rhs = nalgebra::SVector::<f64, MAX>::from_fn(|r, _| if r < k { b[r] } else { 0.0 });
    let x = padded
        .lu()
        .solve(&rhs)
        .expect("the independent inertia matrix is invertible");
    x.as_slice()[..k].to_vec()
}

fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// A random state: coordinates in [−π, π] (platform x and y in metres), velocities in
/// [−2, 2], accelerations in [−4, 4].
fn state(rng: &mut Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        rng.vector(n, -PI, PI),
        rng.vector(n, -2.0, 2.0),
        rng.vector(n, -4.0, 4.0),
    )
}

/// The worst relative error per quantity, asserted against [`REL`] as it is recorded.
#[derive(Default)]
struct Worst(Vec<(String, f64)>);

impl Worst {
    /// Asserts `‖got − expected‖₂ ≤ REL · ‖expected‖₂`.
    fn check(&mut self, what: String, got: &[f64], expected: &[f64], at: &dyn Fn() -> String) {
        assert_eq!(got.len(), expected.len(), "{what}: lengths");
        let error = norm(&sub(got, expected)) / norm(expected);
        assert!(
            error <= REL,
            "{what}: ‖Δ‖/‖expected‖ = {error:e} (allowed {REL:e}): got {got:?}, expected \
             {expected:?} at {}",
            at()
        );
        match self.0.iter_mut().find(|(w, _)| *w == what) {
            Some((_, worst)) => *worst = worst.max(error),
            None => self.0.push((what, error)),
        }
    }

    fn report(&self, robot: &str) {
        let mut text = format!("{robot}: worst ‖Δ‖₂ / ‖expected‖₂\n");
        for (what, error) in &self.0 {
            text += &format!("  {what:<40} {error:.2e}\n");
        }
        println!("{text}");
    }
}

fn at(q: &[f64], qd: &[f64]) -> String {
    format!("q = {q:?}, q̇ = {qd:?}")
}

/// (a) τ = H q̈ + C q̇ + g from the emitted functions: `forward_dynamics` returns q̈; and
/// τ_m = `arm_torque`(q, q̇, [q̈_p; q̈_m]): `arm_acceleration` with q̈_p returns q̈_m.
fn check_round_trips(e: &Emitted, seed: u64) {
    let (n, p) = (e.n, e.p);
    let mut rng = Rng::new(seed);
    let mut worst = Worst::default();
    for _ in 0..ROUND_TRIPS {
        let (q, qd, qdd) = state(&mut rng, n);
        let w = || at(&q, &qd);
        let (h, c, g) = (
            (e.mass_matrix)(&q),
            (e.coriolis_qd)(&q, &qd),
            (e.gravity)(&q),
        );
        let tau: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|k| h[i][k] * qdd[k]).sum::<f64>() + c[i] + g[i])
            .collect();
        let tau_m = (e.arm_torque)(&q, &qd, &qdd);
        for ((receiver, forward), (_, arm)) in e.forward_dynamics.iter().zip(&e.arm_acceleration) {
            worst.check(
                format!("forward_dynamics ({receiver})"),
                &forward(&q, &qd, &tau),
                &qdd,
                &w,
            );
            worst.check(
                format!("arm_acceleration ({receiver})"),
                &arm(&q, &qd, &qdd[..p], &tau_m),
                &qdd[p..],
                &w,
            );
        }
    }
    worst.report(&format!("{} round trips", e.name));
}

/// (b) and (c): at random q, q̇ and forces τ = τ_indep(q, q̇, q̈₀) of a random q̈₀ (forces of a
/// physical size), the independent forward dynamics `H q̈ = τ − τ_indep(q, q̇, 0)` against
/// `forward_dynamics`; and with an independent random platform acceleration q̈_p imposed, the
/// independent arm rows `H_m q̈_m = τ_m − τ_indep(q, q̇, [q̈_p; 0])_m` (H_m the arm block of
/// the independent H) against `arm_acceleration`.
fn check_against_independent(e: &Emitted, model: &dyn Independent, seed: u64) {
    let (n, p) = (e.n, e.p);
    let mut rng = Rng::new(seed);
    let mut worst = Worst::default();
    for _ in 0..STATES {
        let (q, qd, qdd0) = state(&mut rng, n);
        let qdd_p = rng.vector(p, -4.0, 4.0);
        let w = || at(&q, &qd);
        let h = model.mass_matrix(&q);
        let tau = model.inverse_dynamics(&q, &qd, &qdd0);
        let bias = model.inverse_dynamics(&q, &qd, &vec![0.0; n]);
        let expected = lu_solve(&h, &sub(&tau, &bias));
        let mut platform_only = qdd_p.clone();
        platform_only.resize(n, 0.0);
        let arm_bias = model.inverse_dynamics(&q, &qd, &platform_only);
        let h_m: Matrix = h[p..].iter().map(|row| row[p..].to_vec()).collect();
        let expected_arm = lu_solve(&h_m, &sub(&tau[p..], &arm_bias[p..]));
        for ((receiver, forward), (_, arm)) in e.forward_dynamics.iter().zip(&e.arm_acceleration) {
            worst.check(
                format!("forward_dynamics ({receiver})"),
                &forward(&q, &qd, &tau),
                &expected,
                &w,
            );
            worst.check(
                format!("arm_acceleration ({receiver})"),
                &arm(&q, &qd, &qdd_p, &tau[p..]),
                &expected_arm,
                &w,
            );
        }
    }
    worst.report(&format!("{} against Newton–Euler", e.name));
}

/// One module per crate, `$krate: $model;` with `$model` the crate's independent model (and,
/// for a crate with runtime parameters, `$krate: $model, with $parameters;`: its free functions
/// take them), and [`COVERED`], the crates listed.
macro_rules! forward_dynamics_tests {
    ($($krate:ident: $model:expr $(, with $p:expr)?;)*) => {
        /// The crates these tests cover.
        const COVERED: &[&str] = &[$(stringify!($krate)),*];

        $(
            mod $krate {
                use super::*;

                #[test]
                fn round_trips() {
                    check_round_trips(&emitted!($krate $(, $p)?), 1);
                }

                #[test]
                fn against_the_independent_newton_euler() {
                    check_against_independent(&emitted!($krate $(, $p)?), &$model, 2);
                }
            }
        )*
    };
}

forward_dynamics_tests! {
    arm4_fixed: dh("arm4_fixed");
    panda_mobile: urdf_robots::panda_mobile_model();
    planar2r_vertical: dh("planar2r_vertical");
    puma560_xr4000: dh("puma560_xr4000");
    scara_lift: dh("scara_lift");
    ur5_differential: urdf_robots::ur5_differential_model(
        &urdf_robots::exact_quarter_turns(urdf_robots::UR5)
    );
    ur5_ridgeback: urdf_robots::ur5_ridgeback_model(
        &urdf_robots::exact_quarter_turns(urdf_robots::UR5)
    );
    ur5_ridgeback_perturbed: urdf_robots::ur5_ridgeback_model(
        &urdf_robots::exact_quarter_turns(urdf_robots::UR5_PERTURBED)
    );
    xr4000_arm4: dh("xr4000_arm4");
    xr4000_arm4_perturbed: dh("xr4000_arm4_perturbed");
    xr4000_arm4_relative: dh("xr4000_arm4_relative");
    xr4000_arm4_runtime: dh("xr4000_arm4_runtime"), with &::xr4000_arm4_runtime::Parameters::DESCRIPTION;
}

#[test]
fn every_generated_crate_is_covered() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated");
    let mut crates: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    crates.sort();
    assert_eq!(crates, COVERED);
}
