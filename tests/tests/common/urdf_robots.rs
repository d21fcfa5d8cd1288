//! The independent numeric models of the robots of `robots/` whose chain comes from a URDF:
//! each is [`UrdfModel`] of the URDF text with the platform, mount and gravity of the robot's
//! TOML written out here by hand (no mmgen code), shared by the checks of the emitted crates.

use super::urdf_model::{Body, Motion, PlatformSpec, UrdfModel};

/// `robots/urdf/ur5_robot.urdf`, as written.
pub const UR5: &str = include_str!("../../../robots/urdf/ur5_robot.urdf");
/// The perturbed UR5 of `robots/ur5_ridgeback_perturbed.toml`.
pub const UR5_PERTURBED: &str = include_str!("../../../robots/urdf/ur5_robot_perturbed.urdf");

/// The platform of `robots/ur5_ridgeback.toml`: x, y, yaw; `world` mounted at (0, 0, 0.32) in
/// the platform frame; a 135 kg box 0.96 × 0.79 × 0.32 m with its centre at (0, 0, 0.16) in
/// the platform frame (on the floor, as the TOML writes it) and the TOML's box inertias m(b² + c²)/12 about
/// it, worked by hand:
/// xx = 135·(0.79² + 0.32²)/12 = 135·(0.6241 + 0.1024)/12 = 135·0.7265/12 = 8.173125,
/// yy = 135·(0.96² + 0.32²)/12 = 135·(0.9216 + 0.1024)/12 = 135·1.024/12 = 11.52,
/// zz = 135·(0.96² + 0.79²)/12 = 135·(0.9216 + 0.6241)/12 = 135·1.5457/12 = 17.389125.
pub fn ur5_ridgeback_platform() -> PlatformSpec {
    PlatformSpec {
        motions: vec![Motion::X, Motion::Y, Motion::Yaw],
        mount_xyz: [0.0, 0.0, 0.32],
        mount_rpy: [0.0; 3],
        body: Some(Body::new(
            135.0,
            [0.0, 0.0, 0.16],
            [8.173125, 11.52, 17.389125, 0.0, 0.0, 0.0],
        )),
    }
}

/// The numeric model of `robots/ur5_ridgeback.toml` from `urdf` (the UR5's, or a variant):
/// chain `world` → `tool0`, gravity (0, 0, −9.81), the tool point at tool0's origin.
pub fn ur5_ridgeback_model(urdf: &str) -> UrdfModel {
    UrdfModel::new(
        urdf,
        "world",
        "tool0",
        ur5_ridgeback_platform(),
        [0.0, 0.0, -9.81],
        [0.0; 3],
    )
    .unwrap()
}

/// The URDF with its 12-digit quarter turns `1.57079632679` written as the f64 nearest π/2,
/// the value mmgen's exact quarter turn takes (see the module documentation of
/// `tests/urdf_robots.rs`). The 12-digit π `3.14159265359` stays: it turns only the massless
/// `base` link, off the chain, and appears in position limits, which are compared as written.
pub fn exact_quarter_turns(urdf: &str) -> String {
    let exact = urdf.replace("1.57079632679", "1.5707963267948966");
    assert_ne!(exact, urdf, "the URDF has 12-digit quarter turns");
    exact
}

/// `robots/urdf/panda.urdf`, as written.
pub const PANDA: &str = include_str!("../../../robots/urdf/panda.urdf");

/// The platform of `robots/panda_mobile.toml`: x, y, yaw; `panda_link0` mounted at
/// (0, 0, 0.4); an 80 kg box 0.6 × 0.6 × 0.4 m with its centre at (0, 0, 0.2) and the TOML's
/// box inertias m(b² + c²)/12, worked by hand: xx = yy = 80·(0.36 + 0.16)/12 = 80·0.52/12 =
/// 3.4666…, zz = 80·(0.36 + 0.36)/12 = 80·0.72/12 = 4.8.
pub fn panda_mobile_platform() -> PlatformSpec {
    PlatformSpec {
        motions: vec![Motion::X, Motion::Y, Motion::Yaw],
        mount_xyz: [0.0, 0.0, 0.4],
        mount_rpy: [0.0; 3],
        body: Some(Body::new(
            80.0,
            [0.0, 0.0, 0.2],
            [80.0 * 0.52 / 12.0, 80.0 * 0.52 / 12.0, 4.8, 0.0, 0.0, 0.0],
        )),
    }
}

/// The numeric model of `robots/panda_mobile.toml`: chain `panda_link0` → `panda_link8` of the
/// Panda URDF as written, gravity (0, 0, −9.81), the tool point at panda_link8's origin.
pub fn panda_mobile_model() -> UrdfModel {
    UrdfModel::new(
        PANDA,
        "panda_link0",
        "panda_link8",
        panda_mobile_platform(),
        [0.0, 0.0, -9.81],
        [0.0; 3],
    )
    .unwrap()
}

/// The platform of `robots/ur5_differential.toml` (and of the test description
/// `ur5_differential_offset.toml`, whose drive differs only in its axle, which the joint-space
/// model does not see): x, y, yaw; `world` mounted at (0.2, 0, 0.32); a 50 kg box
/// 0.99 × 0.67 × 0.25 m with its centre at (0, 0, 0.2) and the TOML's box inertias
/// m(b² + c²)/12, worked by hand: xx = 50·(0.4489 + 0.0625)/12 = 50·0.5114/12 = 2.130833…,
/// yy = 50·(0.9801 + 0.0625)/12 = 50·1.0426/12 = 4.344166…, zz = 50·(0.9801 + 0.4489)/12 =
/// 50·1.429/12 = 5.954166….
pub fn ur5_differential_platform() -> PlatformSpec {
    PlatformSpec {
        motions: vec![Motion::X, Motion::Y, Motion::Yaw],
        mount_xyz: [0.2, 0.0, 0.32],
        mount_rpy: [0.0; 3],
        body: Some(Body::new(
            50.0,
            [0.0, 0.0, 0.2],
            [
                50.0 * 0.5114 / 12.0,
                50.0 * 1.0426 / 12.0,
                50.0 * 1.429 / 12.0,
                0.0,
                0.0,
                0.0,
            ],
        )),
    }
}

/// The numeric model of `robots/ur5_differential.toml` in its joint coordinates (x, y, yaw and
/// the arm), from `urdf`: chain `world` → `tool0`, gravity (0, 0, −9.81), the tool point at
/// tool0's origin.
pub fn ur5_differential_model(urdf: &str) -> UrdfModel {
    UrdfModel::new(
        urdf,
        "world",
        "tool0",
        ur5_differential_platform(),
        [0.0, 0.0, -9.81],
        [0.0; 3],
    )
    .unwrap()
}
