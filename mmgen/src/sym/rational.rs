//! Exact rational numbers, the coefficients of every symbolic expression.
//!
//! A [`Rational`] is `num / den` with `i128` parts. Invariants, upheld by every constructor:
//! `den > 0`, `gcd(|num|, den) = 1`, and zero is `0/1`. Equal values therefore have equal
//! representations, so `==` and `Hash` are value equality.
//!
//! Arithmetic is checked: a result whose reduced numerator or denominator does not fit in `i128`
//! is `None`, never a silently wrong number.

use core::cmp::Ordering;
use core::fmt;

/// An exact rational number `num / den` in lowest terms with `den > 0`.
///
/// ```
/// use mmgen::sym::Rational;
/// let l4 = Rational::parse_decimal("0.184").unwrap();
/// assert_eq!(l4, Rational::new(23, 125).unwrap());
/// assert_eq!(l4.to_string(), "23/125");
/// ```
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Rational {
    num: i128,
    den: i128,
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
    /// The value is finite but its exact numerator or denominator exceeds 128 bits.
    #[error("`{0}` has too many digits or too large an exponent to be kept exact")]
    TooPrecise(String),
}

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
    let (mut a, mut b) = (a, b);
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    /// Zero, `0/1`.
    pub const ZERO: Self = Self { num: 0, den: 1 };
    /// One, `1/1`.
    pub const ONE: Self = Self { num: 1, den: 1 };

    /// `num / den` reduced to lowest terms; `None` when `den == 0` or the reduced value
    /// does not fit (only possible for `i128::MIN` parts).
    pub fn new(num: i128, den: i128) -> Option<Self> {
        if den == 0 {
            return None;
        }
        let g = gcd(num.unsigned_abs(), den.unsigned_abs());
        let (n, d) = (num.unsigned_abs() / g, den.unsigned_abs() / g);
        let negative = (num < 0) != (den < 0) && n != 0;
        let d = if n == 0 { 1 } else { i128::try_from(d).ok()? };
        let n = i128::try_from(n).ok()?;
        Some(Self {
            num: if negative { -n } else { n },
            den: d,
        })
    }

    /// The integer `n` as a rational.
    pub const fn integer(n: i128) -> Self {
        Self { num: n, den: 1 }
    }

    /// The numerator (carries the sign).
    pub const fn numer(self) -> i128 {
        self.num
    }

    /// The denominator, always positive.
    pub const fn denom(self) -> i128 {
        self.den
    }

    /// `true` for `0/1`.
    pub const fn is_zero(self) -> bool {
        self.num == 0
    }

    /// `true` when the denominator is 1.
    pub const fn is_integer(self) -> bool {
        self.den == 1
    }

    /// −1, 0 or 1.
    pub const fn signum(self) -> i128 {
        self.num.signum()
    }

    /// The additive inverse; `None` only for a numerator of `i128::MIN`, which no
    /// constructor produces.
    pub fn checked_neg(self) -> Option<Self> {
        Some(Self {
            num: self.num.checked_neg()?,
            den: self.den,
        })
    }

    /// The absolute value.
    pub fn abs(self) -> Self {
        Self {
            num: self.num.abs(),
            den: self.den,
        }
    }

    /// `self + rhs`, or `None` on overflow.
    pub fn checked_add(self, rhs: Self) -> Option<Self> {
        // Dividing by the gcd of the denominators first keeps intermediates small.
        let g = gcd(self.den.unsigned_abs(), rhs.den.unsigned_abs()) as i128;
        let (da, db) = (self.den / g, rhs.den / g);
        let num = self
            .num
            .checked_mul(db)?
            .checked_add(rhs.num.checked_mul(da)?)?;
        let den = self.den.checked_mul(db)?;
        Self::new(num, den)
    }

    /// `self − rhs`, or `None` on overflow.
    pub fn checked_sub(self, rhs: Self) -> Option<Self> {
        self.checked_add(rhs.checked_neg()?)
    }

    /// `self · rhs`, or `None` on overflow.
    pub fn checked_mul(self, rhs: Self) -> Option<Self> {
        // Cross-reduce before multiplying so the product is already in lowest terms.
        let g1 = gcd(self.num.unsigned_abs(), rhs.den.unsigned_abs()).max(1) as i128;
        let g2 = gcd(rhs.num.unsigned_abs(), self.den.unsigned_abs()).max(1) as i128;
        let num = (self.num / g1).checked_mul(rhs.num / g2)?;
        let den = (self.den / g2).checked_mul(rhs.den / g1)?;
        // Keep |num| ≤ i128::MAX so that negation never overflows.
        (num != i128::MIN).then_some(Self { num, den })
    }

    /// `self / rhs`, or `None` when `rhs` is zero or on overflow.
    pub fn checked_div(self, rhs: Self) -> Option<Self> {
        self.checked_mul(rhs.checked_recip()?)
    }

    /// `1 / self`, or `None` for zero.
    pub fn checked_recip(self) -> Option<Self> {
        if self.num == 0 {
            return None;
        }
        let (num, den) = if self.num < 0 {
            (-self.den, -self.num)
        } else {
            (self.den, self.num)
        };
        Some(Self { num, den })
    }

    /// `self^exp` for any integer exponent, or `None` on overflow or `0^negative`.
    pub fn checked_pow(self, exp: i32) -> Option<Self> {
        let mut base = if exp < 0 { self.checked_recip()? } else { self };
        let mut e = exp.unsigned_abs();
        let mut result = Self::ONE;
        // Square-and-multiply: O(log e) steps, so a huge exponent of ±1 is cheap.
        while e > 0 {
            if e & 1 == 1 {
                result = result.checked_mul(base)?;
            }
            e >>= 1;
            if e > 0 {
                base = base.checked_mul(base)?;
            }
        }
        Some(result)
    }

    /// The exact decimal expansion (`23/125` → `"0.184"`) when the denominator has no prime
    /// factors but 2 and 5, else `None`.
    pub fn to_decimal(self) -> Option<String> {
        let (mut twos, mut fives, mut d) = (0u32, 0u32, self.den);
        while d % 2 == 0 {
            d /= 2;
            twos += 1;
        }
        while d % 5 == 0 {
            d /= 5;
            fives += 1;
        }
        if d != 1 {
            return None;
        }
        let digits = twos.max(fives);
        // num/den = num · 2^(digits−twos) · 5^(digits−fives) / 10^digits.
        let scale = 2i128
            .checked_pow(digits - twos)?
            .checked_mul(5i128.checked_pow(digits - fives)?)?;
        let scaled = self.num.checked_mul(scale)?.unsigned_abs().to_string();
        let sign = if self.num < 0 { "-" } else { "" };
        let digits = digits as usize;
        if digits == 0 {
            return Some(format!("{sign}{scaled}"));
        }
        let padded = format!("{scaled:0>width$}", width = digits + 1);
        let (int, frac) = padded.split_at(padded.len() - digits);
        Some(format!("{sign}{int}.{frac}"))
    }

    /// Reads a decimal literal exactly: `0.184` is `23/125`, `-9.81` is `-981/100`,
    /// `1.5e-3` is `3/2000`. Underscores between digits (TOML style) are ignored.
    pub fn parse_decimal(text: &str) -> Result<Self, DecimalError> {
        let syntax = || DecimalError::Syntax(text.to_owned());
        let too_precise = || DecimalError::TooPrecise(text.to_owned());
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
                // too precise otherwise.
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
        let scale = exponent
            .saturating_sub(frac_part.len() as i64)
            .saturating_add((significant.len() - trimmed.len()) as i64);
        let mut num: i128 = trimmed.parse().map_err(|_| too_precise())?;
        if negative {
            num = -num;
        }
        let ten_pow = |k: i64| -> Option<i128> { 10i128.checked_pow(u32::try_from(k).ok()?) };
        let value = if scale >= 0 {
            ten_pow(scale)
                .and_then(|p| num.checked_mul(p))
                .map(Self::integer)
        } else {
            ten_pow(-scale).and_then(|d| Self::new(num, d))
        };
        value.ok_or_else(too_precise)
    }

    /// The nearest `f64` (round half to even), computed exactly from the integer parts.
    pub fn to_f64(self) -> f64 {
        let negative = self.num < 0;
        let n = self.num.unsigned_abs();
        let d = self.den.unsigned_abs();
        let magnitude = if n < (1 << 53) && d < (1 << 53) {
            // Both parts are exact doubles, and IEEE division rounds correctly.
            n as f64 / d as f64
        } else {
            long_division_to_f64(n, d)
        };
        if negative { -magnitude } else { magnitude }
    }
}

/// Correctly rounded `n / d` for arbitrary 128-bit parts (`d > 0`, `d < 2^127`).
fn long_division_to_f64(n: u128, d: u128) -> f64 {
    let mut quotient = n / d;
    let mut rem = n % d;
    let mut exp: i32 = 0;
    // Produce quotient bits until there are at least 55 significant ones (53 + guard + round).
    while 128 - quotient.leading_zeros() < 55 {
        quotient <<= 1;
        rem <<= 1;
        if rem >= d {
            quotient |= 1;
            rem -= d;
        }
        exp -= 1;
    }
    let bits = 128 - quotient.leading_zeros();
    let shift = bits - 53;
    let mask = (1u128 << shift) - 1;
    let dropped = quotient & mask;
    let half = 1u128 << (shift - 1);
    let mut mantissa = quotient >> shift;
    let sticky = rem != 0;
    if dropped > half || (dropped == half && (sticky || mantissa & 1 == 1)) {
        mantissa += 1;
    }
    (mantissa as f64) * 2f64.powi(exp + shift as i32)
}

/// Panicking operators for the symbolic engine's internal use. Overflow past 128-bit parts is
/// a limit of this coefficient field, reported loudly rather than as a wrong number.
macro_rules! checked_operator {
    ($trait:ident, $method:ident, $checked:ident) => {
        impl core::ops::$trait for Rational {
            type Output = Rational;
            fn $method(self, rhs: Rational) -> Rational {
                match self.$checked(rhs) {
                    Some(v) => v,
                    None => overflow(stringify!($method), self, rhs),
                }
            }
        }
    };
}

#[cold]
fn overflow(op: &str, a: Rational, b: Rational) -> ! {
    panic!(
        "rational overflow in {op}({a}, {b}): coefficients exceed 128-bit numerators or denominators"
    )
}

checked_operator!(Add, add, checked_add);
checked_operator!(Sub, sub, checked_sub);
checked_operator!(Mul, mul, checked_mul);
checked_operator!(Div, div, checked_div);

impl core::ops::Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        match self.checked_neg() {
            Some(v) => v,
            None => overflow("neg", self, Rational::ZERO),
        }
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Self {
        Self::integer(i128::from(n))
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> Ordering {
        match (
            self.num.checked_mul(other.den),
            other.num.checked_mul(self.den),
        ) {
            (Some(a), Some(b)) => a.cmp(&b),
            // Overflowing cross products: compare by continued-fraction expansion, exact.
            _ => cmp_fractions(self.num, self.den, other.num, other.den),
        }
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Exact comparison of `a/b` and `c/d` (`b, d > 0`) without forming products.
fn cmp_fractions(a: i128, b: i128, c: i128, d: i128) -> Ordering {
    let (qa, ra) = (a.div_euclid(b), a.rem_euclid(b));
    let (qc, rc) = (c.div_euclid(d), c.rem_euclid(d));
    match qa.cmp(&qc) {
        Ordering::Equal => match (ra == 0, rc == 0) {
            (true, true) => Ordering::Equal,
            (true, false) => Ordering::Less,
            (false, true) => Ordering::Greater,
            // ra/b vs rc/d ⇔ d/rc vs b/ra (reciprocals reverse the order).
            (false, false) => cmp_fractions(d, rc, b, ra),
        },
        unequal => unequal,
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i128, d: i128) -> Rational {
        Rational::new(n, d).unwrap()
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
        ] {
            assert_eq!(Rational::parse_decimal(text), Ok(expected), "{text}");
        }
        for bad in ["", "-", "1.2.3", "abc", "1e", "0x10", "1e+-2"] {
            assert!(
                matches!(Rational::parse_decimal(bad), Err(DecimalError::Syntax(_))),
                "{bad}"
            );
        }
        assert!(matches!(
            Rational::parse_decimal("1e-40"),
            Err(DecimalError::TooPrecise(_))
        ));
        assert!(matches!(
            Rational::parse_decimal("1e300"),
            Err(DecimalError::TooPrecise(_))
        ));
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
    fn arithmetic_is_reduced_and_checked() {
        assert_eq!(q(1, 6).checked_add(q(1, 3)), Some(q(1, 2)));
        assert_eq!(q(1, 6).checked_sub(q(1, 6)), Some(Rational::ZERO));
        assert_eq!(q(-2, 3).checked_mul(q(9, 4)), Some(q(-3, 2)));
        assert_eq!(q(1, 2).checked_div(q(-1, 4)), Some(q(-2, 1)));
        assert_eq!(q(2, 3).checked_pow(-2), Some(q(9, 4)));
        assert_eq!(q(-1, 1).checked_pow(i32::MAX), Some(q(-1, 1)));
        assert_eq!(q(3, 2).checked_pow(5), Some(q(243, 32)));
        assert_eq!(q(2, 1).checked_pow(200), None);
        assert_eq!(Rational::ZERO.checked_recip(), None);
        assert_eq!(
            Rational::integer(i128::MAX).checked_add(Rational::ONE),
            None
        );
        assert_eq!(q(3, -6), q(-1, 2));
        assert_eq!(Rational::new(1, 0), None);
    }

    #[test]
    fn ordering_is_exact_even_when_cross_products_overflow() {
        assert!(q(1, 3) < q(1, 2));
        assert!(q(-1, 2) < q(-1, 3));
        let big = i128::MAX / 3;
        let a = q(big, big - 1);
        let b = q(big - 1, big - 2);
        // a = 1 + 1/(big-1) < b = 1 + 1/(big-2).
        assert_eq!(a.cmp(&b), Ordering::Less);
        assert_eq!(b.cmp(&a), Ordering::Greater);
        assert_eq!(a.cmp(&a), Ordering::Equal);
    }

    #[test]
    fn to_f64_rounds_correctly() {
        assert_eq!(q(23, 125).to_f64(), 0.184);
        assert_eq!(q(-981, 100).to_f64(), -9.81);
        assert_eq!(q(1, 3).to_f64(), 1.0 / 3.0);
        // Parts beyond 2^53 take the long-division path; compare with the decimal parse of
        // the exact value's digits (both are correctly rounded).
        let r = Rational::parse_decimal("0.1234567890123456789012345").unwrap();
        assert_eq!(r.to_f64(), 0.123_456_789_012_345_68_f64);
        // 10^30 / (3·10^30 + 3) lies 3.7e-31 below 1/3, far closer than half an ulp, so it
        // rounds to the double nearest 1/3 (while the f64 expression 1e30 / 3e30 does not).
        let third = q(10i128.pow(30), 3 * 10i128.pow(30) + 3);
        assert_eq!(third.to_f64(), 1.0 / 3.0);
        assert_eq!(q(i128::MAX, 1).to_f64(), i128::MAX as f64);
    }
}
