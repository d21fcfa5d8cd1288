mmgen_runtime::mobile_manipulator!(path = 42);

fn main() {}
