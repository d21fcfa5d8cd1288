mmgen_macros::mobile_manipulator!(paht = "robots/xr4000_arm4.toml");

fn main() {}
