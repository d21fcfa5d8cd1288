//! The keys of an expression's terms: a trigonometric basis function times a monomial.

use super::var::{ANGLE_SLOTS, MAX_JOINTS, SLOTS, Var, add_coefficients};

/// An expression outgrew the fixed-size keys: an angle coefficient beyond
/// ±[`super::var::MAX_COEFFICIENT`] or a monomial exponent beyond 255, the capacity documented on
/// [`super::Expr`].
#[cold]
#[allow(
    clippy::panic,
    reason = "a capacity limit of the representation, reported like `Vec`'s capacity overflow; \
              the models derived from the descriptions in robots/ use |k_i| ≤ 2 and exponents \
              ≤ 2 (test `derived_models_stay_inside_the_key_capacity`)"
)]
pub(crate) fn capacity_overflow() -> ! {
    panic!(
        "expression key capacity exceeded: an angle coefficient beyond ±127 or an exponent beyond 255"
    )
}

/// `cos(k·q)` or `sin(k·q)` in normal form: `k` is zero only for the constant function 1
/// (`sin` false), and otherwise its first non-zero entry is positive.
/// A trigonometric basis function of an [`super::Expr`].
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Trig {
    pub(crate) k: [i8; ANGLE_SLOTS],
    pub(crate) sin: bool,
}

impl Trig {
    /// The angle's integer coefficients of the joints (0-based).
    pub fn coefficients(&self) -> &[i8; MAX_JOINTS] {
        self.k.first_chunk().unwrap_or(&[0; MAX_JOINTS])
    }

    /// The angle's integer coefficients of the constant angles (0-based).
    pub fn constant_coefficients(&self) -> &[i8] {
        &self.k[MAX_JOINTS..]
    }

    /// `true` if the angle involves no joint: the basis function is a constant (a function of
    /// constant angles only).
    pub fn is_constant(&self) -> bool {
        self.k[..MAX_JOINTS].iter().all(|&x| x == 0)
    }

    /// `true` for `sin(k·q)`, `false` for `cos(k·q)`.
    pub fn is_sin(&self) -> bool {
        self.sin
    }

    /// An identifier for generated code, joints 1-based: `c3` = cos q3, `s3_4` = sin(q3 + q4),
    /// `c4_m5` = cos(q4 − q5), `c2x3` = cos 2q3; constant angles as `f1`, `f2`, …:
    /// `c3_f1` = cos(q3 + φ1).
    pub fn ident(&self) -> String {
        let parts: Vec<String> = (0..ANGLE_SLOTS)
            .filter(|&i| self.k[i] != 0)
            .map(|i| {
                let k = self.k[i];
                let sign = if k < 0 { "m" } else { "" };
                let times = if k.unsigned_abs() > 1 {
                    format!("{}x", k.unsigned_abs())
                } else {
                    String::new()
                };
                if i < MAX_JOINTS {
                    format!("{sign}{times}{}", i + 1)
                } else {
                    format!("{sign}{times}f{}", i - MAX_JOINTS + 1)
                }
            })
            .collect();
        format!("{}{}", if self.sin { "s" } else { "c" }, parts.join("_"))
    }

    /// The constant 1 = cos(0).
    pub const ONE: Self = Self {
        k: [0; ANGLE_SLOTS],
        sin: false,
    };

    /// `true` for the constant 1.
    pub fn is_one(&self) -> bool {
        *self == Self::ONE
    }

    /// Brings `cos(k·q)` or `sin(k·q)` to normal form, returning the sign it picks up
    /// (`0` for `sin 0 = 0`). Coefficients are within ±127, so negating them stays in range.
    pub(crate) fn normalize(mut k: [i8; ANGLE_SLOTS], sin: bool) -> (i8, Self) {
        match k.iter().find(|&&x| x != 0) {
            None if sin => (0, Self::ONE),
            None => (1, Self::ONE),
            Some(&first) if first < 0 => {
                for x in &mut k {
                    *x = x.wrapping_neg();
                }
                // cos(−x) = cos x, sin(−x) = −sin x.
                (if sin { -1 } else { 1 }, Self { k, sin })
            }
            Some(_) => (1, Self { k, sin }),
        }
    }

    /// `self · other` by the product-to-sum formulas: `One(t)` when a factor is the constant 1,
    /// else `Halves` — two basis functions, each with a coefficient of ±½ or 0 (the sign given).
    ///
    /// # Panics
    /// Beyond the key capacity ([`capacity_overflow`]).
    pub(crate) fn product(&self, other: &Self) -> TrigProduct {
        if self.is_one() {
            return TrigProduct::One(*other);
        }
        if other.is_one() {
            return TrigProduct::One(*self);
        }
        let mut plus = self.k;
        let mut minus = self.k;
        for i in 0..ANGLE_SLOTS {
            let (Some(p), Some(m)) = (
                add_coefficients(self.k[i], other.k[i]),
                add_coefficients(self.k[i], other.k[i].wrapping_neg()),
            ) else {
                capacity_overflow()
            };
            (plus[i], minus[i]) = (p, m);
        }
        // (sign of the cos/sin(A−B) part, sign of the (A+B) part, result is sin)
        let (s_minus, s_plus, sin) = match (self.sin, other.sin) {
            (false, false) => (1, 1, false), // cos A cos B = ½cos(A−B) + ½cos(A+B)
            (true, true) => (1, -1, false),  // sin A sin B = ½cos(A−B) − ½cos(A+B)
            (true, false) => (1, 1, true),   // sin A cos B = ½sin(A−B) + ½sin(A+B)
            (false, true) => (-1, 1, true),  // cos A sin B = −½sin(A−B) + ½sin(A+B)
        };
        let (n_minus, t_minus) = Self::normalize(minus, sin);
        let (n_plus, t_plus) = Self::normalize(plus, sin);
        TrigProduct::Halves([(s_minus * n_minus, t_minus), (s_plus * n_plus, t_plus)])
    }
}

/// The product of two basis functions ([`Trig::product`]).
pub(crate) enum TrigProduct {
    /// One basis function, coefficient 1.
    One(Trig),
    /// Two basis functions with coefficients `sign · ½` (`sign` in −1, 0, 1).
    Halves([(i8, Trig); 2]),
}

/// A monomial: the exponent of every polynomial variable.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub(crate) struct Mono {
    pub e: [u8; SLOTS],
}

impl Mono {
    pub const ONE: Self = Self { e: [0; SLOTS] };

    /// The monomial `v`; `None` for a joint index beyond the keys.
    pub fn var(v: Var) -> Option<Self> {
        let mut m = Self::ONE;
        m.e[v.slot()?] = 1;
        Some(m)
    }

    /// # Panics
    /// Beyond the key capacity ([`capacity_overflow`]).
    pub fn times(&self, other: &Self) -> Self {
        let mut e = self.e;
        for (a, b) in e.iter_mut().zip(other.e) {
            *a = a.checked_add(b).unwrap_or_else(|| capacity_overflow());
        }
        Self { e }
    }

    /// `true` for the constant 1.
    pub fn is_one(&self) -> bool {
        self.e.iter().all(|&x| x == 0)
    }

    /// The variables with non-zero exponents, in slot order.
    pub fn factors(&self) -> impl Iterator<Item = (Var, u8)> + '_ {
        self.e
            .iter()
            .enumerate()
            .filter(|(_, e)| **e > 0)
            .map(|(slot, e)| (Var::from_slot(slot), *e))
    }
}

/// A term's key: which monomial times which trigonometric basis function.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub(crate) struct Key {
    pub trig: Trig,
    pub mono: Mono,
}
