//! [`Expr`]: exact polynomials in joint variables and trigonometric functions of joint angles.

use core::ops::{Add, Mul, Neg, Sub};

use super::Rational;
use super::term::{Key, Mono, Trig, TrigProduct};
use super::var::{Angle, Var};

/// An exact expression in canonical form.
///
/// **Representation.** A sum of terms `c · m · t`, where `c` is a non-zero [`Rational`], `m` a
/// monomial in the polynomial [`Var`]s (q of prismatic joints, q̇, q̈), and `t` a trigonometric
/// basis function: the constant 1, or `cos(k·q)` / `sin(k·q)` for a non-zero integer vector
/// `k` whose first non-zero entry is positive. Products of trigonometric functions are reduced
/// by the product-to-sum formulas, so `t` is always a *single* cosine or sine of an
/// integer-linear combination of angles (a Fourier basis function).
///
/// **Invariants.** Terms are sorted strictly by key (basis function, then monomial), and no
/// coefficient is zero. The functions `m · t` for distinct keys are linearly independent, so
/// two expressions are equal as functions iff their term lists are identical: equality and
/// the zero test are comparisons, and `sin²q + cos²q − 1` is the empty sum by construction.
///
/// **Example.** `cos(q3 + q4)` of (2.3) (0-based joints 2 and 3) is the single term
/// `1 · 1 · cos((0,0,1,1,0,…)·q)`. The product `cos q3 · cos q4` is the two terms
/// `½ cos(q3 − q4) + ½ cos(q3 + q4)`; and `s3² + c3²` is the single term `1`:
///
/// ```
/// use mmgen::{Angle, Expr};
/// let (q3, q4) = (Angle::joint(2).unwrap(), Angle::joint(3).unwrap());
/// let c34 = Expr::cos(q3.plus(q4).unwrap());
/// let expanded = &Expr::cos(q3) * &Expr::cos(q4) - &(&Expr::sin(q3) * &Expr::sin(q4));
/// assert_eq!(c34, expanded);
/// assert_eq!(c34.term_count(), 1);
/// let one = &Expr::sin(q3).pow(2) + &Expr::cos(q3).pow(2);
/// assert_eq!(one, Expr::one());
/// ```
///
/// Why a Fourier basis rather than products of single-angle sines and cosines: the dynamics of
/// serial chains are naturally sums of cosines of angle *combinations* (`c_43` in (2.3)), so
/// the canonical form stays as short as the thesis's own notation, and the emitter rebuilds
/// each combination from the single-angle `sin_cos` values by the addition formulas.
///
/// **Capacity.** Keys are fixed-size: angle coefficients within ±127 and monomial exponents up
/// to 255. Multiplying past that capacity panics, as a `Vec` does past its capacity; the models
/// derived from descriptions stay far inside it (|k_i| and exponents of a few units).
#[derive(Clone, PartialEq, Eq, Hash, Debug, Default)]
pub struct Expr {
    pub(crate) terms: Vec<(Key, Rational)>,
}

impl Expr {
    /// The zero expression (no terms).
    pub fn zero() -> Self {
        Self::default()
    }

    /// The constant 1.
    pub fn one() -> Self {
        Self::constant(Rational::ONE)
    }

    /// A rational constant.
    pub fn constant(c: Rational) -> Self {
        Self::from_term(
            Key {
                trig: Trig::ONE,
                mono: Mono::ONE,
            },
            c,
        )
    }

    /// A polynomial variable; `None` for a joint index of [`super::MAX_JOINTS`] or more.
    pub fn var(v: Var) -> Option<Self> {
        Some(Self::from_term(
            Key {
                trig: Trig::ONE,
                mono: Mono::var(v)?,
            },
            Rational::ONE,
        ))
    }

    /// `cos(angle)`, exact for the angle's quarter-turn offset.
    pub fn cos(angle: Angle) -> Self {
        // cos(x + jπ/2) = cos x, −sin x, −cos x, sin x for j = 0, 1, 2, 3.
        let (sin, sign) = [(false, 1), (true, -1), (false, -1), (true, 1)][angle.quarter as usize];
        Self::basis(angle, sin, sign)
    }

    /// `sin(angle)`, exact for the angle's quarter-turn offset.
    pub fn sin(angle: Angle) -> Self {
        // sin(x + jπ/2) = sin x, cos x, −sin x, −cos x for j = 0, 1, 2, 3.
        let (sin, sign) = [(true, 1), (false, 1), (true, -1), (false, -1)][angle.quarter as usize];
        Self::basis(angle, sin, sign)
    }

    fn basis(angle: Angle, sin: bool, sign: i8) -> Self {
        let (n, trig) = Trig::normalize(angle.k, sin);
        Self::from_term(
            Key {
                trig,
                mono: Mono::ONE,
            },
            Rational::from(i64::from(sign * n)),
        )
    }

    fn from_term(key: Key, c: Rational) -> Self {
        if c.is_zero() {
            Self::zero()
        } else {
            Self {
                terms: vec![(key, c)],
            }
        }
    }

    /// Builds the canonical form of an arbitrary list of terms: sorts, merges equal keys,
    /// drops zeros.
    pub(crate) fn from_terms(mut terms: Vec<(Key, Rational)>) -> Self {
        #[allow(
            clippy::unnecessary_sort_by,
            reason = "by reference: a key is 72 bytes, and `sort_unstable_by_key` copies it for \
                      every comparison"
        )]
        terms.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        let mut out: Vec<(Key, Rational)> = Vec::with_capacity(terms.len());
        for (key, c) in terms {
            match out.last_mut() {
                Some((last, acc)) if *last == key => *acc += &c,
                _ => out.push((key, c)),
            }
        }
        out.retain(|(_, c)| !c.is_zero());
        Self { terms: out }
    }

    /// The trigonometric basis functions this expression uses (the constant 1 excluded), in
    /// canonical order, without repeats.
    pub fn bases(&self) -> Vec<Trig> {
        let mut out: Vec<Trig> = self
            .terms
            .iter()
            .map(|(k, _)| k.trig)
            .filter(|t| !t.is_one())
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The largest angle coefficient magnitude and the largest exponent among the keys: how
    /// much of the key capacity the expression uses.
    #[cfg(test)]
    pub(crate) fn key_extent(&self) -> (u8, u8) {
        self.terms.iter().fold((0, 0), |(k, e), (key, _)| {
            let kmax = key
                .trig
                .k
                .iter()
                .map(|x| x.unsigned_abs())
                .max()
                .unwrap_or(0);
            let emax = key.mono.e.iter().copied().max().unwrap_or(0);
            (k.max(kmax), e.max(emax))
        })
    }

    /// The number of terms.
    pub fn term_count(&self) -> usize {
        self.terms.len()
    }

    /// The size of the largest coefficient, in bits of numerator and denominator together
    /// ([`Rational::bits`]); 0 for the zero expression. How big the exact numbers of a model
    /// grow, for callers that bound it.
    ///
    /// ```
    /// use mmgen::{Angle, Expr, Rational};
    /// let q1 = Angle::joint(0).unwrap();
    /// // 3/4 takes 2 + 3 bits, 1/1024 takes 1 + 11.
    /// let e = Expr::constant(Rational::new(3, 4).unwrap())
    ///     + Expr::cos(q1).scale(Rational::new(1, 1024).unwrap());
    /// assert_eq!(e.max_coefficient_bits(), 12);
    /// assert_eq!(Expr::zero().max_coefficient_bits(), 0);
    /// ```
    pub fn max_coefficient_bits(&self) -> u64 {
        self.terms.iter().map(|(_, c)| c.bits()).max().unwrap_or(0)
    }

    /// `true` for the zero expression: the exact zero test.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value if the expression is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.as_slice() {
            [] => Some(Rational::ZERO),
            [(key, c)] if key.trig.is_one() && key.mono.is_one() => Some(c.clone()),
            _ => None,
        }
    }

    /// `true` if no joint variable occurs: a rational, or an expression in constant angles only.
    pub fn is_joint_independent(&self) -> bool {
        self.terms
            .iter()
            .all(|(key, _)| key.mono.is_one() && key.trig.is_constant())
    }

    /// `true` if a term involves one of the robot's constant angles φ.
    pub(crate) fn involves_constant_angles(&self) -> bool {
        self.terms
            .iter()
            .any(|(key, _)| key.trig.constant_coefficients().iter().any(|k| *k != 0))
    }

    /// The factor `f` for which `self − f · pivot` has no term with `pivot`'s leading key (its
    /// first term): one step of an exact elimination over the basis functions. `None` when
    /// `pivot` is zero or `self` has no such term.
    pub(crate) fn elimination_factor(&self, pivot: &Expr) -> Option<Rational> {
        let (key, lead) = pivot.terms.first()?;
        let at = self.terms.binary_search_by(|(k, _)| k.cmp(key)).ok()?;
        self.terms[at].1.checked_div(lead)
    }

    /// `c · self`.
    pub fn scale(&self, c: Rational) -> Self {
        if c.is_zero() {
            return Self::zero();
        }
        Self {
            terms: self.terms.iter().map(|(k, x)| (*k, x * &c)).collect(),
        }
    }

    /// `self · v` for a polynomial variable: shifts exponents, no re-sorting of coefficients
    /// beyond what the new keys need. For the derivation, whose joints are those of a validated
    /// robot; [`Expr::var`] is the checked way in.
    pub(crate) fn mul_var(&self, v: Var) -> Self {
        #[allow(
            clippy::expect_used,
            reason = "every caller in the crate passes a joint of a validated robot (validation \
                      refuses more than MAX_JOINTS joints) or one read from an expression's keys"
        )]
        let m = Mono::var(v).expect("joint index below MAX_JOINTS");
        Self::from_terms(
            self.terms
                .iter()
                .map(|(k, c)| {
                    (
                        Key {
                            trig: k.trig,
                            mono: k.mono.times(&m),
                        },
                        c.clone(),
                    )
                })
                .collect(),
        )
    }

    /// `self^n`, by repeated squaring.
    ///
    /// # Panics
    /// When a result leaves the canonical form's key capacity: a variable's exponent beyond
    /// 255 or an angle coefficient beyond ±127 (`q1.pow(256)`, `cos(q1)^128`). Products (`*`)
    /// have the same limit. The models of real robots stay far inside it (exponents and
    /// coefficients of at most 2 for every robot in `robots/`).
    pub fn pow(&self, mut n: u32) -> Self {
        let mut result = Self::one();
        let mut base = self.clone();
        while n > 0 {
            if n & 1 == 1 {
                result = &result * &base;
            }
            n >>= 1;
            if n > 0 {
                base = &base * &base;
            }
        }
        result
    }

    /// `self + other`, or `self − other` when `negate`.
    fn merge(&self, other: &Self, negate: bool) -> Self {
        let signed = |c: &Rational| if negate { -c } else { c.clone() };
        let (a, b) = (&self.terms, &other.terms);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                core::cmp::Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                core::cmp::Ordering::Greater => {
                    out.push((b[j].0, signed(&b[j].1)));
                    j += 1;
                }
                core::cmp::Ordering::Equal => {
                    let c = if negate {
                        &a[i].1 - &b[j].1
                    } else {
                        &a[i].1 + &b[j].1
                    };
                    if !c.is_zero() {
                        out.push((a[i].0, c));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend(b[j..].iter().map(|(k, c)| (*k, signed(c))));
        Self { terms: out }
    }

    fn product(&self, other: &Self) -> Self {
        if self.is_zero() || other.is_zero() {
            return Self::zero();
        }
        if let Some(c) = self.as_constant() {
            return other.scale(c);
        }
        if let Some(c) = other.as_constant() {
            return self.scale(c);
        }
        let mut terms = Vec::with_capacity(2 * self.term_count() * other.term_count());
        for (ka, ca) in &self.terms {
            for (kb, cb) in &other.terms {
                let mono = ka.mono.times(&kb.mono);
                let c = ca * cb;
                match ka.trig.product(&kb.trig) {
                    TrigProduct::One(trig) => terms.push((Key { trig, mono }, c)),
                    TrigProduct::Halves(parts) => {
                        let half = &c * &Rational::HALF;
                        for (sign, trig) in parts {
                            match sign {
                                0 => {}
                                1 => terms.push((Key { trig, mono }, half.clone())),
                                _ => terms.push((Key { trig, mono }, -&half)),
                            }
                        }
                    }
                }
            }
        }
        Self::from_terms(terms)
    }
}

impl Add<&Expr> for &Expr {
    type Output = Expr;
    fn add(self, rhs: &Expr) -> Expr {
        self.merge(rhs, false)
    }
}

impl Sub<&Expr> for &Expr {
    type Output = Expr;
    fn sub(self, rhs: &Expr) -> Expr {
        self.merge(rhs, true)
    }
}

impl Mul<&Expr> for &Expr {
    type Output = Expr;
    fn mul(self, rhs: &Expr) -> Expr {
        self.product(rhs)
    }
}

impl Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        self.scale(-Rational::ONE)
    }
}

macro_rules! by_value {
    ($trait:ident, $method:ident) => {
        impl $trait<Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                (&self).$method(&rhs)
            }
        }
        impl $trait<&Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                (&self).$method(rhs)
            }
        }
        impl $trait<Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                self.$method(&rhs)
            }
        }
    };
}

by_value!(Add, add);
by_value!(Sub, sub);
by_value!(Mul, mul);

impl Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        -&self
    }
}

impl core::iter::Sum for Expr {
    fn sum<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        iter.fold(Expr::zero(), |acc, x| acc + x)
    }
}

impl Trig {
    /// This basis function as an expression.
    pub fn to_expr(self) -> Expr {
        let angle = Angle {
            k: self.k,
            quarter: 0,
        };
        if self.sin {
            Expr::sin(angle)
        } else {
            Expr::cos(angle)
        }
    }
}

impl From<Rational> for Expr {
    fn from(c: Rational) -> Self {
        Self::constant(c)
    }
}
