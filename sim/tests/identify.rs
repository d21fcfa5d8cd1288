//! The identification scenario: noise-free data give the true robot's base parameters to
//! 1e-8 (the thesis robot and the UR5), noise degrades them gracefully, the excitation's
//! derivatives are exact, and the identified parameters applied at run time track as the true
//! ones do.

use sim::identify::{Excitation, NOISE, Pair, Thesis, Ur5, errors, identify, rms};

const N: usize = xr4000_arm4::N;
const M: usize = xr4000_arm4::M;
const NB: usize = xr4000_arm4::NB;

#[test]
fn noise_free_data_recover_the_true_base_parameters() {
    let (excitation, cond) = Excitation::best::<Thesis, M, NB>();
    assert!(cond.is_finite() && cond < 100.0, "condition number {cond}");
    let clean = identify::<Thesis, N, M, NB>(&excitation, 0.0, 1);
    for (s, e) in errors::<Thesis, N, M, NB>(&clean.estimate)
        .iter()
        .enumerate()
    {
        assert!(*e < 1e-8, "β{}: error {e}", s + 1);
    }
    // The nominal model is wrong by the perturbation; the identified one predicts the true
    // torques to rounding.
    assert!(rms(&clean.residual) < 1e-10 * rms(&clean.measured));
    assert!(rms(&clean.nominal_residual) > 1e-3 * rms(&clean.measured));
}

#[test]
fn noisy_data_predict_to_the_noise_level() {
    let (excitation, _) = Excitation::best::<Thesis, M, NB>();
    let noisy = identify::<Thesis, N, M, NB>(&excitation, NOISE, 2);
    // Least squares leaves (about) the noise: its RMS is below the noise's, and far below the
    // nominal model's error.
    let noise = NOISE * rms(&noisy.measured);
    assert!(
        rms(&noisy.residual) < 1.1 * noise,
        "{} vs {noise}",
        rms(&noisy.residual)
    );
    assert!(rms(&noisy.residual) < rms(&noisy.nominal_residual));
    for (s, e) in errors::<Thesis, N, M, NB>(&noisy.estimate)
        .iter()
        .enumerate()
    {
        assert!(*e < 0.2, "β{}: error {e} under {NOISE} noise", s + 1);
    }
}

#[test]
fn the_ur5_s_base_parameters_are_recovered_from_noise_free_data() {
    use ur5_ridgeback as u;
    let (excitation, cond) = Excitation::best::<Ur5, { u::M }, { u::NB }>();
    assert!(cond.is_finite() && cond < 1e4, "condition number {cond}");
    let clean = identify::<Ur5, { u::N }, { u::M }, { u::NB }>(&excitation, 0.0, 1);
    for (s, e) in errors::<Ur5, { u::N }, { u::M }, { u::NB }>(&clean.estimate)
        .iter()
        .enumerate()
    {
        assert!(*e < 1e-8, "β{}: error {e}", s + 1);
    }
    assert!(rms(&clean.residual) < 1e-10 * rms(&clean.measured));
    assert!(rms(&clean.nominal_residual) > 1e-3 * rms(&clean.measured));
    // Noise: the identified model predicts to the noise level, the nominal one does not.
    let noisy = identify::<Ur5, { u::N }, { u::M }, { u::NB }>(&excitation, NOISE, 2);
    let noise = NOISE * rms(&noisy.measured);
    assert!(rms(&noisy.residual) < 1.1 * noise);
    assert!(rms(&noisy.nominal_residual) > 2.0 * rms(&noisy.residual));
    // The true UR5 is another robot with the same geometry.
    assert_eq!(Ur5::TRUE.len(), Ur5::NOMINAL.len());
    assert!(
        Ur5::TRUE
            .iter()
            .zip(&Ur5::NOMINAL)
            .any(|(a, b)| (a - b).abs() > 1e-3)
    );
}

#[test]
fn the_excitation_is_differentiated_exactly() {
    let e = Excitation::draw(3, Thesis::OFFSET, &Thesis::SPEED);
    let h = 1e-5;
    for t in [0.0, 1.3, 4.7, 9.99] {
        let (q, qd, qdd) = e.at(t);
        let (qp, qdp, _) = e.at(t + h);
        let (qm, qdm, _) = e.at(t - h);
        for i in 0..q.len() {
            assert!(((qp[i] - qm[i]) / (2.0 * h) - qd[i]).abs() < 1e-7);
            assert!(((qdp[i] - qdm[i]) / (2.0 * h) - qdd[i]).abs() < 1e-6);
        }
        // Periodic: the period's end is its start.
        let (q_end, _, _) = e.at(t + sim::identify::PERIOD);
        assert!(q.iter().zip(&q_end).all(|(a, b)| (a - b).abs() < 1e-9));
    }
}

#[test]
fn the_true_robot_has_the_nominal_regressor_and_other_parameters() {
    // Same geometry: the same base set and regressor; other numbers: other values.
    assert_eq!(xr4000_arm4::NB, xr4000_arm4_perturbed::NB);
    let q = [0.3, -0.2, 0.7, 0.9, -0.5, 0.4, -1.1];
    let qd = [0.1, 0.2, -0.3, 0.5, -0.4, 0.2, 0.6];
    let qdd = [1.0, -0.5, 0.3, -2.0, 1.5, 0.7, -0.9];
    let (a, b) = (
        xr4000_arm4::base_regressor(&q, &qd, &qdd),
        xr4000_arm4_perturbed::base_regressor(&q, &qd, &qdd),
    );
    for (ra, rb) in a.iter().zip(&b) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() <= 1e-12 * x.abs().max(1.0), "{x} vs {y}");
        }
    }
    let differ = xr4000_arm4::BASE_PARAMETERS
        .iter()
        .zip(&xr4000_arm4_perturbed::BASE_PARAMETERS)
        .filter(|(x, y)| (*x - *y).abs() > 1e-6)
        .count();
    assert_eq!(differ, xr4000_arm4::NB);
}

#[test]
fn the_controller_with_the_identified_parameters_tracks_as_with_the_true_ones() {
    // The noisy estimate applied at run time (Combined::parameters of the runtime-parameter
    // crate): its closed loop on the true robot is within 20 % of the true parameters'
    // tracking error, and the nominal model's is several times larger.
    let (excitation, _) = Excitation::best::<Thesis, M, NB>();
    let noisy = identify::<Thesis, N, M, NB>(&excitation, NOISE, 2);
    let nominal = sim::identified::track(None);
    let identified = sim::identified::track(Some(noisy.estimate));
    let true_ = sim::identified::track(Some(xr4000_arm4_perturbed::BASE_PARAMETERS));
    assert!(
        identified.rms <= 1.2 * true_.rms,
        "{identified:?} vs {true_:?}"
    );
    assert!(
        nominal.rms >= 5.0 * identified.rms,
        "{nominal:?} vs {identified:?}"
    );
}

#[test]
fn the_true_ur5_has_the_nominal_regressor_and_other_parameters() {
    use ur5_ridgeback as u;
    use ur5_ridgeback_perturbed as t;
    let q = [0.3, -0.2, 0.7, 0.4, -1.2, 1.1, -0.8, -1.4, 0.6];
    let qd = [0.1, 0.2, -0.3, 0.5, -0.4, 0.2, 0.6, -0.3, 0.4];
    let qdd = [1.0, -0.5, 0.3, -2.0, 1.5, 0.7, -0.9, 0.4, -1.1];
    let (a, b) = (
        u::base_regressor(&q, &qd, &qdd),
        t::base_regressor(&q, &qd, &qdd),
    );
    for (ra, rb) in a.iter().zip(&b) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() <= 1e-12 * x.abs().max(1.0), "{x} vs {y}");
        }
    }
    let differ = u::BASE_PARAMETERS
        .iter()
        .zip(&t::BASE_PARAMETERS)
        .filter(|(x, y)| (*x - *y).abs() > 1e-6)
        .count();
    assert!(differ > u::NB / 2, "{differ} of {} differ", u::NB);
}
