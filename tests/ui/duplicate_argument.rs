mmgen_runtime::mobile_manipulator!(toml = "", toml = "");

fn main() {}
