// A user crate whose description takes its chain from a URDF: the URDF is found relative to the
// description (`tests/ui.rs` copies `robots/ur5_ridgeback.toml` and `robots/urdf/ur5_robot.urdf`
// beside the manifest, keeping their layout).
mmgen_runtime::mobile_manipulator!(path = "robots/ur5_ridgeback.toml", mod = ur5);

fn main() {
    assert_eq!((ur5::N, ur5::P, ur5::M), (9, 3, 6));
    let q = [0.5, -0.2, 0.3, 0.1, -1.2, 1.4, -0.3, 0.8, 0.2];
    let h = ur5::mass_matrix(&q);
    for i in 0..ur5::N {
        assert!(h[i][i] > 0.0);
        for j in 0..ur5::N {
            assert!((h[i][j] - h[j][i]).abs() <= 1e-12 * h[i][i].max(h[j][j]));
        }
    }
    // Along x the platform carries everything: its 135 kg body, the UR5's 4 kg base and the
    // arm's 3.7 + 8.393 + 2.275 + 1.219 + 1.219 + 0.1879 = 16.9939 kg.
    assert!((h[0][0] - (139.0 + 16.9939)).abs() < 1e-9, "{}", h[0][0]);
    assert!(ur5::UPPER_LIMITS[5] > 3.14 && ur5::LOWER_LIMITS[0] == f64::NEG_INFINITY);
}
