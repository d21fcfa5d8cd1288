//! The independent numeric URDF model (`common::urdf_model`) checked on its own: closed-form
//! textbook cases, the energy identities on the UR5 and the Panda, their published
//! Denavit–Hartenberg kinematics, and the lumping of rigidly attached parts by hand.
//!
//! Expected values here are derived by hand or published, never taken from the model.

// Matrix code reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use common::urdf_model::{Body, Motion, PlatformSpec, UrdfModel};
use common::{Rng, assert_close, assert_close_floor};

type V3 = [f64; 3];
type M3 = [[f64; 3]; 3];

const UR5: &str = include_str!("../../robots/urdf/ur5_robot.urdf");
const PANDA: &str = include_str!("../../robots/urdf/panda.urdf");
const G: f64 = 9.81;

// ---------------------------------------------------------------------------------------------
// Small helpers, written out here (not the model's).

fn mul(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                r[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    r
}

fn apply(a: &M3, v: V3) -> V3 {
    let mut r = [0.0; 3];
    for i in 0..3 {
        for k in 0..3 {
            r[i] += a[i][k] * v[k];
        }
    }
    r
}

fn plus(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn transposed(a: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[j][i];
        }
    }
    r
}

fn rx(t: f64) -> M3 {
    let (s, c) = t.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

fn rz(t: f64) -> M3 {
    let (s, c) = t.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// `Rz(y)·Ry(p)·Rx(r)` multiplied out by hand.
fn rpy(r: f64, p: f64, y: f64) -> M3 {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// A homogeneous transform as (rotation, translation).
type Pose = (M3, V3);

fn compose(a: &Pose, b: &Pose) -> Pose {
    (mul(&a.0, &b.0), plus(a.1, apply(&a.0, b.1)))
}

fn rot(r: M3) -> Pose {
    (r, [0.0; 3])
}

fn trans(v: V3) -> Pose {
    ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], v)
}

fn assert_pose(a: &Pose, b: &Pose, tol: f64, what: &str) {
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (a.0[i][j] - b.0[i][j]).abs() <= tol,
                "{what}: R[{i}][{j}] {} vs {}",
                a.0[i][j],
                b.0[i][j]
            );
        }
        assert!(
            (a.1[i] - b.1[i]).abs() <= tol,
            "{what}: p[{i}] {} vs {}",
            a.1[i],
            b.1[i]
        );
    }
}

fn mat_vec(h: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    h.iter()
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

fn quad(h: &[Vec<f64>], v: &[f64]) -> f64 {
    mat_vec(h, v).iter().zip(v).map(|(a, b)| a * b).sum()
}

/// Cholesky `H = L Lᵀ`; `false` when a pivot is not positive.
fn positive_definite(h: &[Vec<f64>]) -> bool {
    let n = h.len();
    let mut l = vec![vec![0.0; n]; n];
    for j in 0..n {
        let d = h[j][j] - (0..j).map(|k| l[j][k] * l[j][k]).sum::<f64>();
        if d <= 0.0 {
            return false;
        }
        l[j][j] = d.sqrt();
        for i in j + 1..n {
            l[i][j] = (h[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>()) / l[j][j];
        }
    }
    true
}

fn shifted(q: &[f64], dir: &[f64], h: f64) -> Vec<f64> {
    q.iter().zip(dir).map(|(a, b)| a + h * b).collect()
}

fn unit(n: usize, k: usize) -> Vec<f64> {
    let mut e = vec![0.0; n];
    e[k] = 1.0;
    e
}

fn flatten(h: &[Vec<f64>]) -> Vec<f64> {
    h.iter().flatten().copied().collect()
}

/// Entrywise within `rel` of the largest entry: the recursion's rounding scales with its
/// largest values (an 80 kg platform sets the rounding of a 0.1 kg·m² entry).
fn close(a: &[f64], b: &[f64], rel: f64, what: &str) {
    let largest = a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs()));
    assert_close_floor(a, b, rel, largest.max(1e-300), what);
}

/// f′(0) of `f` by the fourth-order central difference (−f(2h) + 8f(h) − 8f(−h) + f(−2h))/12h.
fn derivative(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    (-f(2.0 * h) + 8.0 * f(h) - 8.0 * f(-h) + f(-2.0 * h)) / (12.0 * h)
}

fn model(xml: &str, root: &str, tip: &str, platform: PlatformSpec) -> UrdfModel {
    UrdfModel::new(xml, root, tip, platform, [0.0, 0.0, -G], [0.0; 3]).unwrap()
}

// ---------------------------------------------------------------------------------------------
// 1. Closed-form textbook cases.

/// A planar 2R arm in the vertical x–y plane (gravity −y), joints about z; link i has mass
/// m_i, its centre at l_ci along its x axis, inertia I_i about z through the centre (and
/// out-of-plane entries that must not matter).
fn planar_2r(m1: f64, m2: f64, l1: f64, lc1: f64, lc2: f64, i1: f64, i2: f64) -> String {
    format!(
        r#"<robot name="planar2r">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="{lc1:?} 0 0"/>
      <mass value="{m1:?}"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0.003" iyy="0.05" iyz="-0.002" izz="{i1:?}"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="{lc2:?} 0 0" rpy="0 0 0"/>
      <mass value="{m2:?}"/>
      <inertia ixx="0.01" ixy="0" ixz="-0.001" iyy="0.02" iyz="0.0015" izz="{i2:?}"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="link1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="{l1:?} 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>
</robot>"#
    )
}

/// Spong, Hutchinson & Vidyasagar, *Robot Modeling and Control*, §7.4.2 (two-link planar
/// elbow): with angles from the horizontal x axis and gravity −g along y,
/// H₁₁ = m₁l_c1² + m₂(l₁² + l_c2² + 2l₁l_c2 c₂) + I₁ + I₂, H₁₂ = m₂(l_c2² + l₁l_c2 c₂) + I₂,
/// H₂₂ = m₂l_c2² + I₂; with h = −m₂l₁l_c2 s₂, C q̇ = (h(2q̇₁q̇₂ + q̇₂²), −h q̇₁²);
/// g = ((m₁l_c1 + m₂l₁)g c₁ + m₂l_c2 g c₁₂, m₂l_c2 g c₁₂).
#[test]
fn planar_2r_matches_the_textbook_closed_form() {
    let (m1, m2, l1, lc1, lc2, i1, i2, l2) = (1.3, 0.7, 0.5, 0.21, 0.17, 0.031, 0.012, 0.4);
    let xml = planar_2r(m1, m2, l1, lc1, lc2, i1, i2);
    let m = UrdfModel::new(
        &xml,
        "base",
        "link2",
        PlatformSpec::fixed(),
        [0.0, -G, 0.0],
        [l2, 0.0, 0.0],
    )
    .unwrap();
    assert_eq!((m.n(), m.p()), (2, 0));
    assert_eq!(m.joint_names(), ["shoulder", "elbow"]);
    assert_eq!(m.limits(), [None, Some((-2.5, 2.5))]);
    let mut rng = Rng::new(7);
    for _ in 0..200 {
        let q = rng.vector(2, -PI, PI);
        let qd = rng.vector(2, -3.0, 3.0);
        let qdd = rng.vector(2, -5.0, 5.0);
        let (c1, s1) = (q[0].cos(), q[0].sin());
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let c12 = (q[0] + q[1]).cos();
        let s12 = (q[0] + q[1]).sin();
        let h11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let h12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let h22 = m2 * lc2 * lc2 + i2;
        let h = -m2 * l1 * lc2 * s2;
        let c_qd = [
            h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
            -h * qd[0] * qd[0],
        ];
        let g = [
            (m1 * lc1 + m2 * l1) * G * c1 + m2 * lc2 * G * c12,
            m2 * lc2 * G * c12,
        ];
        close(
            &flatten(&m.mass_matrix(&q)),
            &[h11, h12, h12, h22],
            1e-13,
            "H",
        );
        close(&m.coriolis_qd(&q, &qd), &c_qd, 1e-13, "C q̇");
        close(&m.gravity(&q), &g, 1e-13, "g");
        let tau = [
            h11 * qdd[0] + h12 * qdd[1] + c_qd[0] + g[0],
            h12 * qdd[0] + h22 * qdd[1] + c_qd[1] + g[1],
        ];
        close(&m.inverse_dynamics(&q, &qd, &qdd), &tau, 1e-13, "τ");
        let v = m2 * G * (l1 * s1 + lc2 * s12) + m1 * G * lc1 * s1;
        assert!((m.potential_energy(&q) - v).abs() <= 1e-13 * v.abs().max(1.0));
        // The tool point l₂ along link 2.
        let tool = [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, 0.0];
        close(&m.tool_point(&q), &tool, 1e-14, "tool point");
    }
}

/// A cart on a rail (platform motion x only) with a pendulum hinged about the cart's y axis,
/// its centre l below the hinge at θ = 0. The cart's mass M is its own link, a wheel on a
/// continuous joint (held at 0, so rigid with the cart) and the platform's extra body.
/// Lagrange: the pendulum's centre is at (x − l sin θ, ·, −l cos θ) + const, so
/// H = [[M + m, −m l cos θ], [−m l cos θ, m l² + I_yy]], C q̇ = (m l sin θ θ̇², 0),
/// g = (0, m g l sin θ).
#[test]
fn cart_pendulum_matches_lagrange() {
    let (m_cart, m_wheel, m_extra, m, l, iyy) = (12.0, 1.5, 30.0, 2.3, 0.45, 0.07);
    let xml = format!(
        r#"<robot name="cartpole">
  <link name="cart">
    <inertial><origin xyz="0.1 -0.2 0.05" rpy="0.3 0.2 0.1"/><mass value="{m_cart:?}"/>
      <inertia ixx="0.4" ixy="0.01" ixz="0" iyy="0.5" iyz="0" izz="0.6"/></inertial>
  </link>
  <link name="wheel">
    <inertial><mass value="{m_wheel:?}"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="pole">
    <inertial><origin xyz="0 0 -{l:?}"/><mass value="{m:?}"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="{iyy:?}" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="axle" type="continuous">
    <parent link="cart"/><child link="wheel"/>
    <origin xyz="0.3 0.25 -0.1" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="hinge" type="revolute">
    <parent link="cart"/><child link="pole"/>
    <origin xyz="0.1 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>"#
    );
    let platform = PlatformSpec {
        motions: vec![Motion::X],
        mount_xyz: [0.0, 0.0, 0.2],
        mount_rpy: [0.0; 3],
        body: Some(Body::new(
            m_extra,
            [0.5, 0.1, -0.3],
            [1.0, 2.0, 3.0, 0.1, 0.0, 0.0],
        )),
    };
    let m_total = m_cart + m_wheel + m_extra;
    let model = model(&xml, "cart", "pole", platform);
    assert_eq!(model.joint_names(), ["x", "hinge"]);
    assert_eq!(model.limits(), [None, Some((-3.0, 3.0))]);
    let mut rng = Rng::new(11);
    for _ in 0..200 {
        let q = rng.vector(2, -PI, PI);
        let qd = rng.vector(2, -3.0, 3.0);
        let (c, s) = (q[1].cos(), q[1].sin());
        let h = [m_total + m, -m * l * c, -m * l * c, m * l * l + iyy];
        close(&flatten(&model.mass_matrix(&q)), &h, 1e-13, "H");
        close(
            &model.coriolis_qd(&q, &qd),
            &[m * l * s * qd[1] * qd[1], 0.0],
            1e-13,
            "C q̇",
        );
        close(&model.gravity(&q), &[0.0, m * G * l * s], 1e-13, "g");
    }
}

/// A polar (RP) arm in the horizontal plane: a turntable about z (inertia I₁), and along its x
/// axis a slider of mass m₂, inertia I₂ about z, its centre d beyond the slide's origin. With
/// ρ = q₂ + d, T = ½m₂(ρ̇² + ρ²θ̇²) + ½(I₁ + I₂)θ̇², so H = diag(I₁ + I₂ + m₂ρ², m₂),
/// C q̇ = (2m₂ρ ρ̇ θ̇, −m₂ρ θ̇²), and g = 0 under vertical gravity.
#[test]
fn polar_rp_arm_matches_lagrange() {
    let (i1, m2, i2, d) = (0.4, 3.0, 0.05, 0.1);
    let xml = format!(
        r#"<robot name="polar">
  <link name="base"/>
  <link name="turntable"><inertial><mass value="5.0"/>
    <inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="{i1:?}"/></inertial></link>
  <link name="slider"><inertial><origin xyz="{d:?} 0 0"/><mass value="{m2:?}"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="{i2:?}"/></inertial></link>
  <joint name="turn" type="continuous">
    <parent link="base"/><child link="turntable"/><origin xyz="0 0 0.7"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="extend" type="prismatic">
    <parent link="turntable"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="0.1" upper="0.9" effort="100" velocity="1"/>
  </joint>
</robot>"#
    );
    let m = model(&xml, "base", "slider", PlatformSpec::fixed());
    assert_eq!(m.limits(), [None, Some((0.1, 0.9))]);
    let mut rng = Rng::new(13);
    for _ in 0..200 {
        let q = [rng.uniform(-PI, PI), rng.uniform(-1.0, 1.0)];
        let qd = rng.vector(2, -3.0, 3.0);
        let rho = q[1] + d;
        close(
            &flatten(&m.mass_matrix(&q)),
            &[i1 + i2 + m2 * rho * rho, 0.0, 0.0, m2],
            1e-13,
            "H",
        );
        let c_qd = [2.0 * m2 * rho * qd[1] * qd[0], -m2 * rho * qd[0] * qd[0]];
        close(&m.coriolis_qd(&q, &qd), &c_qd, 1e-13, "C q̇");
        close(&m.gravity(&q), &[0.0, 0.0], 1e-13, "g");
    }
    // The same arm tilted (a non-vertical gravity), on a platform: the energy identities hold
    // with the slide moving in a rotating frame.
    let tilted = UrdfModel::new(
        &xml,
        "base",
        "slider",
        PlatformSpec {
            motions: vec![Motion::Y, Motion::Yaw],
            mount_xyz: [0.3, 0.0, 0.2],
            mount_rpy: [0.4, -0.2, 0.0],
            body: Some(Body::new(
                20.0,
                [0.0, 0.1, 0.1],
                [1.0, 1.0, 1.5, 0.0, 0.0, 0.0],
            )),
        },
        [0.3, 0.0, -G],
        [0.0; 3],
    )
    .unwrap();
    check_properties(&tilted, 14, "tilted RP");
}

/// A platform alone (x, y, yaw; no arm joint, tip = root): one body of mass m, centre (a, b, h)
/// in the platform frame, inertia I_zz about its centre. With u = a sin ψ + b cos ψ and
/// w = a cos ψ − b sin ψ the centre moves at (ẋ − u ψ̇, ẏ + w ψ̇), so
/// H = [[m, 0, −m u], [0, m, m w], [−m u, m w, m(a² + b²) + I_zz]],
/// C q̇ = (−m w ψ̇², −m u ψ̇², 0), and under a tilted gravity γ, g = −m(γx, γy, −γx u + γy w).
/// The root link has no <inertial>: massless.
#[test]
fn platform_body_matches_lagrange() {
    let (mass, a, b, h, izz) = (80.0, 0.3, -0.2, 0.4, 6.0);
    let xml = r#"<robot name="base"><link name="chassis"/></robot>"#;
    let platform = PlatformSpec {
        motions: vec![Motion::X, Motion::Y, Motion::Yaw],
        mount_xyz: [1.0, 2.0, 3.0],
        mount_rpy: [0.1, 0.2, 0.3],
        body: Some(Body::new(mass, [a, b, h], [4.0, 5.0, izz, 0.2, -0.3, 0.1])),
    };
    let gamma = [0.5, -0.3, -G];
    let m = UrdfModel::new(xml, "chassis", "chassis", platform, gamma, [0.0; 3]).unwrap();
    assert_eq!(m.joint_names(), ["x", "y", "yaw"]);
    assert_eq!(m.limits(), [None, None, None]);
    let mut rng = Rng::new(5);
    for _ in 0..200 {
        let q = rng.vector(3, -PI, PI);
        let qd = rng.vector(3, -3.0, 3.0);
        let (c, s) = (q[2].cos(), q[2].sin());
        let (u, w) = (a * s + b * c, a * c - b * s);
        let hm = [
            mass,
            0.0,
            -mass * u,
            0.0,
            mass,
            mass * w,
            -mass * u,
            mass * w,
            mass * (a * a + b * b) + izz,
        ];
        close(&flatten(&m.mass_matrix(&q)), &hm, 1e-13, "H");
        let psi2 = qd[2] * qd[2];
        let c_qd = [-mass * w * psi2, -mass * u * psi2, 0.0];
        close(&m.coriolis_qd(&q, &qd), &c_qd, 1e-13, "C q̇");
        let g = [
            -mass * gamma[0],
            -mass * gamma[1],
            -mass * (-gamma[0] * u + gamma[1] * w),
        ];
        close(&m.gravity(&q), &g, 1e-13, "g");
        // The root (tip) frame: platform · mount.
        let platform = compose(&trans([q[0], q[1], 0.0]), &rot(rz(q[2])));
        let expected = compose(&platform, &(rpy(0.1, 0.2, 0.3), [1.0, 2.0, 3.0]));
        let got = (m.tool_rotation(&q), m.tool_point(&q));
        assert_pose(&got, &expected, 1e-14, "root frame");
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Properties of the real robots.

fn ur5_on_platform() -> UrdfModel {
    let platform = PlatformSpec {
        motions: vec![Motion::X, Motion::Y, Motion::Yaw],
        mount_xyz: [0.12, -0.05, 0.45],
        mount_rpy: [0.0, 0.0, 0.3],
        body: Some(Body::new(
            60.0,
            [0.02, 0.01, 0.2],
            [3.1, 3.4, 4.2, 0.05, -0.02, 0.01],
        )),
    };
    UrdfModel::new(
        UR5,
        "world",
        "tool0",
        platform,
        [0.0, 0.0, -G],
        [0.0, 0.0, 0.1],
    )
    .unwrap()
}

fn panda_on_platform() -> UrdfModel {
    let platform = PlatformSpec {
        motions: vec![Motion::X, Motion::Y, Motion::Yaw],
        mount_xyz: [0.2, 0.0, 0.6],
        mount_rpy: [0.05, -0.03, 1.0],
        body: Some(Body::new(
            45.0,
            [-0.05, 0.02, 0.25],
            [2.0, 2.5, 3.0, 0.0, 0.1, 0.0],
        )),
    };
    UrdfModel::new(
        PANDA,
        "panda_link0",
        "panda_link8",
        platform,
        [0.0, 0.0, -G],
        [0.0, 0.0, 0.1034],
    )
    .unwrap()
}

/// H symmetric positive definite; ½ q̇ᵀHq̇ the kinetic energy (by Jacobians, and by finite
/// differences of the body frames); C q̇ = Ḣq̇ − ½ ∂(q̇ᵀHq̇)/∂q and g = ∂V/∂q by central
/// differences; τ = H q̈ + C q̇ + g.
fn check_properties(m: &UrdfModel, seed: u64, what: &str) {
    let n = m.n();
    let bodies = m.bodies();
    let mut rng = Rng::new(seed);
    // Fourth-order central differences: truncation ~ε⁴·f⁽⁵⁾/30, rounding ~1e-16·|f|/ε, both
    // ~1e-11 relative at ε = 1e-3.
    let eps = 1e-3;
    for _ in 0..200 {
        let q = rng.vector(n, -PI, PI);
        let qd = rng.vector(n, -2.0, 2.0);
        let qdd = rng.vector(n, -4.0, 4.0);
        let h = m.mass_matrix(&q);
        let h_max = flatten(&h).iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for i in 0..n {
            for j in 0..n {
                assert!(
                    (h[i][j] - h[j][i]).abs() <= 1e-13 * h_max,
                    "{what}: H[{i}][{j}] {} vs H[{j}][{i}] {}",
                    h[i][j],
                    h[j][i]
                );
            }
        }
        assert!(positive_definite(&h), "{what}: H not positive definite");

        let t = 0.5 * quad(&h, &qd);
        let t_jacobian = m.kinetic_energy(&q, &qd);
        assert!(
            (t - t_jacobian).abs() <= 1e-12 * t,
            "{what}: ½q̇ᵀHq̇ {t} vs T {t_jacobian}"
        );
        // T from the motion of the frames alone: v_c and ω = vee(Ṙ Rᵀ), differentiating along
        // q + s q̇ at s = 0.
        let along = |s: f64| shifted(&q, &qd, s);
        let mut t_frames = 0.0;
        for (i, b) in bodies.iter().enumerate() {
            let r = m.body_frame(&q, i).0;
            let centre = |s: f64, k: usize| {
                let (r, o) = m.body_frame(&along(s), i);
                plus(o, apply(&r, b.com))[k]
            };
            let v: Vec<f64> = (0..3).map(|k| derivative(|s| centre(s, k), eps)).collect();
            let mut rdot = [[0.0; 3]; 3];
            for x in 0..3 {
                for y in 0..3 {
                    rdot[x][y] = derivative(|s| m.body_frame(&along(s), i).0[x][y], eps);
                }
            }
            let omega = mul(&rdot, &transposed(&r));
            let w = [omega[2][1], omega[0][2], omega[1][0]];
            let inertia = mul(&mul(&r, &b.inertia), &transposed(&r));
            let iw = apply(&inertia, w);
            t_frames += 0.5 * b.mass * v.iter().map(|x| x * x).sum::<f64>()
                + 0.5 * (0..3).map(|k| w[k] * iw[k]).sum::<f64>();
        }
        assert!(
            (t - t_frames).abs() <= 1e-9 * t,
            "{what}: ½q̇ᵀHq̇ {t} vs T from frames {t_frames}"
        );

        // Ḣ q̇ − ½ ∂(q̇ᵀHq̇)/∂q.
        let expected: Vec<f64> = (0..n)
            .map(|k| {
                let hdot_qd = derivative(|s| mat_vec(&m.mass_matrix(&along(s)), &qd)[k], eps);
                let e = unit(n, k);
                let dk = derivative(|s| quad(&m.mass_matrix(&shifted(&q, &e, s)), &qd), eps);
                hdot_qd - 0.5 * dk
            })
            .collect();
        let c_qd = m.coriolis_qd(&q, &qd);
        assert_close(&c_qd, &expected, 1e-7, &format!("{what}: C q̇"));

        let g = m.gravity(&q);
        let dv: Vec<f64> = (0..n)
            .map(|k| {
                let e = unit(n, k);
                derivative(|s| m.potential_energy(&shifted(&q, &e, s)), eps)
            })
            .collect();
        assert_close(&g, &dv, 1e-8, &format!("{what}: g"));

        let tau: Vec<f64> = mat_vec(&h, &qdd)
            .iter()
            .zip(&c_qd)
            .zip(&g)
            .map(|((a, b), c)| a + b + c)
            .collect();
        close(
            &m.inverse_dynamics(&q, &qd, &qdd),
            &tau,
            1e-12,
            &format!("{what}: τ"),
        );
    }
}

#[test]
fn ur5_on_a_platform_has_consistent_dynamics() {
    let m = ur5_on_platform();
    assert_eq!(
        m.joint_names(),
        [
            "x",
            "y",
            "yaw",
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    // The limits as written: 12-digit π and 2π, not the f64 constants.
    let text = |t: &str| t.parse::<f64>().unwrap();
    let lims = m.limits();
    assert_eq!(lims[..3], [None, None, None]);
    let pi_12 = text("3.14159265359");
    assert_eq!(lims[5], Some((-pi_12, pi_12)));
    let two_pi_12 = text("6.28318530718");
    assert_eq!(lims[8], Some((-two_pi_12, two_pi_12)));
    // Masses: the platform carries base_link (4.0), the massless `base` and `world`, and the
    // extra 60 kg; ee_link and tool0 (massless) ride on wrist_3_link.
    let masses: Vec<f64> = m.bodies().iter().map(|b| b.mass).collect();
    assert_eq!(
        masses,
        [0.0, 0.0, 64.0, 3.7, 8.393, 2.275, 1.219, 1.219, 0.1879]
    );
    check_properties(&m, 1, "UR5");
}

#[test]
fn panda_on_a_platform_has_consistent_dynamics() {
    let m = panda_on_platform();
    let names = m.joint_names();
    assert_eq!(names.len(), 10);
    assert_eq!(
        names[3..],
        [
            "panda_joint1",
            "panda_joint2",
            "panda_joint3",
            "panda_joint4",
            "panda_joint5",
            "panda_joint6",
            "panda_joint7"
        ]
    );
    assert_eq!(m.limits()[6], Some((-3.0718, -0.0698)));
    let masses: Vec<f64> = m.bodies().iter().map(|b| b.mass).collect();
    // panda_link7 carries panda_link8, the hand (0.73) and both fingers (0.015 each), which
    // hang off the path on prismatic joints held at 0.
    let link7 = 0.735522 + 0.73 + 0.015 + 0.015;
    assert!((masses[9] - link7).abs() < 1e-15, "{}", masses[9]);
    assert_eq!(masses[2], 45.0 + 0.629769);
    check_properties(&m, 2, "Panda");
}

/// The Panda fixed at the world origin, a 7-DoF arm alone, and a platform with only some
/// motions (x and yaw).
#[test]
fn panda_fixed_and_on_a_partial_platform_have_consistent_dynamics() {
    let fixed = model(PANDA, "panda_link0", "panda_link8", PlatformSpec::fixed());
    assert_eq!((fixed.n(), fixed.p()), (7, 0));
    check_properties(&fixed, 3, "Panda fixed");
    let partial = model(
        PANDA,
        "panda_link0",
        "panda_link8",
        PlatformSpec {
            motions: vec![Motion::X, Motion::Yaw],
            mount_xyz: [0.0, 0.1, 0.3],
            mount_rpy: [0.0; 3],
            body: None,
        },
    );
    assert_eq!(partial.joint_names()[..3], ["x", "yaw", "panda_joint1"]);
    check_properties(&partial, 4, "Panda on x, yaw");
}

// ---------------------------------------------------------------------------------------------
// 3. Published kinematics.

/// Standard DH (Denavit–Hartenberg 1955): Rz(θ) Tz(d) Tx(a) Rx(α).
fn dh_standard(theta: f64, d: f64, a: f64, alpha: f64) -> Pose {
    let p = compose(&rot(rz(theta)), &trans([a, 0.0, d]));
    compose(&p, &rot(rx(alpha)))
}

/// Modified DH (Craig): Rx(α) Tx(a) Rz(θ) Tz(d).
fn dh_modified(a: f64, alpha: f64, theta: f64, d: f64) -> Pose {
    let p = compose(&rot(rx(alpha)), &trans([a, 0.0, 0.0]));
    compose(&compose(&p, &rot(rz(theta))), &trans([0.0, 0.0, d]))
}

/// Universal Robots' published standard DH of the UR5 (θᵢ = qᵢ, no offsets):
/// d = (0.089159, 0, 0, 0.10915, 0.09465, 0.0823), a = (0, −0.425, −0.39225, 0, 0, 0),
/// α = (π/2, 0, 0, π/2, −π/2, 0).
fn ur5_dh(q: &[f64]) -> Pose {
    let d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    let a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    (0..6).fold(trans([0.0; 3]), |t, i| {
        compose(&t, &dh_standard(q[i], d[i], a[i], alpha[i]))
    })
}

/// The UR5's `tool0` is the published DH chain between two constant transforms, derived by
/// hand from the URDF at q = 0:
///
/// * base: `base_link ← DH frame 0` is Rz(π). The URDF says so itself: its link `base` ("ROS
///   base_link to UR 'Base' Coordinates transform") is base_link · Rz(−π) (rpy 0 0 −π). Check:
///   at q = 0 the URDF puts the elbow at +0.425 along base_link x (upper_arm_link is
///   Ry(π/2)-rotated, so its z = +x), where the DH puts it at a₂ = −0.425 along DH x.
/// * tip: `DH frame 6 ← tool0` is the identity ("frame coincident with all-zeros TCP on UR
///   controller"). Check at q = 0: the URDF's rotations are Ry(π/2)·Ry(π/2)·Rx(−π/2) =
///   Ry(π)·Rx(−π/2), the DH's Rx(π/2)·Rx(π/2)·Rx(−π/2) = Rx(π/2), and
///   Rz(π)·Rx(π/2) = Ry(π)·Rx(−π/2) (Rz(π)Rx(π) = Ry(π)); the URDF's origin sum is
///   (0.425 + 0.39225, 0.13585 − 0.1197 + 0.093 + 0.0823, 0.089159 − 0.09465), the DH's
///   (a₂ + a₃, −d₄ − d₆, d₁ − d₅), equal after Rz(π) flips x and y.
///
/// The joint axes agree in sign (shoulder_lift: +y of base_link = −y of DH frame 0 = z₁).
/// With the platform, world ← tool0 = Trans(x, y, 0)·Rz(yaw)·mount·Rz(π)·DH(q)·(tool offset).
///
/// Tolerance 1e-10: the URDF writes π/2 as 1.57079632679 (4.9e-12 short) and π as
/// 3.14159265359 (2.1e-12 long); five such angles on a chain of ≈ 1 m move entries by
/// ≲ 3e-11.
#[test]
fn ur5_tool0_is_the_published_dh_chain() {
    let m = ur5_on_platform();
    let mount = (rpy(0.0, 0.0, 0.3), [0.12, -0.05, 0.45]);
    let mut rng = Rng::new(21);
    for k in 0..200 {
        let mut q = rng.vector(9, -PI, PI);
        if k == 0 {
            q = vec![0.0; 9];
        }
        let platform = compose(&trans([q[0], q[1], 0.0]), &rot(rz(q[2])));
        let base = compose(&compose(&platform, &mount), &rot(rz(PI)));
        let expected = compose(&base, &ur5_dh(&q[3..]));
        let tool_point = plus(expected.1, apply(&expected.0, [0.0, 0.0, 0.1]));
        let got = (m.tool_rotation(&q), m.tool_point(&q));
        assert_pose(&got, &(expected.0, tool_point), 1e-10, "UR5 tool0");
        // The arm alone, without the platform or the tool offset.
        let alone = UrdfModel::new(
            UR5,
            "world",
            "tool0",
            PlatformSpec::fixed(),
            [0.0, 0.0, -G],
            [0.0; 3],
        )
        .unwrap();
        let dh = compose(&rot(rz(PI)), &ur5_dh(&q[3..]));
        let got = (alone.tool_rotation(&q[3..]), alone.tool_point(&q[3..]));
        assert_pose(&got, &dh, 1e-10, "UR5 fixed");
    }
}

/// Franka's published modified DH of the Panda (θᵢ = qᵢ):
/// a = (0, 0, 0, 0.0825, −0.0825, 0, 0.088), d = (0.333, 0, 0.316, 0, 0.384, 0, 0),
/// α = (0, −π/2, π/2, π/2, −π/2, π/2, π/2), then the flange: d = 0.107.
///
/// `panda_link0 ← panda_link8` is exactly this chain: base and tip transforms are both the
/// identity. By hand, each URDF joint origin is Trans(xyz)·Rx(roll) and equals the DH row's
/// Rx(α)·Tx(a)·Tz(d) (Tz(d) commutes with Rz(θ)): e.g. joint 3, Trans(0, −0.316, 0)·Rx(π/2) =
/// Rx(π/2)·Tz(0.316), since Rx(π/2) z = −y; joint 5, Trans(−0.0825, 0.384, 0)·Rx(−π/2) =
/// Rx(−π/2)·Tx(−0.0825)·Tz(0.384), since Rx(−π/2) z = +y. panda_joint8 is Tz(0.107).
///
/// Tolerance 1e-12: this URDF writes π/2 as 1.5707963267948966, the f64 nearest π/2 (the
/// value of `FRAC_PI_2`), so only rounding separates the two products.
#[test]
fn panda_link8_is_the_published_dh_chain() {
    let m = model(PANDA, "panda_link0", "panda_link8", PlatformSpec::fixed());
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let alpha = [
        0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2,
    ];
    let mut rng = Rng::new(22);
    for _ in 0..200 {
        let q = rng.vector(7, -PI, PI);
        let mut t = trans([0.0; 3]);
        for i in 0..7 {
            t = compose(&t, &dh_modified(a[i], alpha[i], q[i], d[i]));
            // Each link frame is DH frame i.
            let link = m.link_frame(&q, i);
            assert_pose(&link, &t, 1e-12, &format!("panda_link{}", i + 1));
        }
        let flange = compose(&t, &trans([0.0, 0.0, 0.107]));
        let got = (m.tool_rotation(&q), m.tool_point(&q));
        assert_pose(&got, &flange, 1e-12, "panda_link8");
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Lumping, defaults, errors.

/// An arm link with a fixed child at rpy (0.3, 0.649, −1.1), both with rotated inertial frames.
const WELDED: &str = r#"<robot name="welded">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.1 -0.02 0.05" rpy="0.2 -0.1 0.7"/>
      <mass value="2.0"/>
      <inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.025" iyz="0.0015" izz="0.02"/>
    </inertial>
  </link>
  <link name="gadget">
    <inertial>
      <origin xyz="0.03 0.04 -0.01" rpy="-0.4 0.25 1.3"/>
      <mass value="0.8"/>
      <inertia ixx="0.004" ixy="-0.0003" ixz="0.0002" iyy="0.006" iyz="0.0001" izz="0.005"/>
    </inertial>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5" rpy="0 0.4 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="weld" type="fixed">
    <parent link="arm"/><child link="gadget"/>
    <origin xyz="0.2 0.05 -0.07" rpy="0.3 0.649 -1.1"/>
  </joint>
</robot>"#;

/// `R I Rᵀ` for a tensor given as (ixx, ixy, ixz, iyy, iyz, izz) in axes rotated by R.
fn tensor_in(r: &M3, [ixx, ixy, ixz, iyy, iyz, izz]: [f64; 6]) -> M3 {
    let i = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
    mul(&mul(r, &i), &transposed(r))
}

/// The two inertials of `WELDED` as one body in `arm`'s frame, by hand.
fn welded_by_hand() -> Body {
    // arm: centre and tensor straight from its inertial frame.
    let (m_a, c_a) = (2.0, [0.1, -0.02, 0.05]);
    let i_a = tensor_in(
        &rpy(0.2, -0.1, 0.7),
        [0.03, 0.001, -0.002, 0.025, 0.0015, 0.02],
    );
    // gadget: its frame in arm's is (R_w, p_w); its centre p_w + R_w c, its tensor rotated by
    // R_w·R_inertial.
    let r_w = rpy(0.3, 0.649, -1.1);
    let m_g = 0.8;
    let c_g = plus([0.2, 0.05, -0.07], apply(&r_w, [0.03, 0.04, -0.01]));
    let i_g = tensor_in(
        &mul(&r_w, &rpy(-0.4, 0.25, 1.3)),
        [0.004, -0.0003, 0.0002, 0.006, 0.0001, 0.005],
    );
    let m = m_a + m_g;
    let c: Vec<f64> = (0..3).map(|k| (m_a * c_a[k] + m_g * c_g[k]) / m).collect();
    // Parallel-axis theorem, entry by entry: about the common centre, a part of mass mₖ at
    // offset d adds mₖ(d_y² + d_z²) to I_xx, −mₖ d_x d_y to I_xy, and so on.
    let mut inertia = [[0.0; 3]; 3];
    for (mk, ck, ik) in [(m_a, c_a, i_a), (m_g, c_g, i_g)] {
        let [dx, dy, dz] = [ck[0] - c[0], ck[1] - c[1], ck[2] - c[2]];
        let shift = [
            [dy * dy + dz * dz, -dx * dy, -dx * dz],
            [-dx * dy, dx * dx + dz * dz, -dy * dz],
            [-dx * dz, -dy * dz, dx * dx + dy * dy],
        ];
        for i in 0..3 {
            for j in 0..3 {
                inertia[i][j] += ik[i][j] + mk * shift[i][j];
            }
        }
    }
    Body {
        mass: m,
        com: [c[0], c[1], c[2]],
        inertia,
    }
}

#[test]
fn a_fixed_child_at_an_odd_angle_is_lumped_by_the_parallel_axis_theorem() {
    let expected = welded_by_hand();
    for tip in ["arm", "gadget"] {
        let m = model(WELDED, "base", tip, PlatformSpec::fixed());
        assert_eq!(m.joint_names(), ["hinge"]);
        let body = m.bodies()[0];
        assert!((body.mass - expected.mass).abs() < 1e-15);
        close(&body.com, &expected.com, 1e-14, "centre of mass");
        close(
            &body.inertia.concat(),
            &expected.inertia.concat(),
            1e-13,
            "inertia",
        );
        if tip == "gadget" {
            // The tip frame: arm's frame · weld.
            let q = [0.37];
            let arm = m.link_frame(&q, 0);
            let weld = (rpy(0.3, 0.649, -1.1), [0.2, 0.05, -0.07]);
            let got = (m.tool_rotation(&q), m.tool_point(&q));
            assert_pose(&got, &compose(&arm, &weld), 1e-15, "gadget frame");
        }
    }
    // The dynamics equals that of one link holding the hand-lumped body (rpy 0), written
    // with round-trip decimals.
    let (c, i) = (expected.com, expected.inertia);
    let single = format!(
        r#"<robot name="single">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="{:?} {:?} {:?}"/>
      <mass value="{:?}"/>
      <inertia ixx="{:?}" ixy="{:?}" ixz="{:?}" iyy="{:?}" iyz="{:?}" izz="{:?}"/>
    </inertial>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5" rpy="0 0.4 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>"#,
        c[0], c[1], c[2], expected.mass, i[0][0], i[0][1], i[0][2], i[1][1], i[1][2], i[2][2]
    );
    let platform = || PlatformSpec {
        motions: vec![Motion::X, Motion::Y, Motion::Yaw],
        mount_xyz: [0.0; 3],
        mount_rpy: [0.2, 0.0, 0.0],
        body: None,
    };
    let (lumped, one) = (
        model(WELDED, "base", "gadget", platform()),
        model(&single, "base", "arm", platform()),
    );
    let mut rng = Rng::new(31);
    for _ in 0..50 {
        let (q, qd, qdd) = (
            rng.vector(4, -2.0, 2.0),
            rng.vector(4, -2.0, 2.0),
            rng.vector(4, -2.0, 2.0),
        );
        close(
            &lumped.inverse_dynamics(&q, &qd, &qdd),
            &one.inverse_dynamics(&q, &qd, &qdd),
            1e-13,
            "τ",
        );
    }
}

/// A pendulum about x whose <axis> is missing, and whose link has no <inertial> behind a
/// massive one.
#[test]
fn a_missing_axis_is_x_and_a_missing_inertial_is_massless() {
    let robot = |axis: &str| {
        format!(
            r#"<robot name="defaults">
  <link name="base"/>
  <link name="bob"><inertial><mass value="1.5"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="ghost"/>
  <joint name="swing" type="continuous">
    <parent link="base"/><child link="bob"/><origin rpy="0 0 0"/>{axis}
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="bob"/><child link="ghost"/><origin xyz="0 0.3 0"/><axis xyz="0 0 2"/>
    <limit lower="0" upper="0.2" effort="1" velocity="1"/>
  </joint>
</robot>"#
        )
    };
    let missing = model(&robot(""), "base", "ghost", PlatformSpec::fixed());
    let written = model(
        &robot(r#"<axis xyz="1 0 0"/>"#),
        "base",
        "ghost",
        PlatformSpec::fixed(),
    );
    let no_xyz = model(&robot("<axis/>"), "base", "ghost", PlatformSpec::fixed());
    assert_eq!(missing.limits(), [None, Some((0.0, 0.2))]);
    assert_eq!(missing.bodies()[1], Body::MASSLESS);
    let mut rng = Rng::new(41);
    for _ in 0..50 {
        let q = rng.vector(2, -2.0, 2.0);
        // About x, the ghost's origin (0, 0.3, s) sweeps the y–z plane: (0, 0.3c − s·sinθ,
        // 0.3 sinθ + s c) with the prismatic axis normalised from (0, 0, 2).
        let (c, s) = (q[0].cos(), q[0].sin());
        let expected = [0.0, 0.3 * c - q[1] * s, 0.3 * s + q[1] * c];
        for m in [&missing, &written, &no_xyz] {
            close(&m.tool_point(&q), &expected, 1e-15, "ghost origin");
        }
        // The bob sits on the axis: no gravity torque; the ghost is massless: no force.
        assert_close_abs(&missing.gravity(&q), &[0.0, 0.0], 1e-15, "g");
        // H: 0.1 about x for the bob, nothing for the ghost.
        assert_close_abs(
            &flatten(&missing.mass_matrix(&q)),
            &[0.1, 0.0, 0.0, 0.0],
            1e-15,
            "H",
        );
    }
}

fn assert_close_abs(a: &[f64], b: &[f64], tol: f64, what: &str) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol, "{what}[{i}]: {x} vs {y}");
    }
}

#[test]
fn unsupported_joints_and_bad_chains_are_errors() {
    let two = |kind: &str| {
        format!(
            r#"<robot name="r"><link name="a"/><link name="b"/>
  <joint name="j" type="{kind}"><parent link="a"/><child link="b"/></joint></robot>"#
        )
    };
    let new = |xml: &str, root: &str, tip: &str, motions: Vec<Motion>| {
        UrdfModel::new(
            xml,
            root,
            tip,
            PlatformSpec {
                motions,
                ..PlatformSpec::fixed()
            },
            [0.0, 0.0, -G],
            [0.0; 3],
        )
    };
    for kind in ["floating", "planar", "spherical"] {
        let err = new(&two(kind), "a", "b", vec![]).unwrap_err();
        assert!(err.contains(kind), "{err}");
    }
    for kind in ["revolute", "continuous", "prismatic", "fixed"] {
        assert!(new(&two(kind), "a", "b", vec![]).is_ok(), "{kind}");
    }
    // The tip must lie below the root, and exist; motions in the order x, y, yaw, once each.
    assert!(new(&two("revolute"), "b", "a", vec![]).is_err());
    assert!(new(&two("revolute"), "a", "c", vec![]).is_err());
    assert!(new(&two("revolute"), "a", "b", vec![Motion::Yaw, Motion::X]).is_err());
    assert!(new(&two("revolute"), "a", "b", vec![Motion::X, Motion::X]).is_err());
    let bad_number = r#"<robot name="r"><link name="a"/><link name="b"/>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/>
  <origin xyz="0 0 1e"/></joint></robot>"#;
    assert!(new(bad_number, "a", "b", vec![]).is_err());
    let zero_axis = r#"<robot name="r"><link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
  <axis xyz="0 0 0"/></joint></robot>"#;
    assert!(new(zero_axis, "a", "b", vec![]).is_err());
}

/// Links above the root are not part of the model; the UR5 from base_link is the UR5 from
/// world (the massless `world` joined by an identity).
#[test]
fn links_above_the_root_are_left_out() {
    let spec = || PlatformSpec {
        motions: vec![Motion::Yaw],
        ..PlatformSpec::fixed()
    };
    let (from_world, from_base) = (
        model(UR5, "world", "tool0", spec()),
        model(UR5, "base_link", "tool0", spec()),
    );
    assert_eq!(from_world.bodies(), from_base.bodies());
    let panda = model(PANDA, "panda_link1", "panda_link8", PlatformSpec::fixed());
    assert_eq!(panda.n(), 6);
    assert_eq!(panda.joint_names()[0], "panda_joint2");
    let total: f64 = panda.bodies().iter().map(|b| b.mass).sum();
    // panda_link0 (0.629769) and panda_link1 (4.970684, fixed in the world) are not moved.
    let moved = 0.646926 + 3.228604 + 3.587895 + 1.225946 + 1.666555 + 0.735522 + 0.73 + 0.03;
    assert!((total - moved).abs() < 1e-12, "{total} vs {moved}");
}
