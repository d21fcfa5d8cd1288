//! A robot description as a neutral kinematic tree, for the peer benchmark's harness
//! (`bench/pinocchio/harness.cpp` builds its Pinocchio model from it): written from mmgen's
//! parsed, validated [`Robot`], so that the peer's model is the description mmgen generated
//! from (DH rows standard or modified, the `[base]` rotation, URDF chains with everything off
//! the chain merged into the links, the platform's body and mount), with no second reader.
//!
//! mmgen's chain is `F_i = F_(i−1) · before_i · Z(q_i) · after_i` (`F_(−1)` the base frame,
//! `Z` the rotation about or translation along z, the body of joint i given in `F_i`). A peer's
//! joint frame may be any constant re-orientation `J_i = F_(i−1) · before_i · Z(q_i) · C_i`:
//! its motion is then about or along `C_iᵀ e_z`. This file takes `C_i` so that `J_i` is
//! parallel to the world at q = 0 (its axis the joint's world axis at q = 0), if that axis
//! is a coordinate axis — the platform's slides and yaw become PX, PY, RZ — and otherwise
//! `C_i = I` (axis z). Then, in exact arithmetic until the last step:
//! the placement of `J_i` in `J_(i−1)` is `D_(i−1) · before_i · C_i`, with
//! `D_i = C_iᵀ · after_i` (`D_(−1)` the base frame), and the body of joint i in `J_i` is
//! its description's body moved by `D_i`.
//!
//! Also written: the description's P of (2.25)/(2.32), `q_r = P q` (the identity for
//! relative arm angles), and P⁻¹: the tree is in relative coordinates, the states in the
//! description's.
//!
//! `cargo run -p mmgen-tests --example kinematic_tree -- ROBOT.toml OUT.tree`
//!
//! The format, one record a line, numbers in `{:e}` with 17 significant digits:
//! `gravity gx gy gz`; per joint, in order,
//! `joint NAME revolute|prismatic PARENT axis AX AY AZ rotation R00 R01 … R22 translation
//! TX TY TZ mass M com CX CY CZ inertia IXX IXY IXZ IYY IYZ IZZ` (PARENT the index of the
//! parent joint, −1 the world; the rotation row-major, its columns the joint frame's axes in
//! the parent's; the inertia about the centre of mass, in the joint frame's axes); then
//! `p` and `p_inverse`, each followed by n rows of n integers.

use std::process::ExitCode;

use mmgen::matrix::{mat_mul, transpose};
use mmgen::{ConstAngle, DhConvention, Expr, Frame, Geometry, JointKind, Mat3, Point, Robot};

fn rot_z(a: ConstAngle) -> Mat3 {
    let (c, s, o, z) = (a.cos(), a.sin(), Expr::one(), Expr::zero());
    [
        [c.clone(), -&s, z.clone()],
        [s, c, z.clone()],
        [z.clone(), z, o],
    ]
}

fn rot_x(a: ConstAngle) -> Mat3 {
    let (c, s, o, z) = (a.cos(), a.sin(), Expr::one(), Expr::zero());
    [
        [o, z.clone(), z.clone()],
        [z.clone(), c.clone(), -&s],
        [z, s, c],
    ]
}

fn rotation(r: Mat3) -> Frame {
    Frame {
        rotation: r,
        translation: Default::default(),
    }
}

fn translation(x: Expr, z: Expr) -> Frame {
    Frame {
        translation: [x, Expr::zero(), z],
        ..Frame::identity()
    }
}

/// `(before, after)` of a joint: a DH row's (standard `Z(q) · [Rz(θ) Tz(d) Tx(a) Rx(α)]`,
/// modified `[Tx(a) Rx(α)] · Z(q) · [Rz(θ) Tz(d)]`) or the URDF way's own.
fn before_after(j: &mmgen::Joint, dh: DhConvention) -> (Frame, Frame) {
    match &j.geometry {
        Geometry::Dh(row) => {
            let c = |x: &mmgen::Rational| Expr::constant(x.clone());
            let theta_d = rotation(rot_z(row.theta)).then(&translation(Expr::zero(), c(&row.d)));
            let a_alpha = translation(c(&row.a), Expr::zero()).then(&rotation(rot_x(row.alpha)));
            match dh {
                DhConvention::Standard => (Frame::identity(), theta_d.then(&a_alpha)),
                DhConvention::Modified => (a_alpha, theta_d),
            }
        }
        Geometry::Frames { before, after } => (before.clone(), after.clone()),
    }
}

/// Which coordinate axis `v` is, exactly (0, 1, 2), if any.
fn coordinate_axis(v: &[Expr; 3]) -> Option<usize> {
    let one = Some(mmgen::Rational::from(1i64));
    (0..3).find(|&k| {
        (0..3).all(|i| {
            if i == k {
                v[i].as_constant() == one
            } else {
                v[i].is_zero()
            }
        })
    })
}

fn write(robot: &Robot) -> String {
    let angles = robot.constant_angle_values();
    let point = Point {
        angles: &angles,
        ..Point::default()
    };
    let num = |e: &Expr| format!("{:.16e}", e.eval(&point));
    let nums = |v: &[Expr]| v.iter().map(num).collect::<Vec<_>>().join(" ");
    let mut out = format!(
        "# {}: mmgen's kinematic tree (tests/examples/kinematic_tree.rs)\ngravity {}\n",
        robot.name,
        robot
            .gravity
            .iter()
            .map(|g| format!("{:.16e}", g.to_f64()))
            .collect::<Vec<_>>()
            .join(" ")
    );
    // D_(i−1), and the world orientation of F_(i−1) at q = 0.
    let mut d = robot.base.clone();
    let mut world = robot.base.rotation.clone();
    for (i, j) in robot.joints.iter().enumerate() {
        let (before, after) = before_after(j, robot.dh);
        let at_motion = mat_mul(&world, &before.rotation);
        let world_axis = core::array::from_fn(|r| at_motion[r][2].clone());
        let (c, axis) = match coordinate_axis(&world_axis) {
            Some(_) => (transpose(&at_motion), world_axis),
            None => (
                Frame::identity().rotation,
                [Expr::zero(), Expr::zero(), Expr::one()],
            ),
        };
        let placement = d.then(&before).then(&rotation(c.clone()));
        d = rotation(transpose(&c)).then(&after);
        world = mat_mul(&at_motion, &after.rotation);
        let com = d.point(&j.link.com);
        let inertia = mat_mul(
            &mat_mul(&d.rotation, &j.link.inertia),
            &transpose(&d.rotation),
        );
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        out.push_str(&format!(
            "joint {} {kind} {} axis {} rotation {} translation {} mass {:.16e} com {} inertia {}\n",
            j.name,
            i as i64 - 1,
            nums(&axis),
            nums(&placement.rotation.concat()),
            nums(&placement.translation),
            j.link.mass.to_f64(),
            nums(&com),
            nums(&[
                inertia[0][0].clone(),
                inertia[0][1].clone(),
                inertia[0][2].clone(),
                inertia[1][1].clone(),
                inertia[1][2].clone(),
                inertia[2][2].clone(),
            ]),
        ));
    }
    let p = robot.p_matrix();
    // P is unit lower triangular: its inverse by forward substitution, exactly in integers.
    let n = p.len();
    let mut inv: Vec<Vec<i64>> = Vec::with_capacity(n);
    for (row, p_row) in p.iter().enumerate() {
        let r = (0..n)
            .map(|col| {
                let s: i64 = (0..row).map(|k| i64::from(p_row[k]) * inv[k][col]).sum();
                i64::from(row == col) - s
            })
            .collect();
        inv.push(r);
    }
    for (name, m) in [
        (
            "p",
            p.iter()
                .map(|r| r.iter().map(|&x| i64::from(x)).collect())
                .collect::<Vec<Vec<i64>>>(),
        ),
        ("p_inverse", inv),
    ] {
        out.push_str(name);
        out.push('\n');
        for r in m {
            let r: Vec<String> = r.iter().map(i64::to_string).collect();
            out.push_str(&r.join(" "));
            out.push('\n');
        }
    }
    out
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [toml, path] = args.as_slice() else {
        eprintln!("usage: kinematic_tree ROBOT.toml OUT.tree");
        return ExitCode::from(2);
    };
    let robot = match Robot::from_path(std::path::Path::new(toml)) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    if let Err(e) = std::fs::write(path, write(&robot)) {
        eprintln!("error: cannot write {path}: {e}");
        return ExitCode::from(2);
    }
    ExitCode::SUCCESS
}
