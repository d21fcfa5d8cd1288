mmgen_macros::mobile_manipulator!(toml = "", mod = "robot");

fn main() {}
