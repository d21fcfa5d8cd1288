//! The emitted crates of robots whose chain comes from a URDF, checked against the independent
//! numeric model of `common::urdf_model` (its own XML reading, frames and world-frame
//! Newton–Euler; no mmgen code), against central finite differences of that model, and against
//! published kinematics.
//!
//! Expected values come from the numeric model, from finite differences of it, from the URDF
//! text or from published numbers, never from mmgen. The checks are generic: a robot is a
//! [`UrdfRobot`] (its emitted functions as closures, built by [`emitted!`], and its numeric
//! model), and [`urdf_robot_tests!`] stamps out one test per check. Adding a second robot (e.g.
//! `panda_mobile`, the Panda `panda_link0` → `panda_link8` on a platform) takes a setup
//! function and one macro line.
//!
//! # Tolerances
//!
//! Every comparison is `max_i |got_i − expected_i| ≤ rel · max_i max(|got_i|, |expected_i|)`:
//! relative to the largest magnitude of the compared quantity, since both sides round relative
//! to their largest intermediate values (a 170 kg platform sets the rounding of a full-model
//! row). Against the numeric model, `rel = 1e-10` ([`REL`]); rounding alone leaves ≲ 10⁻¹⁴.
//!
//! The UR5's URDF writes π/2 as `1.57079632679`, 4.9·10⁻¹² short of π/2. mmgen reads it as an
//! exact quarter turn (and `mmgen check` reports the rounding); the numeric model parses the
//! 12-digit value. Three such angles lie on the `world` → `tool0` path (the origins of
//! shoulder_lift_joint, wrist_1_joint and the tool0 joint). That moves the kinematics by
//! ~10⁻¹¹ relative, but a gravity or Coriolis row is a sum of terms of ~50 N·m that can
//! cancel to ~1 N·m, and there the 12-digit angles alone reach 1.3·10⁻¹⁰ of the row's largest
//! entry: 1e-10 fails on `gravity`. So the numeric model of the checks reads the URDF with the
//! literal `1.57079632679` replaced by `1.5707963267948966` (the f64 nearest π/2, what mmgen's
//! exact quarter turn becomes): [`exact_quarter_turns`]. The test
//! [`quarter_turn_rounding_is_all_that_separates_the_models`] shows that this substitution is
//! the whole difference: against the URDF as written the worst error is ~10⁻¹⁰, with exact
//! quarter turns ~10⁻¹⁵. Checks against finite differences carry their own, larger tolerance,
//! derived where they are made.

// Matrix code reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

mod common;

use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI};

use common::urdf_model::UrdfModel;
use common::urdf_robots::{
    PANDA, UR5, exact_quarter_turns, panda_mobile_model, ur5_ridgeback_model,
    ur5_ridgeback_platform,
};
use common::{
    Rng, d1, d2, mat3_mul as mul, mat3_transpose as transpose, rotation_log, shifted, unit,
};

/// States per check.
const STATES: usize = 200;

// ---------------------------------------------------------------------------------------------
// The emitted functions, as closures over slices.

type Matrix = Vec<Vec<f64>>;
/// `(q, q̇, q̈) ↦ τ`.
type InverseDynamics = fn(&[f64], &[f64], &[f64]) -> Vec<f64>;

/// One emitted crate's functions, through one receiver (the free functions, or the methods of
/// a `State`). Matrices are rows of columns, as the crate returns them.
struct Emitted {
    receiver: &'static str,
    n: usize,
    p: usize,
    m: usize,
    task: usize,
    mass_matrix: fn(&[f64]) -> Matrix,
    mass_matrix_dot: fn(&[f64], &[f64]) -> Matrix,
    coriolis_qd: fn(&[f64], &[f64]) -> Vec<f64>,
    gravity: fn(&[f64]) -> Vec<f64>,
    h_pm: fn(&[f64]) -> Matrix,
    h_m: fn(&[f64]) -> Matrix,
    c_pmm: fn(&[f64], &[f64]) -> Matrix,
    c_pmm_qd: fn(&[f64], &[f64]) -> Vec<f64>,
    g_m: fn(&[f64]) -> Vec<f64>,
    arm_torque: InverseDynamics,
    inverse_dynamics: InverseDynamics,
    forward_kinematics: fn(&[f64]) -> Vec<f64>,
    jacobian: fn(&[f64]) -> Matrix,
    jacobian_dot_qd: fn(&[f64], &[f64]) -> Vec<f64>,
    jacobian_dot: fn(&[f64], &[f64]) -> Matrix,
    tool_rotation: fn(&[f64]) -> Matrix,
}

fn rows<const C: usize>(m: &[[f64; C]]) -> Matrix {
    m.iter().map(|r| r.to_vec()).collect()
}

/// `[free, State]`: the [`Emitted`] functions of the generated crate `$krate`.
macro_rules! emitted {
    ($krate:ident) => {{
        use $krate as g;
        fn a(v: &[f64]) -> [f64; g::N] {
            v.try_into().expect("N entries")
        }
        fn st(q: &[f64]) -> g::State {
            g::State::new(&a(q))
        }
        [
            Emitted {
                receiver: "free",
                n: g::N,
                p: g::P,
                m: g::M,
                task: g::TASK,
                mass_matrix: |q| rows(&g::mass_matrix(&a(q))),
                mass_matrix_dot: |q, qd| rows(&g::mass_matrix_dot(&a(q), &a(qd))),
                coriolis_qd: |q, qd| g::coriolis_qd(&a(q), &a(qd)).to_vec(),
                gravity: |q| g::gravity(&a(q)).to_vec(),
                h_pm: |q| rows(&g::h_pm(&a(q))),
                h_m: |q| rows(&g::h_m(&a(q))),
                c_pmm: |q, qd| rows(&g::c_pmm(&a(q), &a(qd))),
                c_pmm_qd: |q, qd| g::c_pmm_qd(&a(q), &a(qd)).to_vec(),
                g_m: |q| g::g_m(&a(q)).to_vec(),
                arm_torque: |q, qd, qdd| g::arm_torque(&a(q), &a(qd), &a(qdd)).to_vec(),
                inverse_dynamics: |q, qd, qdd| g::inverse_dynamics(&a(q), &a(qd), &a(qdd)).to_vec(),
                forward_kinematics: |q| g::forward_kinematics(&a(q)).to_vec(),
                jacobian: |q| rows(&g::jacobian(&a(q))),
                jacobian_dot_qd: |q, qd| g::jacobian_dot_qd(&a(q), &a(qd)).to_vec(),
                jacobian_dot: |q, qd| rows(&g::jacobian_dot(&a(q), &a(qd))),
                tool_rotation: |q| rows(&g::tool_rotation(&a(q))),
            },
            Emitted {
                receiver: "State",
                n: g::N,
                p: g::P,
                m: g::M,
                task: g::TASK,
                mass_matrix: |q| rows(&st(q).mass_matrix()),
                mass_matrix_dot: |q, qd| rows(&st(q).mass_matrix_dot(&a(qd))),
                coriolis_qd: |q, qd| st(q).coriolis_qd(&a(qd)).to_vec(),
                gravity: |q| st(q).gravity().to_vec(),
                h_pm: |q| rows(&st(q).h_pm()),
                h_m: |q| rows(&st(q).h_m()),
                c_pmm: |q, qd| rows(&st(q).c_pmm(&a(qd))),
                c_pmm_qd: |q, qd| st(q).c_pmm_qd(&a(qd)).to_vec(),
                g_m: |q| st(q).g_m().to_vec(),
                arm_torque: |q, qd, qdd| st(q).arm_torque(&a(qd), &a(qdd)).to_vec(),
                inverse_dynamics: |q, qd, qdd| st(q).inverse_dynamics(&a(qd), &a(qdd)).to_vec(),
                forward_kinematics: |q| st(q).forward_kinematics().to_vec(),
                jacobian: |q| rows(&st(q).jacobian()),
                jacobian_dot_qd: |q, qd| st(q).jacobian_dot_qd(&a(qd)).to_vec(),
                jacobian_dot: |q, qd| rows(&st(q).jacobian_dot(&a(qd))),
                tool_rotation: |q| rows(&st(q).tool_rotation()),
            },
        ]
    }};
}

/// A robot of `robots/` whose chain comes from a URDF: its emitted crate, its numeric model
/// (built from the URDF text exactly as written), and what the URDF and published sources say.
struct UrdfRobot {
    emitted: [Emitted; 2],
    model: UrdfModel,
    /// The URDF text, for the `<limit>` attributes the numeric model does not read.
    urdf: &'static str,
    /// The constants of the emitted crate.
    velocity_limits: &'static [f64],
    torque_limits: &'static [f64],
    /// `generated/<robot>/src`, whose items are searched for constants not every crate has.
    source: &'static str,
    /// The tool point from published kinematics, in the world.
    published_tool_point: fn(&[f64]) -> [f64; 3],
}

// ---------------------------------------------------------------------------------------------
// Comparison and the worst errors seen.

/// The worst `max |a − b| / max(|a|, |b|)` per quantity, printed at the end of a check (run
/// with `--nocapture` to see them).
#[derive(Default)]
struct Worst(BTreeMap<String, f64>);

impl Worst {
    /// Asserts `max |got − expected| ≤ rel · (largest magnitude)`, recording the ratio.
    fn check(
        &mut self,
        what: &str,
        got: &[f64],
        expected: &[f64],
        rel: f64,
        at: &dyn Fn() -> String,
    ) {
        assert_eq!(got.len(), expected.len(), "{what}: lengths");
        let largest = got
            .iter()
            .chain(expected)
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let (mut err, mut worst) = (0.0f64, 0);
        for (i, (x, y)) in got.iter().zip(expected).enumerate() {
            let e = (x - y).abs();
            // A NaN anywhere fails.
            if e > err || e.is_nan() {
                (err, worst) = (e, i);
            }
        }
        let ratio = if largest > 0.0 { err / largest } else { err };
        assert!(
            err <= rel * largest,
            "{what}: entry {worst}: got {} expected {}, |Δ| = {err:e} = {ratio:e} of the \
             largest magnitude {largest:e} (allowed {rel:e}) at {}",
            got[worst],
            expected[worst],
            at()
        );
        let entry = self.0.entry(what.to_string()).or_insert(0.0);
        *entry = entry.max(ratio);
    }

    fn report(&self, title: &str) {
        let mut text = format!("{title}: worst |Δ| / largest magnitude\n");
        for (what, ratio) in &self.0 {
            text += &format!("  {what:<48} {ratio:.2e}\n");
        }
        println!("{text}");
    }
}

fn flatten(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn mat_vec(m: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

/// The block `rows × cols` of `m`.
fn block(m: &[Vec<f64>], rows: std::ops::Range<usize>, cols: std::ops::Range<usize>) -> Matrix {
    m[rows].iter().map(|r| r[cols.clone()].to_vec()).collect()
}

/// A random state: every coordinate in [−π, π] (platform x and y in metres), velocities in
/// [−2, 2], accelerations in [−4, 4].
fn state(rng: &mut Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        rng.vector(n, -PI, PI),
        rng.vector(n, -2.0, 2.0),
        rng.vector(n, -4.0, 4.0),
    )
}

fn at(q: &[f64], qd: &[f64]) -> String {
    format!("q = {q:?}, q̇ = {qd:?}")
}

// ---------------------------------------------------------------------------------------------
// The checks, generic over the robot.

/// Relative tolerance against the numeric model (see the module documentation).
const REL: f64 = 1e-10;

/// (Check 1.) The full model: H, C q̇ and g against the numeric model's.
fn check_full_model(r: &UrdfRobot, seed: u64) {
    let model = &r.model;
    let mut worst = Worst::default();
    for e in &r.emitted {
        assert_eq!(
            (e.n, e.p, e.m),
            (model.n(), model.p(), model.n() - model.p())
        );
        let mut rng = Rng::new(seed);
        for _ in 0..STATES {
            let (q, qd, _) = state(&mut rng, e.n);
            let w = || at(&q, &qd);
            let name = |f: &str| format!("{f} ({})", e.receiver);
            worst.check(
                &name("mass_matrix"),
                &flatten(&(e.mass_matrix)(&q)),
                &flatten(&model.mass_matrix(&q)),
                REL,
                &w,
            );
            worst.check(
                &name("coriolis_qd"),
                &(e.coriolis_qd)(&q, &qd),
                &model.coriolis_qd(&q, &qd),
                REL,
                &w,
            );
            worst.check(
                &name("gravity"),
                &(e.gravity)(&q),
                &model.gravity(&q),
                REL,
                &w,
            );
        }
    }
    worst.report("full model");
}

/// (Check 2.) The reduced (arm-row) model: H_pm and H_m are blocks of the numeric H; C_pmm q̇,
/// g_m and the arm torques are the arm rows of the numeric recursion; C_pmm itself against the
/// Christoffel matrix formed by finite differences of the numeric H, and against C_pmm q̇.
///
/// With `h_q = ∂(H q̇)/∂q` (q̇ held) and `Ḣ` along q̇, the Christoffel matrix of mmgen's
/// documentation, `C_ij = Σ_k ½(∂H_ij/∂q_k + ∂H_ik/∂q_j − ∂H_jk/∂q_i) q̇_k`, is
/// `½(Ḣ_ij + (h_q)_ij − (h_q)_ji)`: every term a first derivative of the numeric H. Fourth-order
/// differences at h = 10⁻³: truncation h⁴/30 · |∂⁵H| (H is a trigonometric polynomial of
/// degree ≤ 2 in each angle, so along q̇ each derivative gains a factor ≲ Σ 2|q̇_k| ≈ 10:
/// 3·10⁻¹⁴ · 10⁵ · |H_arm| ≈ 10⁻⁸ at worst, the arm's |H| being ~1 kg·m²), rounding
/// 1.5·ε·|H|/h with |H| ≤ 170 kg (the platform): ≈ 6·10⁻¹¹ absolute. C's largest entries are
/// ~1–10, so 10⁻⁷ of the largest magnitude is a safe margin over both.
fn check_reduced_model(r: &UrdfRobot, seed: u64) {
    let model = &r.model;
    let mut worst = Worst::default();
    let fd = 1e-3;
    for e in &r.emitted {
        let (n, p) = (e.n, e.p);
        let mut rng = Rng::new(seed);
        for _ in 0..STATES {
            let (q, qd, qdd) = state(&mut rng, n);
            let w = || at(&q, &qd);
            let name = |f: &str| format!("{f} ({})", e.receiver);
            let h = model.mass_matrix(&q);
            worst.check(
                &name("h_pm"),
                &flatten(&(e.h_pm)(&q)),
                &flatten(&block(&h, p..n, 0..p)),
                REL,
                &w,
            );
            worst.check(
                &name("h_m"),
                &flatten(&(e.h_m)(&q)),
                &flatten(&block(&h, p..n, p..n)),
                REL,
                &w,
            );
            worst.check(
                &name("c_pmm_qd"),
                &(e.c_pmm_qd)(&q, &qd),
                &model.coriolis_qd(&q, &qd)[p..],
                REL,
                &w,
            );
            worst.check(&name("g_m"), &(e.g_m)(&q), &model.gravity(&q)[p..], REL, &w);
            worst.check(
                &name("arm_torque"),
                &(e.arm_torque)(&q, &qd, &qdd),
                &model.inverse_dynamics(&q, &qd, &qdd)[p..],
                REL,
                &w,
            );
            worst.check(
                &name("inverse_dynamics"),
                &(e.inverse_dynamics)(&q, &qd, &qdd),
                &model.inverse_dynamics(&q, &qd, &qdd),
                REL,
                &w,
            );
            let c = (e.c_pmm)(&q, &qd);
            assert_eq!((c.len(), c[0].len()), (n - p, n), "c_pmm is M × N");
            // C_pmm q̇ = C_pmm_qd: the same rows of C, twice emitted.
            worst.check(
                &name("c_pmm · q̇ vs c_pmm_qd"),
                &mat_vec(&c, &qd),
                &(e.c_pmm_qd)(&q, &qd),
                1e-12,
                &w,
            );
            // The Christoffel matrix from the numeric H.
            let hdot = d1(|s| flatten(&model.mass_matrix(&shifted(&q, &qd, s))), fd);
            let hq: Vec<Vec<f64>> = (0..n)
                .map(|j| {
                    let e = unit(n, j);
                    d1(
                        |s| mat_vec(&model.mass_matrix(&shifted(&q, &e, s)), &qd),
                        fd,
                    )
                })
                .collect(); // hq[j][i] = ∂(H q̇)_i / ∂q_j
            let christoffel: Vec<f64> = (p..n)
                .flat_map(|i| {
                    let (hdot, hq) = (&hdot, &hq);
                    (0..n).map(move |j| 0.5 * (hdot[i * n + j] + hq[j][i] - hq[i][j]))
                })
                .collect();
            worst.check(
                &name("c_pmm vs Christoffel of the numeric H (FD)"),
                &flatten(&c),
                &christoffel,
                1e-7,
                &w,
            );
        }
    }
    worst.report("reduced model");
}

/// (Check 2.) Ḣ: against central differences of the numeric H along q̇ (fourth order,
/// h = 10⁻³, tolerance 10⁻⁷ by the error estimate of [`check_reduced_model`]), and
/// `Ḣ = C + Cᵀ` on the arm × arm block, where C_pmm gives both C_ij and C_ji (a property of
/// the Christoffel C, exact up to rounding: 10⁻¹⁰).
fn check_mass_matrix_dot(r: &UrdfRobot, seed: u64) {
    let model = &r.model;
    let mut worst = Worst::default();
    for e in &r.emitted {
        let (n, p) = (e.n, e.p);
        let mut rng = Rng::new(seed);
        for _ in 0..STATES {
            let (q, qd, _) = state(&mut rng, n);
            let w = || at(&q, &qd);
            let name = |f: &str| format!("{f} ({})", e.receiver);
            let hdot = (e.mass_matrix_dot)(&q, &qd);
            let fd = d1(|s| flatten(&model.mass_matrix(&shifted(&q, &qd, s))), 1e-3);
            worst.check(
                &name("mass_matrix_dot vs FD of the numeric H"),
                &flatten(&hdot),
                &fd,
                1e-7,
                &w,
            );
            let c = (e.c_pmm)(&q, &qd);
            let sym: Vec<f64> = (0..n - p)
                .flat_map(|a| {
                    let c = &c;
                    (0..n - p).map(move |b| c[a][p + b] + c[b][p + a])
                })
                .collect();
            worst.check(
                &name("mass_matrix_dot = C + Cᵀ (arm block)"),
                &flatten(&block(&hdot, p..n, p..n)),
                &sym,
                1e-10,
                &w,
            );
        }
    }
    worst.report("mass_matrix_dot");
}

/// (Check 3.) Kinematics: the tool point against the numeric model's; J, J̇ q̇ and J̇ against
/// central differences of the numeric tool point.
///
/// * J = ∂x/∂q, fourth order at h = 10⁻³: truncation h⁴/30 · |∂⁵x| ≈ 3·10⁻¹⁴ m (the arm's
///   reach is ~1 m), rounding 1.5·ε·|x|/h ≈ 2·10⁻¹² (|x| ≲ 6 m with the platform): J's
///   entries are ≥ 1 (the platform's unit columns), so 10⁻⁹ of the largest is a wide margin.
/// * J̇ q̇ = d²/ds² x(q + s q̇) at s = 0 (q̈ = 0 on that line), fourth order at h = 2·10⁻³
///   (rounding falls as 1/h², truncation grows as h⁴; at 10⁻³ rounding dominates):
///   rounding 5.3·ε·|x|/h² ≈ 1.3·10⁻⁹ m/s², truncation h⁴/90 · |d⁶x/ds⁶| ≈ 2·10⁻¹³ · 10⁴ m/s²
///   (a factor ≲ 5 per derivative along q̇ on a ~1 m arm); J̇ q̇ is ~0.1–10 m/s², so 10⁻⁷ of
///   the largest.
/// * J̇_rc = d/ds ∂x_r/∂q_c (q + s q̇), nested fourth-order first differences at h = 2·10⁻³:
///   rounding ≈ (1.5/h)²·ε·|x| ≈ 6·10⁻¹⁰, truncation as above; J̇ is ~0.1–10 (1/s), so 10⁻⁷.
fn check_kinematics(r: &UrdfRobot, seed: u64) {
    let model = &r.model;
    let mut worst = Worst::default();
    let (fd, fd2) = (1e-3, 2e-3);
    // The task coordinates near a state `at`: the tool point, then (a pose task) the rotation
    // vector of R(q) R(at)ᵀ, whose derivative at `at` along a direction is the tool's angular
    // velocity (ω from Ṙ Rᵀ) and whose second derivative along a line is its angular
    // acceleration (log(R(s) R(0)ᵀ) = s ω + s²/2 α + O(s³)).
    let x = |at: &[f64], q: &[f64]| {
        let mut x = model.tool_point(q).to_vec();
        if r.emitted[0].task == 6 {
            x.extend(rotation_log(&mul(
                &model.tool_rotation(q),
                &transpose(&model.tool_rotation(at)),
            )));
        }
        x
    };
    for e in &r.emitted {
        let (n, task) = (e.n, e.task);
        assert_eq!(task, 6, "a pose task");
        let mut rng = Rng::new(seed);
        for _ in 0..STATES {
            let (q, qd, _) = state(&mut rng, n);
            let w = || at(&q, &qd);
            let name = |f: &str| format!("{f} ({})", e.receiver);
            worst.check(
                &name("forward_kinematics"),
                &(e.forward_kinematics)(&q),
                &model.tool_point(&q),
                REL,
                &w,
            );
            worst.check(
                &name("tool_rotation"),
                &flatten(&(e.tool_rotation)(&q)),
                model.tool_rotation(&q).as_flattened(),
                REL,
                &w,
            );
            // Column c of J: ∂x/∂q_c.
            let columns: Vec<Vec<f64>> = (0..n)
                .map(|c| {
                    let e = unit(n, c);
                    d1(|s| x(&q, &shifted(&q, &e, s)), fd)
                })
                .collect();
            let j_fd: Vec<f64> = (0..task)
                .flat_map(|r| columns.iter().map(move |col| col[r]))
                .collect();
            // 1e-8: the orientation rows difference nalgebra's rotation logarithm, whose
            // rounding (~10⁻¹⁶ of π) over the 1 mm step gives ~10⁻¹² per evaluation but whose
            // branch near θ = 0 adds ~10⁻⁹ (measured 1.3·10⁻⁹ on the Panda).
            worst.check(
                &name("jacobian vs FD"),
                &flatten(&(e.jacobian)(&q)),
                &j_fd,
                1e-8,
                &w,
            );
            // 1e-6: the second difference's truncation h⁴ f⁽⁶⁾/90 grows as the sixth power of
            // the tool's angular rate, up to ~6 rad/s at these q̇ (10⁻⁷ measured on the UR5).
            worst.check(
                &name("jacobian_dot_qd vs FD"),
                &(e.jacobian_dot_qd)(&q, &qd),
                &d2(|s| x(&q, &shifted(&q, &qd, s)), fd2),
                1e-6,
                &w,
            );
            let jdot = (e.jacobian_dot)(&q, &qd);
            // J̇'s column c: d/ds of J(q + s q̇)'s column c, each J taken at its own state.
            let jdot_columns: Vec<Vec<f64>> = (0..n)
                .map(|c| {
                    let e = unit(n, c);
                    d1(
                        |s| {
                            let qs = shifted(&q, &qd, s);
                            d1(|u| x(&qs, &shifted(&qs, &e, u)), fd2)
                        },
                        fd2,
                    )
                })
                .collect();
            let jdot_fd: Vec<f64> = (0..task)
                .flat_map(|r| jdot_columns.iter().map(move |col| col[r]))
                .collect();
            // Nested differences: their truncation grows with the angular rate as above
            // (measured 1.05·10⁻⁷ on the UR5). J̇ is also pinned exactly by J̇ · q̇ = J̇ q̇ below.
            worst.check(
                &name("jacobian_dot vs FD"),
                &flatten(&jdot),
                &jdot_fd,
                1e-6,
                &w,
            );
            worst.check(
                &name("jacobian_dot · q̇ vs jacobian_dot_qd"),
                &mat_vec(&jdot, &qd),
                &(e.jacobian_dot_qd)(&q, &qd),
                1e-12,
                &w,
            );
        }
    }
    worst.report("kinematics");
}

/// (Check 4.) The emitted tool point against the robot's published kinematics (1e-10: see the
/// robot's `published_tool_point`).
fn check_published_kinematics(r: &UrdfRobot, seed: u64) {
    let mut worst = Worst::default();
    for e in &r.emitted {
        let mut rng = Rng::new(seed);
        for k in 0..STATES {
            let (mut q, qd, _) = state(&mut rng, e.n);
            if k == 0 {
                q.fill(0.0);
            }
            worst.check(
                &format!("forward_kinematics vs published ({})", e.receiver),
                &(e.forward_kinematics)(&q),
                &(r.published_tool_point)(&q),
                REL,
                &|| at(&q, &qd),
            );
        }
    }
    worst.report("published kinematics");
}

/// The `<limit>` attributes `velocity` and `effort` of each arm joint, straight from the URDF
/// text (the numeric model reads only `lower` and `upper`).
fn urdf_velocity_effort(urdf: &str, joints: &[String]) -> Vec<(f64, f64)> {
    let doc = roxmltree::Document::parse(urdf).unwrap();
    joints
        .iter()
        .map(|name| {
            let joint = doc
                .root_element()
                .children()
                .find(|c| c.has_tag_name("joint") && c.attribute("name") == Some(name))
                .unwrap_or_else(|| panic!("no joint {name}"));
            let limit = joint
                .children()
                .find(|c| c.has_tag_name("limit"))
                .unwrap_or_else(|| panic!("joint {name}: no <limit>"));
            let value = |a: &str| -> f64 {
                limit
                    .attribute(a)
                    .unwrap_or_else(|| panic!("joint {name}: no {a}"))
                    .parse()
                    .unwrap()
            };
            (value("velocity"), value("effort"))
        })
        .collect()
}

/// (Check 5.) VELOCITY_LIMITS and TORQUE_LIMITS on the arm joints are the URDF's `velocity` and
/// `effort`, exactly: both sides are the f64 nearest the same decimal (mmgen reads it exactly
/// and emits the nearest f64, `str::parse` rounds to nearest).
fn check_velocity_torque_limits(r: &UrdfRobot) {
    let (n, p) = (r.model.n(), r.model.p());
    let names = r.model.joint_names();
    let expected = urdf_velocity_effort(r.urdf, &names[p..]);
    assert_eq!((r.velocity_limits.len(), r.torque_limits.len()), (n, n));
    for (k, (velocity, effort)) in expected.into_iter().enumerate() {
        let name = &names[p + k];
        assert_eq!(
            r.velocity_limits[p + k],
            velocity,
            "velocity limit of {name}"
        );
        assert_eq!(r.torque_limits[p + k], effort, "torque limit of {name}");
    }
    // The source reader of `check_position_limits` reads these two constants right.
    assert_eq!(
        emitted_constant(r.source, "VELOCITY_LIMITS").unwrap(),
        r.velocity_limits
    );
    assert_eq!(
        emitted_constant(r.source, "TORQUE_LIMITS").unwrap(),
        r.torque_limits
    );
}

/// The value of `const NAME: [f64; N] = [...];` among the top-level items of the emitted
/// crate's source files. Read from the source, not from the crate, so that this check
/// compiles before mmgen emits the constant; once every crate has it, `g::NAME` can replace
/// this.
fn emitted_constant(dir: &str, name: &str) -> Result<Vec<f64>, String> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| format!("{dir}: {e}"))?
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "rs"))
        .collect();
    files.sort();
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let file = syn::parse_file(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        for item in file.items {
            if let syn::Item::Const(c) = item
                && c.ident == name
            {
                let syn::Expr::Array(array) = *c.expr else {
                    return Err(format!("{name} is not an array literal"));
                };
                return array.elems.iter().map(value).collect();
            }
        }
    }
    Err(format!("{dir}: no `const {name}`"))
}

/// A constant f64 expression of the emitted code: literals, `f64::INFINITY`,
/// `f64::NEG_INFINITY`, `consts::PI`-style constants, negation and + − × ÷.
fn value(e: &syn::Expr) -> Result<f64, String> {
    use syn::{BinOp, Expr, Lit, UnOp};
    let err = |e: &dyn std::fmt::Display| e.to_string();
    match e {
        Expr::Lit(l) => match &l.lit {
            Lit::Float(f) => f.base10_parse::<f64>().map_err(|e| err(&e)),
            Lit::Int(i) => i.base10_parse::<f64>().map_err(|e| err(&e)),
            _ => Err("not a number".into()),
        },
        Expr::Paren(p) => value(&p.expr),
        Expr::Group(g) => value(&g.expr),
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => Ok(-value(&u.expr)?),
        Expr::Binary(b) => {
            let (l, r) = (value(&b.left)?, value(&b.right)?);
            match b.op {
                BinOp::Add(_) => Ok(l + r),
                BinOp::Sub(_) => Ok(l - r),
                BinOp::Mul(_) => Ok(l * r),
                BinOp::Div(_) => Ok(l / r),
                _ => Err("an unexpected operator".into()),
            }
        }
        Expr::Path(p) => {
            let last = p.path.segments.last().map(|s| s.ident.to_string());
            match last.as_deref() {
                Some("INFINITY") => Ok(f64::INFINITY),
                Some("NEG_INFINITY") => Ok(f64::NEG_INFINITY),
                Some("PI") => Ok(PI),
                Some("TAU") => Ok(std::f64::consts::TAU),
                Some("FRAC_PI_2") => Ok(FRAC_PI_2),
                other => Err(format!("an unknown constant {other:?}")),
            }
        }
        _ => Err("an unexpected expression".into()),
    }
}

/// (Check 5.) LOWER_LIMITS and UPPER_LIMITS are the URDF's `lower` and `upper` on the arm joints
/// (−∞ and +∞ on the platform's, and where the URDF gives none), within 1e-10 relative:
/// mmgen may read `6.28318530718` as 2π (2·10⁻¹² off), as it reads the quarter turns.
fn check_position_limits(r: &UrdfRobot) {
    let lower = emitted_constant(r.source, "LOWER_LIMITS").unwrap();
    let upper = emitted_constant(r.source, "UPPER_LIMITS").unwrap();
    let n = r.model.n();
    assert_eq!((lower.len(), upper.len()), (n, n));
    let names = r.model.joint_names();
    for (k, limit) in r.model.limits().into_iter().enumerate() {
        let (lo, hi) = limit.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        for (got, expected, which) in [(lower[k], lo, "lower"), (upper[k], hi, "upper")] {
            let ok = if expected.is_finite() {
                (got - expected).abs() <= REL * expected.abs().max(1.0)
            } else {
                got == expected
            };
            assert!(ok, "{which} limit of {}: {got} vs {expected}", names[k]);
        }
    }
}

/// One test per check for the robot `$setup()`, in the module `$module`; the attributes before
/// `position_limits` go on that test (e.g. an `#[ignore]` while a crate lacks the constants).
macro_rules! urdf_robot_tests {
    ($module:ident, $setup:ident, position_limits: $(#[$attr:meta])*) => {
        mod $module {
            use super::*;

            #[test]
            fn full_model() {
                check_full_model(&$setup(), 1);
            }

            #[test]
            fn reduced_model() {
                check_reduced_model(&$setup(), 2);
            }

            #[test]
            fn mass_matrix_dot() {
                check_mass_matrix_dot(&$setup(), 3);
            }

            #[test]
            fn kinematics() {
                check_kinematics(&$setup(), 4);
            }

            #[test]
            fn published_kinematics() {
                check_published_kinematics(&$setup(), 5);
            }

            #[test]
            fn velocity_and_torque_limits() {
                check_velocity_torque_limits(&$setup());
            }

            #[test]
            $(#[$attr])*
            fn position_limits() {
                check_position_limits(&$setup());
            }
        }
    };
}

// ---------------------------------------------------------------------------------------------
// Published kinematics, written out here.

use common::M3;
type V3 = [f64; 3];
/// A homogeneous transform as (rotation, translation).
type Pose = (M3, V3);

fn apply(a: &M3, v: V3) -> V3 {
    let mut r = [0.0; 3];
    for i in 0..3 {
        for k in 0..3 {
            r[i] += a[i][k] * v[k];
        }
    }
    r
}

fn compose(a: &Pose, b: &Pose) -> Pose {
    let t = apply(&a.0, b.1);
    (
        mul(&a.0, &b.0),
        [a.1[0] + t[0], a.1[1] + t[1], a.1[2] + t[2]],
    )
}

fn rx(t: f64) -> Pose {
    let (s, c) = t.sin_cos();
    ([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]], [0.0; 3])
}

fn rz(t: f64) -> Pose {
    let (s, c) = t.sin_cos();
    ([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], [0.0; 3])
}

fn trans(v: V3) -> Pose {
    ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], v)
}

/// Standard DH (Denavit–Hartenberg 1955): Rz(θ) Tz(d) Tx(a) Rx(α).
fn dh_standard(theta: f64, d: f64, a: f64, alpha: f64) -> Pose {
    compose(&compose(&rz(theta), &trans([a, 0.0, d])), &rx(alpha))
}

// ---------------------------------------------------------------------------------------------
// ur5_ridgeback: robots/ur5_ridgeback.toml.

/// Universal Robots' published standard DH of the UR5 (θᵢ = qᵢ, no offsets):
/// d = (0.089159, 0, 0, 0.10915, 0.09465, 0.0823), a = (0, −0.425, −0.39225, 0, 0, 0),
/// α = (π/2, 0, 0, π/2, −π/2, 0), between the constant base transform Rz(π) (`base_link` ←
/// DH frame 0, derived from the URDF by hand in `urdf_numeric.rs`) and an identity at the tip:
/// world ← tool0 = Trans(x, y, 0)·Rz(yaw)·Trans(0, 0, 0.32)·Rz(π)·DH(q).
///
/// Tolerance 1e-10: the published numbers use exact quarter turns, as mmgen does; only
/// rounding separates the two (≲ 10⁻¹⁵ of the ~1–5 m coordinates).
fn ur5_published_tool_point(q: &[f64]) -> [f64; 3] {
    let d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    let a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let platform = compose(&trans([q[0], q[1], 0.0]), &rz(q[2]));
    let base = compose(&compose(&platform, &trans([0.0, 0.0, 0.32])), &rz(PI));
    (0..6)
        .fold(base, |t, i| {
            compose(&t, &dh_standard(q[3 + i], d[i], a[i], alpha[i]))
        })
        .1
}

fn ur5_ridgeback() -> UrdfRobot {
    UrdfRobot {
        emitted: emitted!(ur5_ridgeback),
        model: ur5_ridgeback_model(&exact_quarter_turns(UR5)),
        urdf: UR5,
        velocity_limits: &ur5_ridgeback::VELOCITY_LIMITS,
        torque_limits: &ur5_ridgeback::TORQUE_LIMITS,
        source: concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../generated/ur5_ridgeback/src"
        ),
        published_tool_point: ur5_published_tool_point,
    }
}

urdf_robot_tests!(ur5_ridgeback_vs_urdf, ur5_ridgeback, position_limits:);

// ---------------------------------------------------------------------------------------------
// panda_mobile: robots/panda_mobile.toml.

/// Modified DH (Craig): Rx(α) Tx(a) Rz(θ) Tz(d).
fn dh_modified(a: f64, alpha: f64, theta: f64, d: f64) -> Pose {
    compose(
        &compose(&compose(&rx(alpha), &trans([a, 0.0, 0.0])), &rz(theta)),
        &trans([0.0, 0.0, d]),
    )
}

/// Franka's published modified DH of the Panda (θᵢ = qᵢ): a = (0, 0, 0, 0.0825, −0.0825, 0,
/// 0.088), d = (0.333, 0, 0.316, 0, 0.384, 0, 0), α = (0, −π/2, π/2, π/2, −π/2, π/2, π/2),
/// then the flange d = 0.107; `panda_link0` ← `panda_link8` is exactly this chain (identity at
/// base and tip, derived by hand in `urdf_numeric.rs`), on the platform and mount:
/// world ← panda_link8 = Trans(x, y, 0)·Rz(yaw)·Trans(0, 0, 0.4)·MDH(q)·Tz(0.107).
fn panda_published_tool_point(q: &[f64]) -> [f64; 3] {
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let alpha = [
        0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2,
    ];
    let platform = compose(&trans([q[0], q[1], 0.0]), &rz(q[2]));
    let base = compose(&platform, &trans([0.0, 0.0, 0.4]));
    let arm = (0..7).fold(base, |t, i| {
        compose(&t, &dh_modified(a[i], alpha[i], q[3 + i], d[i]))
    });
    compose(&arm, &trans([0.0, 0.0, 0.107])).1
}

/// The Panda URDF writes π/2 as the f64 nearest it, which is mmgen's exact quarter turn in
/// f64, so the numeric model reads the file as it is. The hand's −π/4 yaw is not a quarter
/// turn: mmgen keeps it as a constant-angle symbol, the numeric model as the f64 written.
fn panda_mobile() -> UrdfRobot {
    UrdfRobot {
        emitted: emitted!(panda_mobile),
        model: panda_mobile_model(),
        urdf: PANDA,
        velocity_limits: &panda_mobile::VELOCITY_LIMITS,
        torque_limits: &panda_mobile::TORQUE_LIMITS,
        source: concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/panda_mobile/src"),
        published_tool_point: panda_published_tool_point,
    }
}

urdf_robot_tests!(panda_mobile_vs_urdf, panda_mobile, position_limits:);

/// The TOML's inertia expressions, evaluated in f64, are the hand-worked values above.
#[test]
fn ur5_ridgeback_platform_inertias_are_the_tomls() {
    let body = ur5_ridgeback_platform().body.unwrap();
    let diagonal = [body.inertia[0][0], body.inertia[1][1], body.inertia[2][2]];
    let toml = [
        135.0 * (0.79f64.powi(2) + 0.32f64.powi(2)) / 12.0,
        135.0 * (0.96f64.powi(2) + 0.32f64.powi(2)) / 12.0,
        135.0 * (0.96f64.powi(2) + 0.79f64.powi(2)) / 12.0,
    ];
    for (a, b) in diagonal.iter().zip(toml) {
        assert!((a - b).abs() <= 1e-14 * b, "{a} vs {b}");
    }
    // The description says so.
    let text = include_str!("../../robots/ur5_ridgeback.toml");
    for needle in [
        r#"mount = { xyz = [0, 0, 0.32] }"#,
        r#"body = { mass = 135, com = [0, 0, 0.16], inertia = { "#,
        r#"xx = "135 * (0.79^2 + 0.32^2) / 12", "#,
        r#"yy = "135 * (0.96^2 + 0.32^2) / 12", "#,
        r#"zz = "135 * (0.96^2 + 0.79^2) / 12" } }"#,
        r#"gravity = [0, 0, -9.81]"#,
        r#"root = "world""#,
        r#"tip = "tool0""#,
    ] {
        assert!(text.contains(needle), "robots/ur5_ridgeback.toml: {needle}");
    }
}

/// What separates the emitted UR5 from the numeric model of the URDF as written is the
/// 12-digit quarter turn: with exact quarter turns ([`exact_quarter_turns`]) the two agree to
/// rounding (≲ 10⁻¹⁴ of the largest magnitude: asserted at 1e-13). As written, the three
/// angles on the chain, each 4.9·10⁻¹² off, move every entry by ≲ 3 · 4.9·10⁻¹² times the
/// natural scale of its row, and a gravity or Coriolis row can cancel to ~1/50 of that scale:
/// ≲ 10⁻⁹ of the largest magnitude (asserted; ~1.3·10⁻¹⁰ observed).
#[test]
fn quarter_turn_rounding_is_all_that_separates_the_models() {
    let written = ur5_ridgeback_model(UR5);
    let exact = ur5_ridgeback_model(&exact_quarter_turns(UR5));
    let e = &emitted!(ur5_ridgeback)[0];
    let p = e.p;
    let (mut vs_written, mut vs_exact) = (Worst::default(), Worst::default());
    for (worst, m, rel) in [
        (&mut vs_written, &written, 1e-9),
        (&mut vs_exact, &exact, 1e-13),
    ] {
        let mut rng = Rng::new(1);
        for _ in 0..STATES {
            let (q, qd, qdd) = state(&mut rng, e.n);
            let w = || at(&q, &qd);
            let h = m.mass_matrix(&q);
            worst.check(
                "mass_matrix",
                &flatten(&(e.mass_matrix)(&q)),
                &flatten(&h),
                rel,
                &w,
            );
            worst.check(
                "h_m",
                &flatten(&(e.h_m)(&q)),
                &flatten(&block(&h, p..e.n, p..e.n)),
                rel,
                &w,
            );
            worst.check(
                "coriolis_qd",
                &(e.coriolis_qd)(&q, &qd),
                &m.coriolis_qd(&q, &qd),
                rel,
                &w,
            );
            worst.check("gravity", &(e.gravity)(&q), &m.gravity(&q), rel, &w);
            worst.check(
                "arm_torque",
                &(e.arm_torque)(&q, &qd, &qdd),
                &m.inverse_dynamics(&q, &qd, &qdd)[p..],
                rel,
                &w,
            );
            worst.check(
                "inverse_dynamics",
                &(e.inverse_dynamics)(&q, &qd, &qdd),
                &m.inverse_dynamics(&q, &qd, &qdd),
                rel,
                &w,
            );
            worst.check(
                "forward_kinematics",
                &(e.forward_kinematics)(&q),
                &m.tool_point(&q),
                rel,
                &w,
            );
        }
    }
    vs_written.report("emitted vs the URDF as written (12-digit quarter turns)");
    vs_exact.report("emitted vs the URDF with exact quarter turns");
}
