mmgen_runtime::mobile_manipulator!(path = "robots/xr4000_arm4.toml", toml = "name = \"x\"");

fn main() {}
