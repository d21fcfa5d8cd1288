//! The atoms expressions are built from: joint variables and integer-linear joint angles.

/// The largest number of joints (generalised coordinates) an expression can refer to.
pub const MAX_JOINTS: usize = 16;

/// The largest number of constant angles (see [`Angle::constant`]) an expression can refer to.
pub const MAX_CONSTANT_ANGLES: usize = 8;

/// Angle slots of a key: the joints, then the constant angles.
pub(crate) const ANGLE_SLOTS: usize = MAX_JOINTS + MAX_CONSTANT_ANGLES;

/// A polynomial variable: a joint coordinate, velocity or acceleration (0-based joint index;
/// displayed 1-based, as in the thesis).
///
/// A revolute joint's coordinate enters expressions through [`Angle`]s (inside sin and cos);
/// `Q(i)` as a polynomial variable is the coordinate of a prismatic joint. Both forms of the
/// same coordinate are differentiated together by [`super::Expr::diff`].
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Var {
    /// q_i.
    Q(usize),
    /// q̇_i.
    Qd(usize),
    /// q̈_i.
    Qdd(usize),
}

/// Number of monomial exponent slots: q, q̇ and q̈ of every joint.
pub(crate) const SLOTS: usize = 3 * MAX_JOINTS;

impl Var {
    /// The exponent slot of this variable in a monomial; `None` for a joint index of
    /// [`MAX_JOINTS`] or more, which no expression can hold.
    pub(crate) fn slot(self) -> Option<usize> {
        let (base, i) = match self {
            Var::Q(i) => (0, i),
            Var::Qd(i) => (MAX_JOINTS, i),
            Var::Qdd(i) => (2 * MAX_JOINTS, i),
        };
        (i < MAX_JOINTS).then_some(base + i)
    }

    /// The variable of a monomial exponent slot.
    pub(crate) fn from_slot(slot: usize) -> Self {
        match slot / MAX_JOINTS {
            0 => Var::Q(slot),
            1 => Var::Qd(slot - MAX_JOINTS),
            _ => Var::Qdd(slot - 2 * MAX_JOINTS),
        }
    }

    /// The joint this variable belongs to.
    pub fn joint(self) -> usize {
        match self {
            Var::Q(i) | Var::Qd(i) | Var::Qdd(i) => i,
        }
    }
}

/// An angle `Σ k_i q_i + Σ l_f φ_f + j·π/2` with integer `k_i`, `l_f`, joint angles `q_i`,
/// *constant angles* `φ_f` and a constant quarter-turn offset `j`.
///
/// A constant angle is a frozen symbol: it has a sine and a cosine like a joint angle, but no
/// time derivative and no partial derivative with respect to any joint, so a model stays exact
/// in it — `cos(q1 + φ)` is one basis function — and its value enters only when the program is
/// emitted or evaluated (the robot's table of constant angles, [`super::Point::angles`]). This
/// is how URDF frames at angles other than quarter turns (`rpy = "0 0.649 0"`) and arbitrary
/// joint axes stay exact without growing the coefficients.
///
/// Coefficients lie in `−`[`MAX_COEFFICIENT`]`..=`[`MAX_COEFFICIENT`]; the constructors and the
/// arithmetic return `None` rather than leave that range.
///
/// ```
/// use mmgen::Angle;
/// // q3 + q4 of (2.3), 0-based joints 2 and 3:
/// let a = Angle::joint(2).unwrap().plus(Angle::joint(3).unwrap()).unwrap();
/// assert_eq!(a.coefficient(2), 1);
/// assert_eq!(Angle::joint(16), None);
/// ```
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug, Default)]
pub struct Angle {
    pub(crate) k: [i8; ANGLE_SLOTS],
    pub(crate) quarter: u8,
}

/// The largest magnitude of an angle coefficient `k_i` (the keys store them in an `i8`, and
/// −128 is left out so that negation stays in range).
pub const MAX_COEFFICIENT: i8 = 127;

/// `a + b` if it lies in `−MAX_COEFFICIENT..=MAX_COEFFICIENT`.
pub(crate) fn add_coefficients(a: i8, b: i8) -> Option<i8> {
    a.checked_add(b).filter(|&k| k != i8::MIN)
}

impl Angle {
    /// The zero angle.
    pub const ZERO: Self = Self {
        k: [0; ANGLE_SLOTS],
        quarter: 0,
    };

    /// The joint angle q_i (0-based); `None` for `i ≥ MAX_JOINTS`.
    pub fn joint(i: usize) -> Option<Self> {
        let mut a = Self::ZERO;
        *a.k[..MAX_JOINTS].get_mut(i)? = 1;
        Some(a)
    }

    /// The constant angle φ_f (0-based); `None` for `f ≥ MAX_CONSTANT_ANGLES`.
    pub fn constant(f: usize) -> Option<Self> {
        let mut a = Self::ZERO;
        *a.k.get_mut(MAX_JOINTS..)?.get_mut(f)? = 1;
        Some(a)
    }

    /// The joint angle q_i of a joint of a validated robot. Indexing panics for
    /// `i ≥ MAX_JOINTS`, which validation rules out for every caller in the crate.
    pub(crate) fn robot_joint(i: usize) -> Self {
        let mut a = Self::ZERO;
        a.k[i] = 1;
        a
    }

    /// The constant angle `j · π/2`.
    pub fn quarter_turns(j: i64) -> Self {
        Self {
            k: [0; ANGLE_SLOTS],
            quarter: j.rem_euclid(4) as u8,
        }
    }

    /// This angle plus a constant `j · π/2`.
    pub fn plus_quarter_turns(self, j: i64) -> Self {
        Self {
            k: self.k,
            quarter: ((i64::from(self.quarter) + j.rem_euclid(4)) % 4) as u8,
        }
    }

    /// `self + other`; `None` if a coefficient would exceed [`MAX_COEFFICIENT`].
    pub fn plus(self, other: Self) -> Option<Self> {
        let mut k = self.k;
        for (a, b) in k.iter_mut().zip(other.k) {
            *a = add_coefficients(*a, b)?;
        }
        Some(Self {
            k,
            quarter: (self.quarter + other.quarter) % 4,
        })
    }

    /// `−self` (coefficients never reach −128, so this cannot leave the range).
    pub fn negated(self) -> Self {
        Self {
            k: self.k.map(|x| x.wrapping_neg()),
            quarter: (4 - self.quarter) % 4,
        }
    }

    /// `self − other`; `None` if a coefficient would exceed [`MAX_COEFFICIENT`].
    pub fn minus(self, other: Self) -> Option<Self> {
        self.plus(other.negated())
    }

    /// The integer coefficient of q_i.
    pub fn coefficient(self, i: usize) -> i8 {
        self.k[i]
    }

    /// The integer coefficient of the constant angle φ_f.
    pub fn constant_coefficient(self, f: usize) -> i8 {
        self.k[MAX_JOINTS + f]
    }

    /// The constant offset, in quarter turns (0..4).
    pub fn offset_quarter_turns(self) -> u8 {
        self.quarter
    }
}
