//! Identification of a robot's base parameters from its arm torques (`sim identify`): the
//! thesis robot ([`Thesis`]) and the UR5 on its platform ([`Ur5`]).
//!
//! Each "true" robot is a perturbed twin of the nominal one — `xr4000_arm4_perturbed`
//! (robots/xr4000_arm4_perturbed.toml: the arm's masses, centres of mass and inertias changed
//! by up to ±20 %) and `ur5_ridgeback_perturbed` (its URDF's arm inertials changed likewise).
//! Its measured torques come from its own `arm_torque` (the reduced model (2.24) of *its*
//! description), never from a regressor; the accelerations are the trajectory's exact ones.
//! The estimate uses only the nominal crate's `base_regressor`: least squares
//! `min |Y_β β − τ|` over the stacked samples, by nalgebra's SVD.
//!
//! **Excitation.** A finite Fourier series per joint (Swevers, Ganseman et al. 1997), the
//! platform's x, y and yaw included: `q_i(t) = q0_i + Σ_k (a_ik sin(k ω t) − b_ik cos(k ω t)) /
//! (k ω)` with five harmonics of a 10 s period, so that q̇ and q̈ are exact and the motion is
//! periodic. The coefficients are drawn from a fixed seed, and of [`CANDIDATES`] draws the one
//! whose stacked regressor has the smallest condition number is kept: a random search in place
//! of a full condition-number optimisation (documented as the simpler choice).

use core::f64::consts::FRAC_PI_2;

use nalgebra::{DMatrix, DVector};

/// A robot to identify: the nominal crate's base regressor and model, the true robot's
/// torques and base parameters, and where the excitation runs.
pub trait Pair<const N: usize, const M: usize, const NB: usize> {
    /// The nominal robot (its crate's name).
    const NAME: &'static str;
    /// The true robot.
    const TRUTH: &'static str;
    /// The excitation's offset q0, a posture away from the arm's singularities.
    const OFFSET: [f64; N];
    /// Joint velocity amplitude of the whole excitation (m/s for x, y; rad/s otherwise).
    const SPEED: [f64; N];
    /// The nominal `BASE_PARAMETERS`.
    const NOMINAL: [f64; NB];
    /// The true robot's `BASE_PARAMETERS`: what the identification should find.
    const TRUE: [f64; NB];
    /// The nominal `base_regressor`.
    fn base_regressor(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [[f64; NB]; M];
    /// The nominal `arm_torque`.
    fn nominal_torque(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; M];
    /// The true robot's `arm_torque`: the measurement.
    fn true_torque(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; M];
}

macro_rules! pair {
    ($pair:ident, $nominal:ident, $truth:ident, $offset:expr, $speed:expr) => {
        impl Pair<{ $nominal::N }, { $nominal::M }, { $nominal::NB }> for $pair {
            const NAME: &'static str = stringify!($nominal);
            const TRUTH: &'static str = stringify!($truth);
            const OFFSET: [f64; $nominal::N] = $offset;
            const SPEED: [f64; $nominal::N] = $speed;
            const NOMINAL: [f64; $nominal::NB] = $nominal::BASE_PARAMETERS;
            const TRUE: [f64; $nominal::NB] = $truth::BASE_PARAMETERS;
            fn base_regressor(
                q: &[f64; $nominal::N],
                qd: &[f64; $nominal::N],
                qdd: &[f64; $nominal::N],
            ) -> [[f64; $nominal::NB]; $nominal::M] {
                $nominal::base_regressor(q, qd, qdd)
            }
            fn nominal_torque(
                q: &[f64; $nominal::N],
                qd: &[f64; $nominal::N],
                qdd: &[f64; $nominal::N],
            ) -> [f64; $nominal::M] {
                $nominal::arm_torque(q, qd, qdd)
            }
            fn true_torque(
                q: &[f64; $nominal::N],
                qd: &[f64; $nominal::N],
                qdd: &[f64; $nominal::N],
            ) -> [f64; $nominal::M] {
                $truth::arm_torque(q, qd, qdd)
            }
        }
    };
}

/// The thesis robot, `xr4000_arm4`, against `xr4000_arm4_perturbed`.
#[derive(Clone, Copy, Debug)]
pub struct Thesis;
pair!(
    Thesis,
    xr4000_arm4,
    xr4000_arm4_perturbed,
    [0.0, 0.0, 0.0, 0.9, -0.6, -0.6, -0.6],
    [0.25, 0.25, 0.3, 0.6, 0.6, 0.6, 0.6]
);

/// The UR5 on its platform, `ur5_ridgeback`, against `ur5_ridgeback_perturbed`: about its
/// rest posture (upright, elbow bent).
#[derive(Clone, Copy, Debug)]
pub struct Ur5;
pair!(
    Ur5,
    ur5_ridgeback,
    ur5_ridgeback_perturbed,
    [
        0.0, 0.0, 0.0, 0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0
    ],
    [0.25, 0.25, 0.3, 0.8, 0.8, 0.8, 1.0, 1.0, 1.0]
);

/// Harmonics of the excitation.
pub const HARMONICS: usize = 5;
/// Its period, s.
pub const PERIOD: f64 = 10.0;
/// Samples per second.
pub const RATE: f64 = 100.0;
/// Coefficient draws the condition number chooses among.
pub const CANDIDATES: u64 = 24;

/// The excitation: per joint an offset and the sine and cosine coefficients of each harmonic.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation<const N: usize> {
    /// q0.
    pub offset: [f64; N],
    /// `a_ik`, `b_ik` (velocity amplitudes).
    pub coefficients: [[(f64, f64); HARMONICS]; N],
}

/// A small deterministic generator (xorshift64*).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        lo + (hi - lo) * (x as f64 / (1u64 << 53) as f64)
    }

    /// A standard normal draw (Box–Muller).
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(1e-12, 1.0), self.uniform(0.0, 1.0));
        (-2.0 * u.ln()).sqrt() * (core::f64::consts::TAU * v).cos()
    }
}

impl<const N: usize> Excitation<N> {
    /// The draw of `seed` about `offset`, velocity amplitudes `speed`.
    #[must_use]
    pub fn draw(seed: u64, offset: [f64; N], speed: &[f64; N]) -> Self {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ seed.wrapping_mul(0x0123_4567_89ab_cdef));
        let coefficients = core::array::from_fn(|i| {
            core::array::from_fn(|_| {
                let s = speed[i] / HARMONICS as f64;
                (rng.uniform(-s, s), rng.uniform(-s, s))
            })
        });
        Self {
            offset,
            coefficients,
        }
    }

    /// q, q̇, q̈ at `t`, exact.
    #[must_use]
    pub fn at(&self, t: f64) -> ([f64; N], [f64; N], [f64; N]) {
        let w = core::f64::consts::TAU / PERIOD;
        let (mut q, mut qd, mut qdd) = (self.offset, [0.0; N], [0.0; N]);
        for i in 0..N {
            for (k, (a, b)) in self.coefficients[i].iter().enumerate() {
                let kw = (k + 1) as f64 * w;
                let (s, c) = (kw * t).sin_cos();
                q[i] += (a * s - b * c) / kw;
                qd[i] += a * c + b * s;
                qdd[i] += kw * (-a * s + b * c);
            }
        }
        (q, qd, qdd)
    }

    /// The sample times of one period.
    #[must_use]
    pub fn times() -> Vec<f64> {
        let samples = (PERIOD * RATE).round() as usize;
        (0..samples).map(|k| k as f64 / RATE).collect()
    }

    /// The stacked base regressor of `R` over one period, `(M · samples) × NB`.
    #[must_use]
    pub fn regressor<R: Pair<N, M, NB>, const M: usize, const NB: usize>(&self) -> DMatrix<f64> {
        let times = Self::times();
        let mut y = DMatrix::zeros(M * times.len(), NB);
        for (k, &t) in times.iter().enumerate() {
            let (q, qd, qdd) = self.at(t);
            let rows = R::base_regressor(&q, &qd, &qdd);
            for (r, row) in rows.iter().enumerate() {
                for (c, x) in row.iter().enumerate() {
                    y[(M * k + r, c)] = *x;
                }
            }
        }
        y
    }

    /// `R`'s chosen draw: the smallest condition number of [`CANDIDATES`].
    #[must_use]
    pub fn best<R: Pair<N, M, NB>, const M: usize, const NB: usize>() -> (Self, f64) {
        let draw = |seed| Self::draw(seed, R::OFFSET, &R::SPEED);
        (0..CANDIDATES)
            .map(|seed| {
                let e = draw(seed);
                let c = condition(&e.regressor::<R, M, NB>());
                (e, c)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or_else(|| (draw(0), f64::INFINITY))
    }
}

/// The condition number of `y` (largest over smallest singular value).
#[must_use]
pub fn condition(y: &DMatrix<f64>) -> f64 {
    let s = y.singular_values();
    s.max() / s.min()
}

/// One identification: the estimate, the measured torques and the residuals.
#[derive(Clone, Debug)]
pub struct Identified<const M: usize, const NB: usize> {
    /// The estimate β̂.
    pub estimate: [f64; NB],
    /// The sample times, s.
    pub times: Vec<f64>,
    /// Measured torques per sample (the true robot's, plus the noise).
    pub measured: Vec<[f64; M]>,
    /// `τ − Y_β β̂` per sample.
    pub residual: Vec<[f64; M]>,
    /// `τ − arm_torque` of the nominal model per sample.
    pub nominal_residual: Vec<[f64; M]>,
}

/// `R`'s true torques along `excitation`, with Gaussian noise of `noise` times each joint's
/// RMS torque, and the least-squares estimate.
#[must_use]
pub fn identify<R: Pair<N, M, NB>, const N: usize, const M: usize, const NB: usize>(
    excitation: &Excitation<N>,
    noise: f64,
    seed: u64,
) -> Identified<M, NB> {
    let times = Excitation::<N>::times();
    let clean: Vec<[f64; M]> = times
        .iter()
        .map(|&t| {
            let (q, qd, qdd) = excitation.at(t);
            R::true_torque(&q, &qd, &qdd)
        })
        .collect();
    let rms: [f64; M] = core::array::from_fn(|r| {
        (clean.iter().map(|tau| tau[r] * tau[r]).sum::<f64>() / clean.len() as f64).sqrt()
    });
    let mut rng = Rng(0x5151 ^ seed);
    let measured: Vec<[f64; M]> = clean
        .iter()
        .map(|tau| core::array::from_fn(|r| tau[r] + noise * rms[r] * rng.normal()))
        .collect();
    let y = excitation.regressor::<R, M, NB>();
    let b = DVector::from_iterator(M * times.len(), measured.iter().flatten().copied());
    let svd = y.clone().svd(true, true);
    let solution = svd
        .solve(&b, 1e-12 * svd.singular_values.max())
        .unwrap_or_else(|_| DVector::zeros(NB));
    let estimate: [f64; NB] = core::array::from_fn(|s| solution[s]);
    let residual = times
        .iter()
        .zip(&measured)
        .map(|(&t, tau)| {
            let (q, qd, qdd) = excitation.at(t);
            let rows = R::base_regressor(&q, &qd, &qdd);
            core::array::from_fn(|r| {
                tau[r]
                    - rows[r]
                        .iter()
                        .zip(&estimate)
                        .map(|(a, b)| a * b)
                        .sum::<f64>()
            })
        })
        .collect();
    let nominal_residual = times
        .iter()
        .zip(&measured)
        .map(|(&t, tau)| {
            let (q, qd, qdd) = excitation.at(t);
            let model = R::nominal_torque(&q, &qd, &qdd);
            core::array::from_fn(|r| tau[r] - model[r])
        })
        .collect();
    Identified {
        estimate,
        times,
        measured,
        residual,
        nominal_residual,
    }
}

/// Each parameter's error: relative to its true value, or absolute where that is zero.
#[must_use]
pub fn errors<R: Pair<N, M, NB>, const N: usize, const M: usize, const NB: usize>(
    estimate: &[f64; NB],
) -> [f64; NB] {
    core::array::from_fn(|s| {
        let truth = R::TRUE[s];
        let e = estimate[s] - truth;
        if truth == 0.0 {
            e.abs()
        } else {
            (e / truth).abs()
        }
    })
}

/// RMS over samples and joints.
#[must_use]
pub fn rms<const M: usize>(rows: &[[f64; M]]) -> f64 {
    let n = (rows.len() * M).max(1) as f64;
    (rows.iter().flatten().map(|x| x * x).sum::<f64>() / n).sqrt()
}

/// The noise of the noisy run: this fraction of each joint's RMS torque.
pub const NOISE: f64 = 0.02;

/// Runs the scenario into `dir`: for each robot the noise-free and the noisy estimate against
/// the true values, the residuals' CSV and plots; for the thesis robot the closed loop with the
/// nominal, the identified and the true parameters ([`crate::identified`]). Returns the
/// summary to print.
///
/// # Errors
/// A file that cannot be written, as text.
pub fn run(dir: &std::path::Path) -> Result<String, String> {
    use std::fmt::Write as _;
    let (mut text, noisy) =
        scenario::<Thesis, { xr4000_arm4::N }, { xr4000_arm4::M }, { xr4000_arm4::NB }>(dir, "")?;
    // The closed loop on the true robot with each model (identified: the noisy estimate).
    let runs = [
        ("nominal", None),
        ("identified", Some(noisy.estimate)),
        ("true", Some(Thesis::TRUE)),
    ];
    let _ = writeln!(
        text,
        "  combined control on the true robot, a {} m circle in {} s, error after the ramp (mm):",
        crate::identified::RADIUS,
        crate::identified::PERIOD
    );
    for (name, parameters) in runs {
        let tracking = crate::identified::track(parameters);
        let _ = writeln!(
            text,
            "    {name:<10} parameters: RMS {:.4}, max {:.4}",
            tracking.rms * 1e3,
            tracking.max * 1e3
        );
    }
    let (ur5, _) =
        scenario::<Ur5, { ur5_ridgeback::N }, { ur5_ridgeback::M }, { ur5_ridgeback::NB }>(
            dir, "_ur5",
        )?;
    text.push_str(&ur5);
    let _ = writeln!(text, "  6 files in {}", dir.display());
    Ok(text)
}

/// `R`'s identification, its table, and its files in `dir`: `identification{suffix}.csv`,
/// `identification{suffix}_residuals.png`, `identification{suffix}_nominal_residuals.png`.
/// Returns the table and the noisy run.
///
/// # Errors
/// A file that cannot be written, as text.
pub fn scenario<R: Pair<N, M, NB>, const N: usize, const M: usize, const NB: usize>(
    dir: &std::path::Path,
    suffix: &str,
) -> Result<(String, Identified<M, NB>), String> {
    use std::fmt::Write as _;
    let (excitation, cond) = Excitation::<N>::best::<R, M, NB>();
    let clean = identify::<R, N, M, NB>(&excitation, 0.0, 1);
    let noisy = identify::<R, N, M, NB>(&excitation, NOISE, 2);
    let (e_clean, e_noisy) = (
        errors::<R, N, M, NB>(&clean.estimate),
        errors::<R, N, M, NB>(&noisy.estimate),
    );
    let mut text = format!(
        "identification of {}'s {NB} base parameters from its arm torques ({} samples over {PERIOD} s, {HARMONICS} harmonics; condition number of the stacked regressor {cond:.1}, the best of {CANDIDATES} draws); the true robot is {}\n",
        R::NAME,
        clean.times.len(),
        R::TRUTH,
    );
    let _ = writeln!(
        text,
        "  β     true            nominal         noise-free est.  error      {:.0} % noise est.   error",
        NOISE * 100.0
    );
    for s in 0..NB {
        let _ = writeln!(
            text,
            "  β{:<4} {:>+14.6e}  {:>+14.6e}  {:>+14.6e}  {:>9.1e}  {:>+14.6e}  {:>9.1e}{}",
            s + 1,
            R::TRUE[s],
            R::NOMINAL[s],
            clean.estimate[s],
            e_clean[s],
            noisy.estimate[s],
            e_noisy[s],
            // Where the true value is zero the error is absolute (`errors`).
            if R::TRUE[s] == 0.0 {
                "  (absolute)"
            } else {
                ""
            },
        );
    }
    let _ = writeln!(
        text,
        "  torque prediction RMS on the noisy data (N·m): nominal model {:.3e}, identified model {:.3e} (the noise alone: {:.3e})",
        rms(&noisy.nominal_residual),
        rms(&noisy.residual),
        rms(&noise_only::<R, N, M, NB>(&noisy, &excitation)),
    );
    let mut csv = String::from("t");
    for r in 0..M {
        let _ = write!(csv, ",tau{r},residual{r},nominal_residual{r}");
    }
    csv.push('\n');
    for (k, t) in noisy.times.iter().enumerate() {
        let _ = write!(csv, "{t}");
        for r in 0..M {
            let _ = write!(
                csv,
                ",{},{},{}",
                noisy.measured[k][r], noisy.residual[k][r], noisy.nominal_residual[k][r]
            );
        }
        csv.push('\n');
    }
    let path = dir.join(format!("identification{suffix}.csv"));
    std::fs::write(&path, csv).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let series = |rows: &[[f64; M]], what: &str| -> Vec<(String, Vec<f64>)> {
        (0..M)
            .map(|r| {
                (
                    format!("{what} q{}", N - M + r + 1),
                    rows.iter().map(|x| x[r]).collect(),
                )
            })
            .collect()
    };
    crate::plot::signals(
        &dir.join(format!("identification{suffix}_residuals.png")),
        &format!(
            "{}: torque prediction residual τ − Y_β · β_estimated, {:.0} % noise",
            R::NAME,
            NOISE * 100.0
        ),
        "N·m",
        &noisy.times,
        &series(&noisy.residual, "identified"),
    )?;
    crate::plot::signals(
        &dir.join(format!("identification{suffix}_nominal_residuals.png")),
        &format!(
            "{}: torque prediction residual of the nominal model, τ − arm_torque",
            R::NAME
        ),
        "N·m",
        &noisy.times,
        &series(&noisy.nominal_residual, "nominal"),
    )?;
    Ok((text, noisy))
}

/// The noise the noisy run added (its measured torques less the true ones).
fn noise_only<R: Pair<N, M, NB>, const N: usize, const M: usize, const NB: usize>(
    noisy: &Identified<M, NB>,
    excitation: &Excitation<N>,
) -> Vec<[f64; M]> {
    noisy
        .times
        .iter()
        .zip(&noisy.measured)
        .map(|(&t, tau)| {
            let (q, qd, qdd) = excitation.at(t);
            let clean = R::true_torque(&q, &qd, &qdd);
            core::array::from_fn(|r| tau[r] - clean[r])
        })
        .collect()
}
