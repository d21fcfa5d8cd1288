// A user crate that reads the thesis robot's description file, relative to its manifest dir
// (`tests/ui.rs` copies `robots/xr4000_arm4.toml` there).
mmgen_runtime::mobile_manipulator!(path = "robots/xr4000_arm4.toml", mod = xr4000);

fn main() {
    let q = [0.0, 0.0, 0.3, 0.1, 0.2, 0.3, 0.4];
    let x = xr4000::forward_kinematics(&q);
    assert_eq!(x.len(), xr4000::TASK);
    assert!(xr4000::g_m(&q).iter().all(|g| *g == 0.0));
}
