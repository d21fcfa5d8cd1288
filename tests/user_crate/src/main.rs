//! A user's crate: the thesis robot's model and controller from `mobile_manipulator!`, with
//! mmgen-runtime as the only dependency.

mmgen_runtime::mobile_manipulator!(path = "robot.toml", mod = arm);

include!("../states.rs");

fn main() {
    print_torques!(arm);
}
