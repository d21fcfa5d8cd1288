//! Exact constant frames: elementary rotations at constant angles, URDF roll–pitch–yaw, the frame
//! that takes z to a joint axis, DH rows as frames, and rigid bodies merged exactly.
//!
//! Every entry is a constant expression of the symbolic engine. A quarter-turn angle gives
//! integers; any other constant angle is one of the robot's constant-angle symbols φ (a frozen
//! Fourier slot, [`crate::sym::Angle::constant`]), so products of these frames stay exact with
//! coefficients as small as the description's own numbers. A table of the symbols in use, with
//! the near-quarter-turn rounding rule, is [`Angles`].

use super::exact::Exact;
use super::model::{
    ConstAngle, ConstantAngle, Dh, DhConvention, Frame, JointKind, Link, QuarterTurns, Rounding,
};
use crate::sym::matrix::{Mat3, Vec3, mat_mul, transpose, vec_add};
use crate::sym::{Expr, MAX_CONSTANT_ANGLES, Rational};

/// How far from a multiple of π/2 a constant angle may be and still be read as that multiple.
pub const QUARTER_TURN_TOLERANCE: f64 = 1e-6;

/// The robot's constant-angle symbols, filled as a description is read.
#[derive(Clone, Debug, Default)]
pub(crate) struct Angles {
    /// The symbols, in order of first use.
    pub table: Vec<ConstantAngle>,
    /// The angles read as the nearest quarter turn.
    pub roundings: Vec<Rounding>,
}

/// More constant angles than the keys hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct TooManyAngles;

impl Angles {
    /// The constant angle `value`: exact quarter turns as integers; within
    /// [`QUARTER_TURN_TOLERANCE`] of one, that quarter turn (recorded in `roundings` with
    /// `location` and `what`); otherwise a symbol (one per distinct value).
    pub fn angle(
        &mut self,
        value: &Exact,
        location: impl FnOnce() -> String,
        what: impl FnOnce() -> String,
    ) -> Result<ConstAngle, TooManyAngles> {
        if value.value.is_zero() {
            return Ok(ConstAngle::default());
        }
        if value.pi_power == 1
            && let Some(k) = (&value.value * &Rational::integer(2)).integer_rem_euclid(4)
        {
            return Ok(ConstAngle::quarter_turns(i64::from(k)));
        }
        let x = value.to_f64();
        let k = (x / core::f64::consts::FRAC_PI_2).round();
        if (x - k * core::f64::consts::FRAC_PI_2).abs() <= QUARTER_TURN_TOLERANCE && k.abs() < 1e9 {
            let k = k as i64;
            self.roundings.push(Rounding {
                location: location(),
                what: what(),
                angle: ConstantAngle::Value(value.clone()),
                quarter_turns: k,
            });
            return Ok(ConstAngle::quarter_turns(k));
        }
        self.symbol(ConstantAngle::Value(value.clone()))
    }

    /// The symbol for `angle`, reusing one for the same angle or its opposite (so that
    /// `Ry(0.3)·Ry(−0.3)` is exactly the identity).
    fn symbol(&mut self, angle: ConstantAngle) -> Result<ConstAngle, TooManyAngles> {
        let found = self
            .table
            .iter()
            .enumerate()
            .find_map(|(i, a)| same_or_opposite(a, &angle).map(|negated| (i, negated)));
        let (index, negated) = match found {
            Some(hit) => hit,
            None if self.table.len() < MAX_CONSTANT_ANGLES => {
                self.table.push(angle);
                (self.table.len() - 1, false)
            }
            None => return Err(TooManyAngles),
        };
        Ok(ConstAngle {
            quarter: QuarterTurns::default(),
            symbol: Some(index),
            negated,
        })
    }

    /// A direction angle `atan2(y, x)` (not both zero): exact quarter turns when `x` or `y` is
    /// zero, the nearest quarter turn within the tolerance, otherwise a symbol whose cosine
    /// and sine are `x / r` and `y / r`.
    fn direction(
        &mut self,
        y: &Rational,
        x: &Rational,
        location: &dyn Fn() -> String,
        what: &str,
    ) -> Result<ConstAngle, TooManyAngles> {
        let quarter = match (x.signum(), y.signum()) {
            (1, 0) => Some(0),
            (0, 1) => Some(1),
            (-1, 0) => Some(2),
            (0, -1) => Some(3),
            _ => None,
        };
        if let Some(k) = quarter {
            return Ok(ConstAngle::quarter_turns(k));
        }
        let angle = ConstantAngle::Direction {
            y: y.clone(),
            x: x.clone(),
        };
        self.symbol_or_rounded(angle, location, what)
    }

    /// A computed angle: the nearest quarter turn within the tolerance (recorded), else a
    /// symbol.
    fn symbol_or_rounded(
        &mut self,
        angle: ConstantAngle,
        location: &dyn Fn() -> String,
        what: &str,
    ) -> Result<ConstAngle, TooManyAngles> {
        let radians = angle.radians();
        let k = (radians / core::f64::consts::FRAC_PI_2).round();
        if (radians - k * core::f64::consts::FRAC_PI_2).abs() <= QUARTER_TURN_TOLERANCE {
            self.roundings.push(Rounding {
                location: location(),
                what: what.to_owned(),
                angle,
                quarter_turns: k as i64,
            });
            return Ok(ConstAngle::quarter_turns(k as i64));
        }
        self.symbol(angle)
    }

    /// The rotation taking z to the direction of `axis` (not zero; normalised here):
    /// `Rz(φ)·Ry(ψ)` with azimuth φ = atan2(y, x) and inclination ψ = atan2(√(x² + y²), z).
    /// Axes along ±x, ±y, ±z give integer matrices.
    pub fn axis_frame(
        &mut self,
        axis: &[Rational; 3],
        location: &dyn Fn() -> String,
    ) -> Result<Mat3, TooManyAngles> {
        let [x, y, z] = axis;
        let horizontal = &(x * x) + &(y * y);
        let azimuth = if horizontal.is_zero() {
            ConstAngle::default()
        } else {
            self.direction(y, x, location, "the azimuth of a joint axis")?
        };
        let inclination = if horizontal.is_zero() {
            ConstAngle::quarter_turns(if z.signum() < 0 { 2 } else { 0 })
        } else if z.is_zero() {
            ConstAngle::quarter_turns(1)
        } else {
            let what = "the inclination of a joint axis";
            match horizontal.sqrt() {
                Some(r) => self.direction(&r, z, location, what)?,
                None => self.symbol_or_rounded(
                    ConstantAngle::Inclination {
                        horizontal_squared: horizontal,
                        z: z.clone(),
                    },
                    location,
                    what,
                )?,
            }
        };
        Ok(mat_mul(&rot_z(azimuth), &rot_y(inclination)))
    }
}

/// `Some(false)` if `b` is the same angle as `a`, `Some(true)` if it is `−a`, exactly: values
/// equal up to sign; directions `(x, y)` on the same ray (the opposite angle mirrors y);
/// inclinations of the same ratio `h / z²` with z of the same sign (mirroring z gives `π − ψ`,
/// not `−ψ`).
fn same_or_opposite(a: &ConstantAngle, b: &ConstantAngle) -> Option<bool> {
    use ConstantAngle::*;
    match (a, b) {
        (Value(x), Value(y)) if x.pi_power == y.pi_power => {
            if x.value == y.value {
                Some(false)
            } else if x.value == -&y.value {
                Some(true)
            } else {
                None
            }
        }
        (Direction { y: ya, x: xa }, Direction { y: yb, x: xb }) => {
            let ray = |y1: &Rational, x1: &Rational, y2: &Rational, x2: &Rational| {
                y1 * x2 == y2 * x1 && x1.signum() == x2.signum() && y1.signum() == y2.signum()
            };
            if ray(ya, xa, yb, xb) {
                Some(false)
            } else if ray(ya, xa, &-yb, xb) {
                Some(true)
            } else {
                None
            }
        }
        (
            Inclination {
                horizontal_squared: ha,
                z: za,
            },
            Inclination {
                horizontal_squared: hb,
                z: zb,
            },
        ) if za.signum() == zb.signum() && ha * &(zb * zb) == hb * &(za * za) => Some(false),
        _ => None,
    }
}

/// `Rx(a)`.
pub fn rot_x(a: ConstAngle) -> Mat3 {
    let (c, s, o, z) = (a.cos(), a.sin(), Expr::one(), Expr::zero());
    [
        [o, z.clone(), z.clone()],
        [z.clone(), c.clone(), -&s],
        [z, s, c],
    ]
}

/// `Ry(a)`.
pub fn rot_y(a: ConstAngle) -> Mat3 {
    let (c, s, o, z) = (a.cos(), a.sin(), Expr::one(), Expr::zero());
    [
        [c.clone(), z.clone(), s.clone()],
        [z.clone(), o, z.clone()],
        [-&s, z, c],
    ]
}

/// `Rz(a)`.
pub fn rot_z(a: ConstAngle) -> Mat3 {
    let (c, s, o, z) = (a.cos(), a.sin(), Expr::one(), Expr::zero());
    [
        [c.clone(), -&s, z.clone()],
        [s, c, z.clone()],
        [z.clone(), z, o],
    ]
}

/// URDF's fixed-axis roll–pitch–yaw, `R = Rz(y)·Ry(p)·Rx(r)`.
pub fn rpy(r: ConstAngle, p: ConstAngle, y: ConstAngle) -> Mat3 {
    mat_mul(&mat_mul(&rot_z(y), &rot_y(p)), &rot_x(r))
}

/// A pure rotation.
pub fn rotation(r: Mat3) -> Frame {
    Frame {
        rotation: r,
        translation: Default::default(),
    }
}

/// A pure translation.
pub fn translation(t: Vec3) -> Frame {
    Frame {
        translation: t,
        ..Frame::identity()
    }
}

/// A DH row as `(before, after)` of `T = before · Z(q) · after`.
///
/// Standard: `Rz(θ+q) Tz(d) Tx(a) Rx(α)` (revolute) or `Rz(θ) Tz(d+q) Tx(a) Rx(α)` (prismatic) is
/// `Z(q) · [Rz(θ) Tz(d) Tx(a) Rx(α)]`, since `Z(q)` commutes with `Rz(θ)` and `Tz(d)`; modified:
/// `[Rx(α) Tx(a)] · Z(q) · [Rz(θ) Tz(d)]`.
pub fn dh_frames(dh: &Dh, convention: DhConvention) -> (Frame, Frame) {
    let c = |x: &Rational| Expr::constant(x.clone());
    let z = Expr::zero;
    let theta_d = rotation(rot_z(dh.theta)).then(&translation([z(), z(), c(&dh.d)]));
    let a_alpha = translation([c(&dh.a), z(), z()]).then(&rotation(rot_x(dh.alpha)));
    match convention {
        DhConvention::Standard => (Frame::identity(), theta_d.then(&a_alpha)),
        DhConvention::Modified => (a_alpha, theta_d),
    }
}

/// `Z(q_index)`: the rotation about z by the joint angle, or the translation along z by the
/// joint coordinate.
pub fn motion(kind: JointKind, index: usize) -> Frame {
    match kind {
        JointKind::Revolute => {
            let q = crate::sym::Angle::robot_joint(index);
            let (c, s, o, z) = (Expr::cos(q), Expr::sin(q), Expr::one(), Expr::zero());
            rotation([
                [c.clone(), -&s, z.clone()],
                [s, c, z.clone()],
                [z.clone(), z, o],
            ])
        }
        JointKind::Prismatic => {
            let z = Expr::zero;
            translation([z(), z(), Expr::one().mul_var(crate::sym::Var::Q(index))])
        }
    }
}

/// `|d|² E − d dᵀ`: the parallel-axis term per unit mass for an offset `d`.
fn parallel_axis(d: &Vec3) -> Mat3 {
    let square: Expr = d.iter().map(|x| x * x).sum();
    core::array::from_fn(|i| {
        core::array::from_fn(|j| {
            let outer = &d[i] * &d[j];
            if i == j { &square - &outer } else { -outer }
        })
    })
}

fn mat_add(a: &Mat3, b: &Mat3) -> Mat3 {
    core::array::from_fn(|i| core::array::from_fn(|j| &a[i][j] + &b[i][j]))
}

fn mat_scale(a: &Mat3, k: &Rational) -> Mat3 {
    core::array::from_fn(|i| core::array::from_fn(|j| a[i][j].scale(k.clone())))
}

fn vec_scale(a: &Vec3, k: &Rational) -> Vec3 {
    core::array::from_fn(|i| a[i].scale(k.clone()))
}

/// A body given in frame `frame` (its centre of mass and inertia in that frame), expressed in
/// the outer frame: centre `frame · c`, inertia `R I Rᵀ`.
pub fn moved(body: &Link, frame: &Frame) -> Link {
    let r = &frame.rotation;
    Link {
        mass: body.mass.clone(),
        com: frame.point(&body.com),
        inertia: mat_mul(&mat_mul(r, &body.inertia), &transpose(r)),
    }
}

/// Two bodies in the same frame merged into one, exactly: masses add, the centre of mass is the
/// mass-weighted mean, and each inertia moves to the common centre by the parallel-axis theorem,
/// `I = Σ I_k + m_k (|d_k|² E − d_k d_kᵀ)`, `d_k = c_k − c`.
pub fn merged(a: &Link, b: &Link) -> Link {
    let mass = &a.mass + &b.mass;
    if mass.is_zero() {
        return Link {
            mass,
            com: Default::default(),
            inertia: mat_add(&a.inertia, &b.inertia),
        };
    }
    let inv = Rational::ONE.checked_div(&mass).unwrap_or(Rational::ZERO);
    let com = vec_scale(
        &vec_add(&vec_scale(&a.com, &a.mass), &vec_scale(&b.com, &b.mass)),
        &inv,
    );
    let part = |l: &Link| {
        let d: Vec3 = core::array::from_fn(|i| &l.com[i] - &com[i]);
        mat_add(&l.inertia, &mat_scale(&parallel_axis(&d), &l.mass))
    };
    Link {
        mass,
        com: com.clone(),
        inertia: mat_add(&part(a), &part(b)),
    }
}
