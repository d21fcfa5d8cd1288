// A negative mass: the message names inline.toml:LINE:COL, as the CLI would.
mmgen_runtime::mobile_manipulator!(
    toml = r#"
name = "bad"
[platform]
dof = 1
[task]
kind = "planar"
[[joint]]
type = "prismatic"
alpha = "-pi/2"
a = 0
theta = "pi/2"
d = 0
mass = 0
[[joint]]
type = "revolute"
alpha = 0
a = 0.5
theta = 0
d = 0
mass = -1
com = [-0.25, 0, 0]
inertia = { xx = 0.001, yy = 0.02, zz = 0.02 }
"#
);

fn main() {}
