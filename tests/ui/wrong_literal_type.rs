mmgen_macros::mobile_manipulator!(path = 42);

fn main() {}
