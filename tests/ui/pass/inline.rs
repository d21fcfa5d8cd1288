// A user crate with an inline description: a slide carrying one link.
mmgen_runtime::mobile_manipulator!(
    toml = r#"
name = "slide_arm"
[platform]
dof = 1
[arm]
convention = "relative"
[task]
kind = "planar"
[[joint]]
type = "prismatic"
alpha = "-pi/2"
a = 0
theta = "pi/2"
d = 0
mass = 5
com = [0, 0, 0]
inertia = { xx = 0.1, yy = 0.1, zz = 0.1 }
[[joint]]
type = "revolute"
alpha = 0
a = 0.5
theta = 0
d = 0
mass = 1
com = [-0.25, 0, 0]
inertia = { xx = 0.001, yy = 0.02, zz = 0.02 }
"#,
    mod = robot
);

fn main() {
    let q = [0.1, 0.2];
    let state = robot::State::new(&q);
    let rest = state.arm_torque(&[0.0; robot::N], &[0.0; robot::N]);
    let accelerating = state.arm_torque(&[0.0; robot::N], &[0.0, 1.0]);
    // The extra torque to accelerate the link is its inertia about the joint axis:
    // I_zz + m r² = 0.02 + 1 · 0.25² = 0.0825 kg·m².
    assert!((accelerating[0] - rest[0] - 0.0825).abs() < 1e-12);
    assert!((state.h_m()[0][0] - 0.0825).abs() < 1e-12);
    assert_eq!(robot::mass_matrix(&q).len(), robot::N);
}
