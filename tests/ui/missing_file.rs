// A description file that does not exist: the message names the path it tried and the
// system's reason. The path is absolute because a relative one resolves against trybuild's
// crate inside the target directory, and trybuild does not normalise that directory in a
// message, so the expected output would change with CARGO_TARGET_DIR. `pass/path.rs` covers
// a relative path.
mmgen_runtime::mobile_manipulator!(path = "/nonexistent/robots/no_such_robot.toml");

fn main() {}
