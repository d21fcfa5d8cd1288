mmgen_macros::mobile_manipulator!(path = "robots/no_such_robot.toml");

fn main() {}
