mmgen_runtime::mobile_manipulator!(paht = "robots/xr4000_arm4.toml");

fn main() {}
