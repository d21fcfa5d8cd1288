//! The two baselines of chapter 5 that the combined controller is compared with: velocity
//! control (5.1), every joint velocity-commanded, and full torque control (5.2), every joint
//! torque-controlled through the full model.

use crate::Model;
use crate::combined::{Config, NullReference, Reference, Status, acceleration};
use crate::inverse::Inverse;
use crate::linalg::{add, mat_vec};
use crate::weight::{WeightLaw, Weighting};

/// Velocity control (5.1): `q̇_c = J#(ṙ + K e) + N φ̇`, the joint velocities to command at the
/// state `model` moving with `qd`. `gain` is this law's own position gain in 1/s (not the K_p
/// of (3.3), which is in 1/s²); for a discrete loop at rate f keep it well below f.
#[must_use]
pub fn velocity_control<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    config: &Config<N, T>,
    model: &S,
    qd: &[f64; N],
    reference: &Reference<S::Pose, T>,
    gain: &[f64; T],
    phid: Option<&[f64; N]>,
) -> ([f64; N], Status<N>)
where
    S: Model<N, P, M, T>,
{
    let inv = Inverse::new(config, model, qd);
    let e = S::task_error(&reference.r, &model.pose());
    let mut v = [0.0; T];
    for i in 0..T {
        v[i] = reference.rd[i] + gain[i] * e[i];
    }
    let null = inv.null(phid.unwrap_or(&[0.0; N]));
    (add(&inv.pinv(&v), &null), inv.status)
}

/// Full torque control (5.2): `τ = H q̈_c + C q̇ + g` for every joint, platform included, with
/// the thesis's weight for this baseline, W = H (k = 1); N generalised forces (N·m or N).
/// [`Config::payload`] is not used: the baseline is the thesis's, of the robot as described.
/// The model's inertial parameters are those `model` was built with (for runtime parameters,
/// build it by [`Model::with_parameters`]).
#[must_use]
pub fn torque_control<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    config: &Config<N, T>,
    model: &S,
    qd: &[f64; N],
    reference: &Reference<S::Pose, T>,
    null: Option<&NullReference<N>>,
) -> ([f64; N], Status<N>)
where
    S: Model<N, P, M, T>,
{
    let weight = WeightLaw {
        a: 0.0,
        b: 1.0,
        c: 0.0,
    };
    // The baseline's torques below have no payload term (its platform rows would need one),
    // so its weight does not take a payload either.
    let config = Config {
        weight,
        weighting: Weighting::Thesis,
        payload: None,
        ..*config
    };
    let (qdd, status) = acceleration(&config, model, qd, reference, null);
    let h = model.mass_matrix();
    let c = model.coriolis_qd(qd);
    let g = model.gravity();
    (add(&add(&mat_vec(&h, &qdd), &c), &g), status)
}
