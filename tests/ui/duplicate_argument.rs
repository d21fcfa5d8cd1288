mmgen_macros::mobile_manipulator!(toml = "", toml = "");

fn main() {}
