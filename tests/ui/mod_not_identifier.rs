mmgen_runtime::mobile_manipulator!(toml = "", mod = "robot");

fn main() {}
