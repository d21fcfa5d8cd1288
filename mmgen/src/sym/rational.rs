//! Exact rational numbers of any size, the coefficients of every symbolic expression.
//!
//! A [`Rational`] is `num / den` in lowest terms with `den > 0`. Like FLINT's `fmpz`, it has two
//! representations: a *small* one with `i128` parts, used whenever both parts fit (every
//! coefficient of a description written with a few significant digits), and a *big* one with
//! arbitrary-precision parts ([`num_bigint::BigInt`]) for the rare results that outgrow it.
//! Arithmetic tries the `i128` path first and redoes the operation exactly on big integers
//! when a checked step overflows; a big result that fits again comes back to the small form.
//! No operation overflows, and none rounds.
//!
//! **Invariants**, upheld by every constructor: lowest terms, `den > 0`, zero is `0/1`; the small
//! form holds exactly the values whose parts satisfy `|num| ≤ i128::MAX` and `den ≤ i128::MAX`
//! (so negation and absolute value never leave it), and the big form holds every other value.
//! Each value therefore has one representation, and the derived `==` and `Hash` are value
//! equality; `Ord` compares values.

use core::cmp::Ordering;
use core::fmt;
use core::num::NonZeroU128;
use core::ops::{Add, AddAssign, Mul, Neg, Sub};

use num_bigint::{BigInt, BigUint, Sign};
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// An exact rational number `num / den` in lowest terms with `den > 0`.
///
/// ```
/// use mmgen::Rational;
/// let l4 = Rational::parse_decimal("0.184").unwrap();
/// assert_eq!(l4, Rational::new(23, 125).unwrap());
/// assert_eq!(l4.to_string(), "23/125");
/// // 17 significant digits, as xacro writes them, stay exact:
/// let x = Rational::parse_decimal("0.16249999999999998").unwrap();
/// assert_eq!(x.to_string(), "8124999999999999/50000000000000000");
/// // Products grow past 128 bits and come back when they shrink again:
/// let big = &(&x * &x) * &x;
/// assert_eq!(&(&big * &x.recip().unwrap()) * &x.recip().unwrap(), x);
/// ```
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Rational(Repr);

#[derive(Clone, PartialEq, Eq, Hash)]
enum Repr {
    /// `|num| ≤ i128::MAX`, `0 < den ≤ i128::MAX`, `gcd(|num|, den) = 1`, `den = 1` for zero.
    Small { num: i128, den: NonZeroU128 },
    /// The same in big integers, for values whose parts do not both fit the small form.
    Big(Box<Big>),
}

#[derive(Clone, PartialEq, Eq, Hash)]
struct Big {
    num: BigInt,
    /// Positive.
    den: BigInt,
}

/// Zero. Written out because a derived default would be the invalid `0/0`.
impl Default for Rational {
    fn default() -> Self {
        Self::ZERO
    }
}

/// Why a decimal literal could not be read as an exact [`Rational`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DecimalError {
    /// The text is not a decimal number (`[+-]digits[.digits][e[+-]digits]`).
    #[error("`{0}` is not a decimal number")]
    Syntax(String),
    /// A non-zero number whose exponent lies beyond ±[`MAX_DECIMAL_EXPONENT`]: exact, its digits
    /// would run to thousands, and no physical quantity in SI units is that large or small
    /// (doubles span 10^±308).
    #[error("`{0}` has an exponent beyond ±{MAX_DECIMAL_EXPONENT}")]
    Exponent(String),
}

/// The largest decimal exponent [`Rational::parse_decimal`] accepts on a non-zero number.
pub const MAX_DECIMAL_EXPONENT: i64 = 1000;

fn gcd64(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

fn gcd(a: u128, b: u128) -> u128 {
    // Coefficients are almost always small: 64-bit division is a single instruction, while
    // 128-bit division is a library call.
    if let (Ok(a), Ok(b)) = (u64::try_from(a), u64::try_from(b)) {
        return u128::from(gcd64(a, b));
    }
    // Beyond 64 bits, binary GCD (Stein): shifts and subtractions, back to 64-bit Euclid as
    // soon as both fit.
    let (mut a, mut b) = (a, b);
    if a == 0 || b == 0 {
        return a | b;
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            core::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
        if let (Ok(x), Ok(y)) = (u64::try_from(a), u64::try_from(b)) {
            return u128::from(gcd64(x, y)) << shift;
        }
    }
}

/// The denominator 1.
const DEN_ONE: NonZeroU128 = NonZeroU128::MIN;

impl Rational {
    /// Zero, `0/1`.
    pub const ZERO: Self = Self(Repr::Small {
        num: 0,
        den: DEN_ONE,
    });
    /// One, `1/1`.
    pub const ONE: Self = Self(Repr::Small {
        num: 1,
        den: DEN_ONE,
    });
    /// One half, `1/2`.
    pub const HALF: Self = Self(Repr::Small {
        num: 1,
        den: DEN_ONE.saturating_add(1),
    });

    /// The small form of `num / den`, already in lowest terms with `0 < den`; `None` if a part
    /// is out of the small form's range.
    fn small_reduced(num: i128, den: u128) -> Option<Self> {
        if num == i128::MIN || den > i128::MAX as u128 {
            return None;
        }
        Some(Self(Repr::Small {
            num,
            den: NonZeroU128::new(den)?,
        }))
    }

    /// `num / den` for big parts, reduced and brought to its canonical form (`den ≠ 0`).
    fn from_big(num: BigInt, den: BigInt) -> Self {
        let g = num.gcd(&den);
        let (mut num, mut den) = if g.is_one() {
            (num, den)
        } else {
            (num / &g, den / &g)
        };
        if den.is_negative() {
            num = -num;
            den = -den;
        }
        if num.is_zero() {
            return Self::ZERO;
        }
        if let (Some(n), Some(d)) = (num.to_i128(), den.to_u128())
            && let Some(small) = Self::small_reduced(n, d)
        {
            return small;
        }
        Self(Repr::Big(Box::new(Big { num, den })))
    }

    /// The parts as big integers.
    fn to_big(&self) -> (BigInt, BigInt) {
        match &self.0 {
            Repr::Small { num, den } => (BigInt::from(*num), BigInt::from(den.get())),
            Repr::Big(b) => (b.num.clone(), b.den.clone()),
        }
    }

    /// `num / den` reduced to lowest terms; `None` when `den == 0`.
    pub fn new(num: i128, den: i128) -> Option<Self> {
        if den == 0 {
            return None;
        }
        let g = gcd(num.unsigned_abs(), den.unsigned_abs());
        let (n, d) = (num.unsigned_abs() / g, den.unsigned_abs() / g);
        if n == 0 {
            return Some(Self::ZERO);
        }
        let negative = (num < 0) != (den < 0);
        if let Ok(n) = i128::try_from(n)
            && let Some(small) = Self::small_reduced(if negative { -n } else { n }, d)
        {
            return Some(small);
        }
        // Only parts of magnitude 2^127 (from `i128::MIN`) get here.
        let n = BigInt::from(n);
        Some(Self::from_big(
            if negative { -n } else { n },
            BigInt::from(d),
        ))
    }

    /// The integer `n` as a rational.
    pub fn integer(n: i128) -> Self {
        Self::small_reduced(n, 1).unwrap_or_else(|| Self::from_big(n.into(), BigInt::one()))
    }

    /// The value as an `i128` when it is an integer in that range.
    pub fn to_i128(&self) -> Option<i128> {
        match &self.0 {
            Repr::Small { num, den } if den.get() == 1 => Some(*num),
            // A big value is an integer in i128's range only for i128::MIN.
            Repr::Small { .. } | Repr::Big(_) => {
                let (num, den) = self.to_big();
                if den.is_one() { num.to_i128() } else { None }
            }
        }
    }

    /// `self mod m` in `0..m` when the value is an integer (of any size), else `None`.
    pub fn integer_rem_euclid(&self, m: u8) -> Option<u8> {
        if !self.is_integer() || m == 0 {
            return None;
        }
        let (num, _) = self.to_big();
        num.mod_floor(&BigInt::from(m)).to_u8()
    }

    /// `true` for the big form (for tests of the representation).
    #[cfg(test)]
    fn is_big(&self) -> bool {
        matches!(self.0, Repr::Big(_))
    }

    /// `true` for `0/1`.
    pub fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small { num: 0, .. })
    }

    /// `true` when the denominator is 1.
    pub fn is_integer(&self) -> bool {
        match &self.0 {
            Repr::Small { den, .. } => den.get() == 1,
            Repr::Big(b) => b.den.is_one(),
        }
    }

    /// −1, 0 or 1.
    pub fn signum(&self) -> i8 {
        match &self.0 {
            Repr::Small { num, .. } => num.signum() as i8,
            Repr::Big(b) => match b.num.sign() {
                Sign::Minus => -1,
                Sign::NoSign => 0,
                Sign::Plus => 1,
            },
        }
    }

    /// The absolute value.
    pub fn abs(&self) -> Self {
        match &self.0 {
            Repr::Small { num, den } => Self(Repr::Small {
                num: num.abs(),
                den: *den,
            }),
            Repr::Big(b) => Self(Repr::Big(Box::new(Big {
                num: b.num.abs(),
                den: b.den.clone(),
            }))),
        }
    }

    /// `self + rhs` with `i128` parts, or `None` if a step overflows.
    fn small_add(a: i128, da: u128, b: i128, db: u128) -> Option<Self> {
        if da == 1 && db == 1 {
            return Self::small_reduced(a.checked_add(b)?, 1);
        }
        // Dividing by the gcd of the denominators first keeps intermediates small.
        let g = gcd(da, db);
        let (da_g, db_g) = (i128::try_from(da / g).ok()?, i128::try_from(db / g).ok()?);
        let num = a.checked_mul(db_g)?.checked_add(b.checked_mul(da_g)?)?;
        let den = i128::try_from(da).ok()?.checked_mul(db_g)?;
        Self::new(num, den)
    }

    /// `self · rhs` with `i128` parts, or `None` if a step overflows.
    fn small_mul(a: i128, da: u128, b: i128, db: u128) -> Option<Self> {
        if da == 1 && db == 1 {
            return Self::small_reduced(a.checked_mul(b)?, 1);
        }
        // Cross-reduce before multiplying so the product is already in lowest terms.
        let g1 = gcd(a.unsigned_abs(), db).max(1);
        let g2 = gcd(b.unsigned_abs(), da).max(1);
        let num = (a / g1 as i128).checked_mul(b / g2 as i128)?;
        let den = (da / g2).checked_mul(db / g1)?;
        Self::small_reduced(num, den)
    }

    /// `1 / self`, or `None` for zero.
    pub fn recip(&self) -> Option<Self> {
        match &self.0 {
            Repr::Small { num: 0, .. } => None,
            Repr::Small { num, den } => {
                let den = den.get() as i128;
                let (n, d) = if *num < 0 { (-den, -num) } else { (den, *num) };
                Self::small_reduced(n, d as u128)
            }
            Repr::Big(b) => Some(Self::from_big(b.den.clone(), b.num.clone())),
        }
    }

    /// `self / rhs`, or `None` when `rhs` is zero.
    pub fn checked_div(&self, rhs: &Self) -> Option<Self> {
        Some(self * &rhs.recip()?)
    }

    /// `self^exp` for any integer exponent, or `None` for `0^negative`. The result has about
    /// `|exp|` times the digits of `self`: callers bound the exponent.
    pub fn checked_pow(&self, exp: i32) -> Option<Self> {
        let mut base = if exp < 0 { self.recip()? } else { self.clone() };
        let mut e = exp.unsigned_abs();
        let mut result = Self::ONE;
        // Square-and-multiply: O(log e) steps, so a huge exponent of ±1 is cheap.
        while e > 0 {
            if e & 1 == 1 {
                result = &result * &base;
            }
            e >>= 1;
            if e > 0 {
                base = &base * &base;
            }
        }
        Some(result)
    }

    /// The number of bits of the numerator and the denominator together: the size of the
    /// value, for callers that bound it.
    pub fn bits(&self) -> u64 {
        match &self.0 {
            Repr::Small { num, den } => {
                u64::from(128 - num.unsigned_abs().leading_zeros())
                    + u64::from(128 - den.get().leading_zeros())
            }
            Repr::Big(b) => b.num.bits() + b.den.bits(),
        }
    }

    /// The exact square root, if it is rational.
    pub fn sqrt(&self) -> Option<Self> {
        if self.signum() < 0 {
            return None;
        }
        let (num, den) = self.to_big();
        let (rn, rd) = (num.sqrt(), den.sqrt());
        (&rn * &rn == num && &rd * &rd == den).then(|| Self::from_big(rn, rd))
    }

    /// The exact decimal expansion (`23/125` → `"0.184"`) when the denominator has no prime
    /// factors but 2 and 5, else `None`.
    pub fn to_decimal(&self) -> Option<String> {
        let (num, den) = self.to_big();
        let (two, five) = (BigInt::from(2u8), BigInt::from(5u8));
        let (mut twos, mut fives, mut d) = (0u32, 0u32, den);
        while d.is_even() {
            d /= &two;
            twos += 1;
        }
        while (&d % &five).is_zero() {
            d /= &five;
            fives += 1;
        }
        if !d.is_one() {
            return None;
        }
        let digits = twos.max(fives);
        // num/den = num · 2^(digits−twos) · 5^(digits−fives) / 10^digits.
        let scale = two.pow(digits - twos) * five.pow(digits - fives);
        let scaled = (num.abs() * scale).to_string();
        let sign = if num.is_negative() { "-" } else { "" };
        let digits = digits as usize;
        if digits == 0 {
            return Some(format!("{sign}{scaled}"));
        }
        let padded = format!("{scaled:0>width$}", width = digits + 1);
        let (int, frac) = padded.split_at(padded.len() - digits);
        Some(format!("{sign}{int}.{frac}"))
    }

    /// Reads an integer literal of any length in `radix` (2 to 36, an optional sign first);
    /// `None` if the text is not one.
    pub fn parse_integer(text: &str, radix: u32) -> Option<Self> {
        if let Ok(n) = i128::from_str_radix(text, radix) {
            return Some(Self::integer(n));
        }
        if !(2..=36).contains(&radix) {
            return None;
        }
        let n = <BigInt as num_traits::Num>::from_str_radix(text, radix).ok()?;
        Some(Self::from_big(n, BigInt::one()))
    }

    /// Reads a decimal literal exactly: `0.184` is `23/125`, `-9.81` is `-981/100`,
    /// `1.5e-3` is `3/2000`, and `0.16249999999999998` keeps all its 17 digits. Underscores
    /// between digits (TOML style) are ignored.
    ///
    /// # Errors
    /// [`DecimalError::Syntax`] for text that is not a decimal number, and
    /// [`DecimalError::Exponent`] for a non-zero number whose exponent lies beyond
    /// ±[`MAX_DECIMAL_EXPONENT`].
    pub fn parse_decimal(text: &str) -> Result<Self, DecimalError> {
        let syntax = || DecimalError::Syntax(text.to_owned());
        let cleaned: String = text.chars().filter(|&c| c != '_').collect();
        let (negative, rest) = match cleaned.as_bytes().first() {
            Some(b'-') => (true, &cleaned[1..]),
            Some(b'+') => (false, &cleaned[1..]),
            _ => (false, &cleaned[..]),
        };
        let (mantissa, exponent) = match rest.find(['e', 'E']) {
            Some(i) => {
                let digits = &rest[i + 1..];
                let unsigned = digits.strip_prefix(['+', '-']).unwrap_or(digits);
                if unsigned.is_empty() || !unsigned.bytes().all(|b| b.is_ascii_digit()) {
                    return Err(syntax());
                }
                // An exponent too large for i64 is kept as "huge": fine for a zero mantissa,
                // out of range otherwise.
                let e: i64 = digits.parse().unwrap_or(if digits.starts_with('-') {
                    i64::MIN / 2
                } else {
                    i64::MAX / 2
                });
                (&rest[..i], e)
            }
            None => (rest, 0),
        };
        let (int_part, frac_part) = match mantissa.split_once('.') {
            Some((i, f)) => (i, f),
            None => (mantissa, ""),
        };
        let all_digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
        if int_part.is_empty() && frac_part.is_empty()
            || !all_digits(int_part)
            || !all_digits(frac_part)
        {
            return Err(syntax());
        }
        // Digits without leading zeros and without trailing zeros; the stripped trailing zeros
        // move into the decimal exponent.
        let all = format!("{int_part}{frac_part}");
        let significant = all.trim_start_matches('0');
        let trimmed = significant.trim_end_matches('0');
        if trimmed.is_empty() {
            return Ok(Self::ZERO);
        }
        if !(-MAX_DECIMAL_EXPONENT..=MAX_DECIMAL_EXPONENT).contains(&exponent) {
            return Err(DecimalError::Exponent(text.to_owned()));
        }
        // |exponent| ≤ 1000 and the lengths are those of a string, so no overflow here.
        let scale = exponent - frac_part.len() as i64 + (significant.len() - trimmed.len()) as i64;
        let ten_pow = |k: i64| BigInt::from(10u8).pow(k.unsigned_abs() as u32);
        let num = match trimmed.parse::<i128>() {
            Ok(n) => BigInt::from(n),
            Err(_) => trimmed.parse::<BigInt>().map_err(|_| syntax())?,
        };
        let num = if negative { -num } else { num };
        if scale >= 0 {
            if let (Some(n), Some(p)) = (num.to_i128(), 10i128.checked_pow(scale as u32))
                && let Some(v) = n.checked_mul(p)
            {
                return Ok(Self::integer(v));
            }
            Ok(Self::from_big(num * ten_pow(scale), BigInt::one()))
        } else {
            if let (Some(n), Some(d)) = (num.to_i128(), 10i128.checked_pow((-scale) as u32)) {
                return Ok(Self::new(n, d).unwrap_or(Self::ZERO));
            }
            Ok(Self::from_big(num, ten_pow(scale)))
        }
    }

    /// The nearest `f64` (round half to even, overflow to ±∞, gradual underflow), computed
    /// exactly from the integer parts.
    pub fn to_f64(&self) -> f64 {
        if let Repr::Small { num, den } = &self.0
            && num.unsigned_abs() < (1 << 53)
            && den.get() < (1 << 53)
        {
            // Both parts are exact doubles, and IEEE division rounds correctly.
            return *num as f64 / den.get() as f64;
        }
        let (num, den) = self.to_big();
        let magnitude = ratio_to_f64(num.magnitude(), den.magnitude());
        if num.is_negative() {
            -magnitude
        } else {
            magnitude
        }
    }
}

/// Correctly rounded `n / d` (`d > 0`) for parts of any size.
fn ratio_to_f64(n: &BigUint, d: &BigUint) -> f64 {
    if n.is_zero() {
        return 0.0;
    }
    // e = ⌊log2(n/d)⌋: n/d lies in (2^(e0−1), 2^(e0+1)) for e0 = bits(n) − bits(d).
    let e0 = n.bits() as i64 - d.bits() as i64;
    let at_least = |e: i64| {
        if e >= 0 {
            *n >= d << (e as u64)
        } else {
            n << (e.unsigned_abs()) >= *d
        }
    };
    let e = if at_least(e0) { e0 } else { e0 - 1 };
    if e > 1023 {
        return f64::INFINITY;
    }
    if e < -1076 {
        // Below half the smallest subnormal, 2^-1075.
        return 0.0;
    }
    // The weight of the last mantissa bit: 53 significant bits for normal numbers, the fixed
    // 2^-1074 for subnormal ones.
    let lsb = (e - 52).max(-1074);
    let (scaled_n, scaled_d) = if lsb <= 0 {
        (n << lsb.unsigned_abs(), d.clone())
    } else {
        (n.clone(), d << (lsb as u64))
    };
    let (q, r) = scaled_n.div_rem(&scaled_d);
    let mut q = q.to_u64().unwrap_or(u64::MAX);
    // Round half to even on the exact remainder.
    let twice = r << 1u8;
    if twice > scaled_d || (twice == scaled_d && q & 1 == 1) {
        q += 1;
    }
    compose(q, lsb)
}

/// `q · 2^lsb` as an `f64`, exactly, for `q ≤ 2^53` and an `lsb` at which the product is
/// representable (or overflows to ∞).
fn compose(mut q: u64, mut lsb: i64) -> f64 {
    if q == 0 {
        return 0.0;
    }
    if q == 1 << 53 {
        // Rounding carried into a new binade.
        (q, lsb) = (q >> 1, lsb + 1);
    }
    let bits = i64::from(64 - q.leading_zeros());
    let top = lsb + bits - 1;
    if top > 1023 {
        return f64::INFINITY;
    }
    if top < -1022 {
        // Subnormal: lsb is −1074 and q < 2^52, which is exactly the bit pattern.
        return f64::from_bits(q);
    }
    let mantissa = (q << (53 - bits)) & ((1 << 52) - 1);
    f64::from_bits((((top + 1023) as u64) << 52) | mantissa)
}

impl Add<&Rational> for &Rational {
    type Output = Rational;
    fn add(self, rhs: &Rational) -> Rational {
        if let (Repr::Small { num: a, den: da }, Repr::Small { num: b, den: db }) =
            (&self.0, &rhs.0)
            && let Some(sum) = Rational::small_add(*a, da.get(), *b, db.get())
        {
            return sum;
        }
        let ((a, da), (b, db)) = (self.to_big(), rhs.to_big());
        Rational::from_big(a * &db + b * &da, da * db)
    }
}

impl Mul<&Rational> for &Rational {
    type Output = Rational;
    fn mul(self, rhs: &Rational) -> Rational {
        if let (Repr::Small { num: a, den: da }, Repr::Small { num: b, den: db }) =
            (&self.0, &rhs.0)
            && let Some(product) = Rational::small_mul(*a, da.get(), *b, db.get())
        {
            return product;
        }
        let ((a, da), (b, db)) = (self.to_big(), rhs.to_big());
        Rational::from_big(a * b, da * db)
    }
}

impl Neg for &Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        match &self.0 {
            // |num| ≤ i128::MAX, so the negation stays in range.
            Repr::Small { num, den } => Rational(Repr::Small {
                num: -num,
                den: *den,
            }),
            Repr::Big(b) => Rational(Repr::Big(Box::new(Big {
                num: -&b.num,
                den: b.den.clone(),
            }))),
        }
    }
}

impl Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        -&self
    }
}

impl Sub<&Rational> for &Rational {
    type Output = Rational;
    fn sub(self, rhs: &Rational) -> Rational {
        self + &-rhs
    }
}

impl AddAssign<&Rational> for Rational {
    fn add_assign(&mut self, rhs: &Rational) {
        *self = &*self + rhs;
    }
}

/// The by-value forms of a binary operator, by reference underneath.
macro_rules! by_value {
    ($trait:ident, $method:ident) => {
        impl $trait<Rational> for Rational {
            type Output = Rational;
            fn $method(self, rhs: Rational) -> Rational {
                (&self).$method(&rhs)
            }
        }
        impl $trait<&Rational> for Rational {
            type Output = Rational;
            fn $method(self, rhs: &Rational) -> Rational {
                (&self).$method(rhs)
            }
        }
        impl $trait<Rational> for &Rational {
            type Output = Rational;
            fn $method(self, rhs: Rational) -> Rational {
                self.$method(&rhs)
            }
        }
    };
}

by_value!(Add, add);
by_value!(Sub, sub);
by_value!(Mul, mul);

impl From<i64> for Rational {
    fn from(n: i64) -> Self {
        Self::integer(i128::from(n))
    }
}

impl From<i128> for Rational {
    fn from(n: i128) -> Self {
        Self::integer(n)
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> Ordering {
        if let (Repr::Small { num: a, den: da }, Repr::Small { num: b, den: db }) =
            (&self.0, &other.0)
            && let (Some(x), Some(y)) = (
                a.checked_mul(db.get() as i128),
                b.checked_mul(da.get() as i128),
            )
        {
            return x.cmp(&y);
        }
        let ((a, da), (b, db)) = (self.to_big(), other.to_big());
        (a * db).cmp(&(b * da))
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Repr::Small { num, den } if den.get() == 1 => write!(f, "{num}"),
            Repr::Small { num, den } => write!(f, "{num}/{den}"),
            Repr::Big(b) if b.den.is_one() => write!(f, "{}", b.num),
            Repr::Big(b) => write!(f, "{}/{}", b.num, b.den),
        }
    }
}

/// As `Display`, so that test failures and derived `Debug` output read as numbers.
impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use std::hash::{BuildHasher, BuildHasherDefault, DefaultHasher};

    use super::*;

    fn q(n: i128, d: i128) -> Rational {
        Rational::new(n, d).unwrap()
    }

    fn dec(text: &str) -> Rational {
        Rational::parse_decimal(text).unwrap()
    }

    fn hash(x: &Rational) -> u64 {
        BuildHasherDefault::<DefaultHasher>::default().hash_one(x)
    }

    #[test]
    fn decimals_parse_exactly() {
        for (text, expected) in [
            ("0.184", q(23, 125)),
            ("-9.81", q(-981, 100)),
            ("3.150", q(63, 20)),
            ("1.5e-3", q(3, 2000)),
            ("2E2", q(200, 1)),
            ("1_000.5", q(2001, 2)),
            ("+0.0", Rational::ZERO),
            ("-0", Rational::ZERO),
            (".5", q(1, 2)),
            (
                "0.9000000000000000000000000000000000000000000000000",
                q(9, 10),
            ),
            (
                "1234500000000000000000000000000000000000e-30",
                q(1_234_500_000, 1),
            ),
            ("0e99999999999", Rational::ZERO),
            ("0.0e-99999999999999999999", Rational::ZERO),
            ("7.", q(7, 1)),
            // 17 significant digits, as xacro prints doubles.
            (
                "0.16249999999999998",
                q(8_124_999_999_999_999, 50_000_000_000_000_000),
            ),
            // 4e-45 = 1/(25·10^43): a denominator beyond i128.
            (
                "4e-45",
                Rational::ONE
                    .checked_div(&(&Rational::integer(25) * &dec("1e43")))
                    .unwrap(),
            ),
        ] {
            assert_eq!(Rational::parse_decimal(text), Ok(expected), "{text}");
        }
        for bad in ["", "-", "1.2.3", "abc", "1e", "0x10", "1e+-2"] {
            assert!(
                matches!(Rational::parse_decimal(bad), Err(DecimalError::Syntax(_))),
                "{bad}"
            );
        }
        for far in ["1e1001", "-2.5e-1001", "1e99999999999999999999"] {
            assert!(
                matches!(Rational::parse_decimal(far), Err(DecimalError::Exponent(_))),
                "{far}"
            );
        }
    }

    #[test]
    fn long_decimals_take_the_big_form_exactly() {
        // 10^-60 and a 60-digit numerator: both beyond i128.
        let tiny = dec("1e-60");
        assert!(tiny.is_big());
        assert_eq!(tiny.to_string(), format!("1/1{}", "0".repeat(60)));
        let long = dec("123456789012345678901234567890123456789012345678901234567890");
        assert!(long.is_big());
        assert_eq!(
            long.to_string(),
            "123456789012345678901234567890123456789012345678901234567890"
        );
        let x = dec("-3.1415926535897932384626433832795028841971693993751");
        assert_eq!(
            x.to_decimal().as_deref(),
            Some("-3.1415926535897932384626433832795028841971693993751")
        );
        // 10^1000 has 3322 bits, and the denominator 1 one.
        assert_eq!(dec("1e1000").bits(), 3323);
    }

    #[test]
    fn decimal_expansions_are_exact_or_absent() {
        assert_eq!(q(23, 125).to_decimal().as_deref(), Some("0.184"));
        assert_eq!(q(-981, 100).to_decimal().as_deref(), Some("-9.81"));
        assert_eq!(q(1, 20).to_decimal().as_deref(), Some("0.05"));
        assert_eq!(q(180, 1).to_decimal().as_deref(), Some("180"));
        assert_eq!(q(-1, 1024).to_decimal().as_deref(), Some("-0.0009765625"));
        assert_eq!(q(1, 3).to_decimal(), None);
    }

    #[test]
    fn arithmetic_is_reduced() {
        assert_eq!(&q(1, 6) + &q(1, 3), q(1, 2));
        assert_eq!(&q(1, 6) - &q(1, 6), Rational::ZERO);
        assert_eq!(&q(-2, 3) * &q(9, 4), q(-3, 2));
        assert_eq!(q(1, 2).checked_div(&q(-1, 4)), Some(q(-2, 1)));
        assert_eq!(q(2, 3).checked_pow(-2), Some(q(9, 4)));
        assert_eq!(q(-1, 1).checked_pow(i32::MAX), Some(q(-1, 1)));
        assert_eq!(q(3, 2).checked_pow(5), Some(q(243, 32)));
        assert_eq!(Rational::ZERO.recip(), None);
        assert_eq!(Rational::ZERO.checked_pow(-1), None);
        assert_eq!(q(3, -6), q(-1, 2));
        assert_eq!(Rational::new(1, 0), None);
        assert_eq!(q(9, 4).sqrt(), Some(q(3, 2)));
        assert_eq!(q(2, 1).sqrt(), None);
        assert_eq!(q(-4, 1).sqrt(), None);
        assert_eq!(Rational::HALF, q(1, 2));
        assert_eq!(q(-3, 1).integer_rem_euclid(4), Some(1));
        assert_eq!(dec("1e50").integer_rem_euclid(4), Some(0));
        assert_eq!((&dec("1e50") + &q(3, 1)).integer_rem_euclid(4), Some(3));
        assert_eq!(q(1, 2).integer_rem_euclid(4), None);
        assert_eq!(Rational::parse_integer("-ff", 16), Some(q(-255, 1)));
        assert_eq!(
            Rational::parse_integer("99999999999999999999999999999999999999999", 10),
            Some(&dec("1e41") - &Rational::ONE)
        );
        assert_eq!(Rational::parse_integer("12a", 10), None);
    }

    #[test]
    fn results_outgrow_i128_and_come_back() {
        let max = Rational::integer(i128::MAX);
        let past = &max + &Rational::ONE;
        assert!(past.is_big());
        assert_eq!(past.to_string(), "170141183460469231731687303715884105728");
        assert_eq!(&past - &Rational::ONE, max);
        assert!(!(&past - &Rational::ONE).is_big());
        // i128::MIN itself is outside the small form (its negation would not fit).
        let min = Rational::integer(i128::MIN);
        assert!(min.is_big());
        assert_eq!(-&min, past);
        assert_eq!(min.to_i128(), Some(i128::MIN));
        assert_eq!(q(i128::MIN, 2), Rational::integer(i128::MIN / 2));
        assert_eq!(Rational::new(i128::MIN, i128::MIN), Some(Rational::ONE));
        // 2^200 / 2^199 = 2; (1/3)^100 · 3^100 = 1.
        let two = Rational::integer(2);
        assert_eq!(
            two.checked_pow(200)
                .unwrap()
                .checked_div(&two.checked_pow(199).unwrap()),
            Some(two.clone())
        );
        let third = q(1, 3).checked_pow(100).unwrap();
        assert!(third.is_big());
        assert_eq!(
            &third * &Rational::integer(3).checked_pow(100).unwrap(),
            Rational::ONE
        );
        // Sums of big values cancelling to small ones.
        let x = dec("0.16249999999999998");
        let cube = &(&x * &x) * &x;
        assert!(cube.is_big());
        assert_eq!(&(&cube + &Rational::ONE) - &cube, Rational::ONE);
        assert_eq!(&cube - &cube, Rational::ZERO);
        assert!(!(&cube - &cube).is_big());
    }

    #[test]
    fn equal_values_have_equal_representations_and_hashes() {
        let direct = q(i128::MAX - 2, 7);
        let past = &(&Rational::integer(i128::MAX) + &Rational::integer(5)) * &q(1, 7);
        let back = &past - &q(7, 7);
        assert!(past.is_big());
        assert!(!back.is_big());
        assert_eq!(back, direct);
        assert_eq!(hash(&back), hash(&direct));
        // The same big value reached two ways.
        let a = &dec("1e-60") * &dec("1e-70");
        let b = Rational::ONE.checked_div(&dec("1e130")).unwrap();
        assert_eq!(a, b);
        assert_eq!(hash(&a), hash(&b));
        assert_eq!(a.cmp(&b), Ordering::Equal);
    }

    #[test]
    fn ordering_is_exact_across_representations() {
        assert!(q(1, 3) < q(1, 2));
        assert!(q(-1, 2) < q(-1, 3));
        let big = i128::MAX / 3;
        let a = q(big, big - 1);
        let b = q(big - 1, big - 2);
        // a = 1 + 1/(big-1) < b = 1 + 1/(big-2).
        assert_eq!(a.cmp(&b), Ordering::Less);
        assert_eq!(b.cmp(&a), Ordering::Greater);
        assert_eq!(a.cmp(&a), Ordering::Equal);
        let huge = dec("1e100");
        assert!(Rational::integer(i128::MAX) < huge);
        assert!(-&huge < Rational::integer(i128::MIN + 1));
        assert!(dec("1e-100") > Rational::ZERO);
        assert!(dec("1e-100") < dec("1.0000000000000000000000000000001e-100"));
    }

    #[test]
    fn to_f64_rounds_correctly() {
        assert_eq!(q(23, 125).to_f64(), 0.184);
        assert_eq!(q(-981, 100).to_f64(), -9.81);
        assert_eq!(q(1, 3).to_f64(), 1.0 / 3.0);
        // 10^30 / (3·10^30 + 3) lies 3.7e-31 below 1/3, far closer than half an ulp, so it
        // rounds to the double nearest 1/3 (while the f64 expression 1e30 / 3e30 does not).
        let third = q(10i128.pow(30), 3 * 10i128.pow(30) + 3);
        assert_eq!(third.to_f64(), 1.0 / 3.0);
        assert_eq!(q(i128::MAX, 1).to_f64(), i128::MAX as f64);
        // The same for parts of 200 digits.
        let e = BigInt::from(10u8).pow(200);
        let third = Rational::from_big(e.clone(), e * 3 + 3);
        assert_eq!(third.to_f64(), 1.0 / 3.0);
    }

    #[test]
    fn to_f64_agrees_with_the_standard_library_on_decimals() {
        // Rust's float parsing is correctly rounded, so for decimal literals it is an
        // independent oracle: long mantissas, huge and tiny exponents, halfway cases, the
        // subnormal range, overflow.
        for text in [
            "0.16249999999999998",
            "0.1234567890123456789012345",
            "1.7976931348623157e308",
            "1.7976931348623158e308", // rounds down to f64::MAX
            "1.7976931348623159e308", // rounds up to ∞
            "2.2250738585072014e-308",
            "2.2250738585072011e-308",
            "4.9406564584124654e-324",
            "2.4703282292062328e-324", // just above half the smallest subnormal
            "2.4703282292062327e-324", // just below: 0
            "1e-400",
            "1e400",
            "9007199254740993", // 2^53 + 1: a halfway case, to even
            "9007199254740995", // 2^53 + 3: halfway, rounds up
            "9007199254740993.0000000000000000001", // just above halfway
            "123456789012345678901234567890123456789012345678901234567890e-30",
            "-0.000000000000000000000000000000000000000000000000000000000000123456789",
            "3.141592653589793238462643383279502884197169399375105820974944592307816406286",
        ] {
            let expected: f64 = text.parse().unwrap();
            assert_eq!(dec(text).to_f64().to_bits(), expected.to_bits(), "{text}");
        }
    }

    #[test]
    fn to_f64_of_random_long_decimals_matches_the_standard_library() {
        // A fixed linear congruential sequence: deterministic, no dependency.
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = |n: u64| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            (state >> 33) % n
        };
        for _ in 0..2000 {
            let digits: String = (0..1 + next(40))
                .map(|_| char::from(b'0' + next(10) as u8))
                .collect();
            let exponent = next(700) as i64 - 350;
            let text = format!("{digits}e{exponent}");
            let expected: f64 = text.parse().unwrap();
            assert_eq!(dec(&text).to_f64().to_bits(), expected.to_bits(), "{text}");
        }
    }
}
