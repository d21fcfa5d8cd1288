//! The thesis's method proven on every robot: the reduced model equals the arm rows of a full
//! Lagrange derivation exactly (in relative and in the robots' own coordinates), the errata
//! are demonstrated, Ḣ − 2C is skew-symmetric, and an independent f64 Newton–Euler agrees.

// Matrix code reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{Rng, assert_close_floor, rnea, robot, robots, total_mass};
use mmgen::{
    Angle, AngleConvention, Block, Coordinates, Expr, FullModel, Kinematics, Left, Matrix,
    PTransform, Point, Rational, ReducedModel, Robot, Span, Symbol, TaskKinematics as Task, Var,
};

fn full(robot: &Robot, coordinates: Coordinates, symbol: Symbol) -> FullModel {
    FullModel::derive(
        robot,
        &Kinematics::new(robot, Span::Whole, coordinates),
        symbol,
    )
}

fn arm_rows(m: &Matrix, p: usize) -> Matrix {
    m[p..].to_vec()
}

#[test]
fn reduced_model_equals_the_full_models_arm_rows_in_relative_coordinates() {
    for (name, robot) in robots() {
        let f = full(&robot, Coordinates::Relative, Symbol::Christoffel);
        let r = ReducedModel::derive(&robot, Symbol::Christoffel);
        let p = robot.p();
        assert_eq!(r.h_rows(), arm_rows(&f.h, p), "{name}: [H_pm H_m]");
        assert_eq!(r.c_pmm, arm_rows(&f.c, p), "{name}: C_pmm");
        assert_eq!(r.c_pmm_qd, f.c_qd[p..].to_vec(), "{name}: C_pmm q̇");
        assert_eq!(r.g_m, f.g[p..].to_vec(), "{name}: g_m");
        assert!(r.claims.h22_is_fixed_base, "{name}: H22 = H_m (2.11)");
        assert!(
            r.claims.translational_symbols_nonzero.is_empty(),
            "{name}: h_ij1 = h_ij2 = 0 (2.19)"
        );
    }
}

#[test]
fn reduced_model_in_the_robots_coordinates_equals_a_full_model_derived_directly_in_them() {
    for (name, robot) in robots() {
        let t = PTransform::new(&robot);
        // Ground truth: Lagrange directly in q_nr (kinematics substituted before differentiating).
        let direct = full(&robot, Coordinates::Robot, Symbol::Christoffel);
        let reduced = t.reduced(&ReducedModel::derive(&robot, Symbol::Christoffel));
        let p = robot.p();
        assert_eq!(
            reduced.h_rows(),
            arm_rows(&direct.h, p),
            "{name}: H_nr = Pᵀ H_r P (2.27)"
        );
        assert_eq!(
            reduced.c_pmm,
            arm_rows(&direct.c, p),
            "{name}: C_nr = Pᵀ C_r P"
        );
        assert_eq!(
            reduced.c_pmm_qd,
            direct.c_qd[p..].to_vec(),
            "{name}: C_nr q̇_nr (2.31, corrected)"
        );
        assert_eq!(
            reduced.g_m,
            direct.g[p..].to_vec(),
            "{name}: g_nr = Pᵀ g_r (2.30)"
        );
        // And the full model transforms the same way.
        assert_eq!(
            t.full(&full(&robot, Coordinates::Relative, Symbol::Christoffel)),
            direct,
            "{name}: full"
        );
    }
}

#[test]
fn erratum_2_18_the_printed_symbol_breaks_the_reduction() {
    for name in ["xr4000_arm4", "xr4000_arm4_relative", "puma560_xr4000"] {
        let robot = robot(name);
        let p = robot.p();
        let f = full(&robot, Coordinates::Relative, Symbol::Christoffel);
        // Summed over all j, k the printed symbol still gives the right C q̇ …
        assert_eq!(
            full(&robot, Coordinates::Relative, Symbol::AsadaSlotine).c_qd,
            f.c_qd,
            "{name}"
        );
        // … but the reduced formulas (2.19)/(2.23), which drop h_ij1 and h_ij2, do not.
        let printed = ReducedModel::derive(&robot, Symbol::AsadaSlotine);
        assert!(
            !printed.claims.translational_symbols_nonzero.is_empty(),
            "{name}: h_ij1 ≠ 0 with (2.18)"
        );
        let wrong = printed
            .c_pmm_qd
            .iter()
            .zip(&f.c_qd[p..])
            .filter(|(a, b)| a != b)
            .count();
        assert!(
            wrong > 0,
            "{name}: the printed symbol should give a wrong C q̇"
        );
        let right = ReducedModel::derive(&robot, Symbol::Christoffel);
        assert_eq!(right.c_pmm_qd, f.c_qd[p..].to_vec(), "{name}");
    }
}

#[test]
fn erratum_2_31_p_instead_of_p_transpose_gives_a_different_model() {
    for name in ["xr4000_arm4", "planar2r_vertical"] {
        let robot = robot(name);
        assert_eq!(robot.convention, AngleConvention::Absolute);
        let p = robot.p();
        let t = PTransform::new(&robot);
        let relative = ReducedModel::derive(&robot, Symbol::Christoffel);
        let direct = full(&robot, Coordinates::Robot, Symbol::Christoffel);
        let printed = t.vector(&relative.c_pmm_qd, Block::Arm, Left::PrintedP);
        let corrected = t.vector(&relative.c_pmm_qd, Block::Arm, Left::Transpose);
        assert_eq!(corrected, direct.c_qd[p..].to_vec(), "{name}: Pᵀ");
        let differences: Vec<Expr> = printed
            .iter()
            .zip(&direct.c_qd[p..])
            .map(|(a, b)| a - b)
            .collect();
        assert!(
            differences.iter().any(|d| !d.is_zero()),
            "{name}: P should differ"
        );
    }
}

#[test]
fn h_dot_minus_2c_is_skew_symmetric() {
    for (name, robot) in robots() {
        for coordinates in [Coordinates::Relative, Coordinates::Robot] {
            let f = full(&robot, coordinates, Symbol::Christoffel);
            let n = robot.n();
            let skew = |i: usize, j: usize| {
                f.h[i][j].time_derivative().unwrap() - f.c[i][j].scale(Rational::integer(2))
            };
            for i in 0..n {
                for j in i..n {
                    assert!(
                        (skew(i, j) + skew(j, i)).is_zero(),
                        "{name} {coordinates:?}: N_{i}{j} + N_{j}{i} ≠ 0"
                    );
                }
            }
        }
    }
}

#[test]
fn platform_claims_are_checked_not_assumed() {
    // Gravity with a horizontal component: seen from the rotating platform it depends on φ,
    // so (2.10)'s g2 = g_m(q_m) fails and the extra terms are derived, still exactly.
    let robot = robot("tilted_gravity");
    let r = ReducedModel::derive(&robot, Symbol::Christoffel);
    assert!(!r.claims.gravity_platform_independent);
    let f = full(&robot, Coordinates::Relative, Symbol::Christoffel);
    assert_eq!(r.g_m, f.g[robot.p()..].to_vec());
    assert!(
        r.g_m.iter().any(|g| g.diff(Var::Q(2)) != Expr::zero()),
        "g2 depends on φ"
    );
    for name in ["xr4000_arm4", "puma560_xr4000", "scara_lift"] {
        assert!(
            ReducedModel::derive(&common::robot(name), Symbol::Christoffel)
                .claims
                .gravity_platform_independent
        );
    }
}

/// x, y of (2.3) and J of (2.4), written out from the thesis (absolute arm angles, joints
/// 1-based in the thesis, 0-based here).
fn thesis_kinematics() -> (Vec<Expr>, Vec<Vec<Expr>>) {
    let l = |s: &str| Expr::constant(Rational::parse_decimal(s).unwrap());
    let lengths = [
        ("0.207", 2),
        ("0.184", 3),
        ("0.184", 4),
        ("0.184", 5),
        ("0.203", 6),
    ];
    // The world angle of link i: q3 for link 3, q_i + q3 for arm links (c_i3 of (2.3)).
    let angle = |i: usize| {
        let q3 = Angle::joint(2).unwrap();
        if i == 2 {
            q3
        } else {
            Angle::joint(i).unwrap().plus(q3).unwrap()
        }
    };
    let mut x = Expr::var(Var::Q(0)).unwrap();
    let mut y = Expr::var(Var::Q(1)).unwrap();
    for &(len, i) in &lengths {
        x = x + &l(len) * &Expr::cos(angle(i));
        y = y + &l(len) * &Expr::sin(angle(i));
    }
    let mut j = vec![vec![Expr::zero(); 7]; 2];
    j[0][0] = Expr::one();
    j[1][1] = Expr::one();
    for &(len, i) in &lengths {
        // Column 3: −Σ L_i s_i3, Σ L_i c_i3; column k ≥ 4: −L_k s_k3, L_k c_k3.
        j[0][2] = &j[0][2] - &(&l(len) * &Expr::sin(angle(i)));
        j[1][2] = &j[1][2] + &(&l(len) * &Expr::cos(angle(i)));
        if i > 2 {
            j[0][i] = -(&l(len) * &Expr::sin(angle(i)));
            j[1][i] = &l(len) * &Expr::cos(angle(i));
        }
    }
    (vec![x, y], j)
}

#[test]
fn xr4000_forward_kinematics_is_2_3_and_its_jacobian_is_2_4_exactly() {
    let robot = robot("xr4000_arm4");
    let kin = Kinematics::new(&robot, Span::Whole, Coordinates::Robot);
    let task = Task::new(&robot, &kin);
    let (x, j) = thesis_kinematics();
    assert_eq!(task.position, x, "(2.3)");
    assert_eq!(task.jacobian, j, "(2.4)");
    // J_nr = J_r P (2.26): the relative-coordinate Jacobian, substituted and multiplied by P.
    let relative = Task::new(
        &robot,
        &Kinematics::new(&robot, Span::Whole, Coordinates::Relative),
    );
    let t = PTransform::new(&robot);
    let p = robot.p_matrix();
    for r in 0..2 {
        for c in 0..7 {
            let jp: Expr = (0..7)
                .map(|k| {
                    t.substitute(&relative.jacobian[r][k])
                        .scale(Rational::integer(i128::from(p[k][c])))
                })
                .sum();
            assert_eq!(jp, j[r][c], "J_nr = J_r P at ({r}, {c})");
        }
    }
}

#[test]
fn xr4000_arm_gravity_vanishes() {
    let r = ReducedModel::derive(&robot("xr4000_arm4"), Symbol::Christoffel);
    assert!(
        r.g_m.iter().all(Expr::is_zero),
        "g_m of a horizontal arm is zero"
    );
}

#[test]
fn jacobian_dot_times_qd_matches_differentiating_j_qd() {
    // J̇ q̇ is the q̈-free part of d/dt (J q̇).
    for (name, robot) in robots() {
        let task = Task::new(
            &robot,
            &Kinematics::new(&robot, Span::Whole, Coordinates::Robot),
        );
        for (row, jd) in task.jacobian.iter().zip(&task.jacobian_dot_qd) {
            let v: Expr = row
                .iter()
                .enumerate()
                .map(|(j, e)| e * Expr::var(Var::Qd(j)).unwrap())
                .sum();
            let jq: Expr = row
                .iter()
                .enumerate()
                .map(|(j, e)| e * Expr::var(Var::Qdd(j)).unwrap())
                .sum();
            assert_eq!(&v.time_derivative().unwrap() - &jq, *jd, "{name}");
        }
    }
}

#[test]
fn symbolic_full_model_agrees_with_numeric_newton_euler() {
    let mut rng = Rng::new(0x5eed);
    for (name, robot) in common::dh_robots() {
        let f = full(&robot, Coordinates::Robot, Symbol::Christoffel);
        let task = Task::new(
            &robot,
            &Kinematics::new(&robot, Span::Whole, Coordinates::Robot),
        );
        let n = robot.n();
        let mass = total_mass(&robot);
        for _ in 0..100 {
            let (q, qd) = (rng.vector(n, -3.0, 3.0), rng.vector(n, -2.0, 2.0));
            let point = Point {
                angles: &robot.constant_angle_values(),
                q: &q,
                qd: &qd,
                qdd: &[],
            };
            let (h, c_qd, g) = rnea::model(&robot, &q, &qd);
            for i in 0..n {
                let row: Vec<f64> = f.h[i].iter().map(|e| e.eval(&point)).collect();
                assert_close_floor(
                    &row,
                    &h[i],
                    1e-10,
                    1e-3 * mass,
                    &format!("{name}: H row {i}"),
                );
            }
            let sym_c: Vec<f64> = f.c_qd.iter().map(|e| e.eval(&point)).collect();
            assert_close_floor(
                &sym_c,
                &c_qd,
                1e-10,
                1e-3 * mass * 4.0,
                &format!("{name}: C q̇"),
            );
            let sym_g: Vec<f64> = f.g.iter().map(|e| e.eval(&point)).collect();
            assert_close_floor(&sym_g, &g, 1e-10, 1e-3 * mass * 9.81, &format!("{name}: g"));
            let x: Vec<f64> = task.position.iter().map(|e| e.eval(&point)).collect();
            assert_close_floor(
                &x,
                &rnea::task_position(&robot, &q),
                1e-12,
                1.0,
                &format!("{name}: forward kinematics"),
            );
        }
    }
}

fn print_matrix(out: &mut String, name: &str, m: &Matrix, row0: usize, col0: usize) {
    for (i, row) in m.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            if !e.is_zero() {
                out.push_str(&format!(
                    "{name}[{},{}] = {e}\n",
                    row0 + i + 1,
                    col0 + j + 1
                ));
            }
        }
    }
}

#[test]
fn reduced_model_of_xr4000_arm4_in_thesis_notation() {
    let robot = robot("xr4000_arm4");
    let p = robot.p();
    let r = PTransform::new(&robot).reduced(&ReducedModel::derive(&robot, Symbol::Christoffel));
    let mut out = String::from(
        "Reduced model of xr4000_arm4 in its own (absolute) arm angles, (2.24):\n\
         [H_pm H_m] q̈ + C_pmm q̇ + g_m = τ_m. Rows and columns are the thesis's joint numbers;\n\
         s3 = sin q3, c34 = cos(q3 + q4), cos(q4 - q5) etc.; zero entries omitted.\n\n",
    );
    print_matrix(&mut out, "H_pm", &r.h_pm, p, 0);
    out.push('\n');
    print_matrix(&mut out, "H_m", &r.h_m, p, p);
    out.push('\n');
    for (i, e) in r.c_pmm_qd.iter().enumerate() {
        out.push_str(&format!("(C_pmm q̇)[{}] = {e}\n", p + i + 1));
    }
    out.push('\n');
    let zero = r.g_m.iter().all(Expr::is_zero);
    out.push_str(&format!(
        "g_m = {}\n",
        if zero {
            "0 (the arm moves in a horizontal plane)".to_owned()
        } else {
            format!("{:?}", r.g_m)
        }
    ));
    insta::assert_snapshot!(out);
}
