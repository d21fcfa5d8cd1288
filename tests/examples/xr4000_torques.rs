//! The checked-in generated/xr4000_arm4 at the user-crate check's states (see
//! `tests/user_crate/`): `.ci/run` compares this output with the user crate's, bit for bit.

use xr4000_arm4 as robot;

include!("../user_crate/states.rs");

fn main() {
    print_torques!(robot);
}
