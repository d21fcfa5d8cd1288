mmgen_macros::mobile_manipulator!(mod = robot);

fn main() {}
