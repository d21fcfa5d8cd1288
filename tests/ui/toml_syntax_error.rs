mmgen_runtime::mobile_manipulator!(toml = "name = \n[platform]\ndof = 1\n");

fn main() {}
