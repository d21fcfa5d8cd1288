mmgen_runtime::mobile_manipulator!(mod = robot);

fn main() {}
