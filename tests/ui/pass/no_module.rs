// Without `mod = …` the items land in the calling module, each public name re-exported by
// name: the controller's aliases and constants, the runtime's re-exports, the model functions.
mmgen_runtime::mobile_manipulator!(path = "robots/xr4000_arm4.toml");

fn main() {
    let q = [0.0, 0.0, 0.3, 0.1, 0.2, 0.3, 0.4];
    let x = forward_kinematics(&q);
    let reference = Reference { r: x, rd: [0.0; TASK], rdd: [0.0; TASK] };
    let mut controller = Combined::new(CONFIG, [0.0; P]);
    let command: Command = controller.step(&q, &[0.0; N], &reference, None, 1.0 / RATE);
    assert!(command.arm_torque.iter().all(|t| t.is_finite()));
    let state = State::new(&q);
    assert_eq!(state.arm_torque(&[0.0; N], &command.acceleration), arm_torque(&q, &[0.0; N], &command.acceleration));
    let _: (InverseTerms, Friction, [f64; N], [f64; N], f64, f64) =
        (inverse_terms(&CONFIG, &state, &[0.0; N]), FRICTION[0], VELOCITY_LIMITS, ACCELERATION_LIMITS, D_SOI, K_S);
    let _ = (TORQUE_LIMITS, M, saturate::<N>, h_pm(&q), mass_matrix_dot(&q, &[0.0; N]));
}
