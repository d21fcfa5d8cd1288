//! Exact constants of a description.
//!
//! A number in a description is a TOML integer or float, read exactly from its literal text
//! (`0.184` is `23/125`), or a string holding a small arithmetic expression, so that values
//! with no finite decimal expansion stay exact: `"-pi/2"`, `"0.5 * 0.184^2 / 12"`.
//!
//! Expression grammar (whitespace is ignored):
//!
//! ```text
//! expr   = term   (("+" | "-") term)*
//! term   = unary  (("*" | "/") unary)*
//! unary  = ("+" | "-") unary | power
//! power  = atom ("^" unary)?           exponent must be an integer
//! atom   = decimal | "pi" | "π" | "(" expr ")"
//! ```
//!
//! The value of an expression is `r · π^k` with `r` rational and `k` an integer; a sum of terms
//! with different powers of π (`1 + pi`) is rejected because it cannot be kept exact.

use core::ops::Range;

use crate::sym::Rational;

/// An exact constant `value · π^pi_power`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Exact {
    /// The rational factor.
    pub value: Rational,
    /// The power of π (0 for plain numbers, 1 for angles such as `pi/2`).
    pub pi_power: i32,
}

impl Exact {
    /// A plain rational.
    pub const fn rational(value: Rational) -> Self {
        Self { value, pi_power: 0 }
    }

    /// The nearest `f64` of the value, π included.
    pub fn to_f64(&self) -> f64 {
        self.value.to_f64() * core::f64::consts::PI.powi(self.pi_power)
    }
}

/// A problem in an expression, with the byte range inside the expression text.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ExprError {
    /// Byte range relative to the start of the expression text.
    pub span: Range<usize>,
    /// What is wrong.
    pub message: String,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Token<'a> {
    Number(&'a str),
    Pi,
    Op(u8),
}

fn tokenize(text: &str) -> Result<Vec<(Token<'_>, Range<usize>)>, ExprError> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == b'.' {
            while i < bytes.len()
                && (bytes[i].is_ascii_digit() || bytes[i] == b'.' || bytes[i] == b'_')
            {
                i += 1;
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                i += 1;
                if i < bytes.len() && (bytes[i] == b'+' || bytes[i] == b'-') {
                    i += 1;
                }
                while i < bytes.len() && bytes[i].is_ascii_digit() {
                    i += 1;
                }
            }
            tokens.push((Token::Number(&text[start..i]), start..i));
        } else if b"+-*/^()".contains(&c) {
            i += 1;
            tokens.push((Token::Op(c), start..i));
        } else if text[i..].starts_with("pi") {
            i += 2;
            tokens.push((Token::Pi, start..i));
        } else if text[i..].starts_with('π') {
            i += 'π'.len_utf8();
            tokens.push((Token::Pi, start..i));
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            let end = i + ch.len_utf8();
            let word_end = text[i..]
                .find(|c: char| !c.is_alphanumeric() && c != '_')
                .map_or(text.len(), |k| i + k)
                .max(end);
            return Err(ExprError {
                span: start..word_end,
                message: format!(
                    "unexpected `{}` in a number expression (allowed: decimals, pi, + - * / ^ and parentheses)",
                    &text[start..word_end]
                ),
            });
        }
    }
    Ok(tokens)
}

struct Parser<'a> {
    tokens: Vec<(Token<'a>, Range<usize>)>,
    pos: usize,
    len: usize,
    depth: usize,
}

/// Largest power of π an expression may reach; far beyond any physical constant, and small
/// enough that π-power arithmetic can never overflow.
const MAX_PI_POWER: i32 = 64;

/// Largest size, in bits of numerator and denominator, of a power `a^k` an expression may
/// write (a 16 384-bit number has some 4 900 digits): `2^99999` is a typo, not a length, and
/// exact powers grow without bound.
const MAX_POWER_BITS: u64 = 1 << 14;

/// Deepest nesting of parentheses and unary operators accepted; bounds the recursion.
const MAX_DEPTH: usize = 64;

type Value = (Exact, Range<usize>);

impl<'a> Parser<'a> {
    fn peek_op(&self) -> Option<u8> {
        match self.tokens.get(self.pos) {
            Some((Token::Op(op), _)) => Some(*op),
            _ => None,
        }
    }

    fn end_span(&self) -> Range<usize> {
        self.len..self.len
    }

    fn error<T>(span: Range<usize>, message: impl Into<String>) -> Result<T, ExprError> {
        Err(ExprError {
            span,
            message: message.into(),
        })
    }

    fn pi_power_out_of_range<T>(span: Range<usize>) -> Result<T, ExprError> {
        Self::error(
            span,
            format!("the power of π in this expression exceeds ±{MAX_PI_POWER}"),
        )
    }

    fn expr(&mut self) -> Result<Value, ExprError> {
        let mut lhs = self.term()?;
        while let Some(op @ (b'+' | b'-')) = self.peek_op() {
            self.pos += 1;
            let rhs = self.term()?;
            let span = lhs.1.start..rhs.1.end;
            let rhs_value = if op == b'-' {
                -&rhs.0.value
            } else {
                rhs.0.value
            };
            let pi_power = if lhs.0.value.is_zero() {
                rhs.0.pi_power
            } else if rhs_value.is_zero() || lhs.0.pi_power == rhs.0.pi_power {
                lhs.0.pi_power
            } else {
                return Self::error(
                    span,
                    "cannot keep a sum of a multiple of π and a plain number exact",
                );
            };
            let value = &lhs.0.value + &rhs_value;
            let pi_power = if value.is_zero() { 0 } else { pi_power };
            lhs = (Exact { value, pi_power }, span);
        }
        Ok(lhs)
    }

    fn term(&mut self) -> Result<Value, ExprError> {
        let mut lhs = self.unary()?;
        while let Some(op @ (b'*' | b'/')) = self.peek_op() {
            self.pos += 1;
            let rhs = self.unary()?;
            let span = lhs.1.start..rhs.1.end;
            let (value, pi_power) = if op == b'*' {
                (
                    &lhs.0.value * &rhs.0.value,
                    lhs.0.pi_power.checked_add(rhs.0.pi_power),
                )
            } else {
                let Some(quotient) = lhs.0.value.checked_div(&rhs.0.value) else {
                    return Self::error(rhs.1, "division by zero");
                };
                (quotient, lhs.0.pi_power.checked_sub(rhs.0.pi_power))
            };
            let Some(pi_power) = pi_power.filter(|k| k.abs() <= MAX_PI_POWER) else {
                return Self::pi_power_out_of_range(span);
            };
            let pi_power = if value.is_zero() { 0 } else { pi_power };
            lhs = (Exact { value, pi_power }, span);
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Value, ExprError> {
        self.depth += 1;
        let result = self.unary_inner();
        self.depth -= 1;
        result
    }

    fn unary_inner(&mut self) -> Result<Value, ExprError> {
        if self.depth > MAX_DEPTH {
            let span = self
                .tokens
                .get(self.pos)
                .map_or(self.end_span(), |t| t.1.clone());
            return Self::error(
                span,
                format!("expression nested deeper than {MAX_DEPTH} levels"),
            );
        }
        match self.peek_op() {
            Some(op @ (b'+' | b'-')) => {
                let start = self.tokens[self.pos].1.start;
                self.pos += 1;
                let (inner, span) = self.unary()?;
                let span = start..span.end;
                let value = if op == b'-' {
                    -&inner.value
                } else {
                    inner.value
                };
                Ok((
                    Exact {
                        value,
                        pi_power: inner.pi_power,
                    },
                    span,
                ))
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Value, ExprError> {
        let (base, span) = self.atom()?;
        if self.peek_op() != Some(b'^') {
            return Ok((base, span));
        }
        self.pos += 1;
        let (exp, exp_span) = self.unary()?;
        let full = span.start..exp_span.end;
        if exp.pi_power != 0 || !exp.value.is_integer() {
            return Self::error(exp_span, "exponents must be integers");
        }
        // |a^k| has at least (bits(a) − 2)·|k| bits (bits counts numerator and denominator):
        // refuse what would exceed MAX_POWER_BITS before computing it.
        let too_large = || {
            Self::error(
                full.clone(),
                format!("the exact value of this power has more than {MAX_POWER_BITS} bits"),
            )
        };
        let trivial = base.value.is_zero() || base.value.abs() == Rational::ONE;
        let e = match exp.value.to_i128().and_then(|e| i32::try_from(e).ok()) {
            Some(e) => e,
            None if trivial && base.pi_power == 0 => {
                // 0, 1 and −1 to a huge power: only the exponent's sign and parity matter.
                let odd = !(&exp.value * &Rational::HALF).is_integer();
                let magnitude = if odd { 1 } else { 2 };
                if exp.value.signum() < 0 {
                    -magnitude
                } else {
                    magnitude
                }
            }
            None => return too_large(),
        };
        if base.value.is_zero() && e < 0 {
            return Self::error(full, "division by zero");
        }
        if !trivial
            && u64::from(e.unsigned_abs()).saturating_mul(base.value.bits().saturating_sub(2))
                > MAX_POWER_BITS
        {
            return too_large();
        }
        let Some(value) = base.value.checked_pow(e) else {
            return Self::error(full, "division by zero");
        };
        if value.bits() > MAX_POWER_BITS {
            return too_large();
        }
        let Some(pi_power) = base
            .pi_power
            .checked_mul(e)
            .filter(|k| k.abs() <= MAX_PI_POWER)
        else {
            return Self::pi_power_out_of_range(full);
        };
        Ok((Exact { value, pi_power }, full))
    }

    fn atom(&mut self) -> Result<Value, ExprError> {
        let Some((token, span)) = self.tokens.get(self.pos).cloned() else {
            return Self::error(self.end_span(), "expected a number, `pi` or `(`");
        };
        self.pos += 1;
        match token {
            Token::Number(text) => match Rational::parse_decimal(text) {
                Ok(value) => Ok((Exact::rational(value), span)),
                Err(e) => Self::error(span, e.to_string()),
            },
            Token::Pi => Ok((
                Exact {
                    value: Rational::ONE,
                    pi_power: 1,
                },
                span,
            )),
            Token::Op(b'(') => {
                let (inner, inner_span) = self.expr()?;
                match self.tokens.get(self.pos) {
                    Some((Token::Op(b')'), close)) => {
                        let full = span.start..close.end;
                        self.pos += 1;
                        let _ = inner_span;
                        Ok((inner, full))
                    }
                    Some((_, other)) => Self::error(other.clone(), "expected `)`"),
                    None => Self::error(span, "unclosed `(`"),
                }
            }
            Token::Op(op) => Self::error(
                span,
                format!("expected a number, `pi` or `(`, found `{}`", op as char),
            ),
        }
    }
}

/// Evaluates an expression string exactly (see the module docs for the grammar).
pub fn parse_expression(text: &str) -> Result<Exact, ExprError> {
    let tokens = tokenize(text)?;
    if tokens.is_empty() {
        return Err(ExprError {
            span: 0..text.len(),
            message: "empty number expression".into(),
        });
    }
    let mut parser = Parser {
        tokens,
        pos: 0,
        len: text.len(),
        depth: 0,
    };
    let (value, _) = parser.expr()?;
    if let Some((_, span)) = parser.tokens.get(parser.pos) {
        return Err(ExprError {
            span: span.clone(),
            message: "unexpected text after the expression".into(),
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i128, d: i128) -> Rational {
        Rational::new(n, d).unwrap()
    }

    #[test]
    fn expressions_evaluate_exactly() {
        let cases: &[(&str, Rational, i32)] = &[
            ("-pi/2", q(-1, 2), 1),
            ("pi", q(1, 1), 1),
            ("π/2", q(1, 2), 1),
            ("3*pi/4", q(3, 4), 1),
            ("0.5 * 0.184^2 / 12", q(529, 375000), 0),
            ("0.9 * 0.015^2 / 2", q(81, 800000), 0),
            ("(1 + 2) * 3", q(9, 1), 0),
            ("2^-2", q(1, 4), 0),
            ("-2^2", q(-4, 1), 0),
            ("pi - pi", q(0, 1), 0),
            ("0*pi + 1", q(1, 1), 0),
            ("1e-3", q(1, 1000), 0),
            // 17 significant digits, as xacro writes them, kept exactly.
            (
                "0.16249999999999998^2",
                q(8_124_999_999_999_999, 50_000_000_000_000_000)
                    .checked_pow(2)
                    .unwrap(),
                0,
            ),
            ("(-1)^99999999999", q(-1, 1), 0),
            ("1e-60 * 1e60", q(1, 1), 0),
        ];
        for (text, value, pi_power) in cases {
            let (value, pi_power) = (value.clone(), *pi_power);
            assert_eq!(
                parse_expression(text),
                Ok(Exact { value, pi_power }),
                "{text}"
            );
        }
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let deep = format!("{}1{}", "(".repeat(100_000), ")".repeat(100_000));
        assert!(
            parse_expression(&deep)
                .unwrap_err()
                .message
                .contains("nested deeper")
        );
        let minus = format!("{}1", "-".repeat(100_000));
        assert!(parse_expression(&minus).is_err());
        assert_eq!(
            parse_expression("1^999999999").unwrap().value,
            Rational::ONE
        );
    }

    #[test]
    fn malformed_expressions_point_at_the_problem() {
        let cases: &[(&str, Range<usize>)] = &[
            ("1 + pi", 0..6),
            ("2 * tau", 4..7),
            ("1 / 0", 4..5),
            ("(1 + 2", 0..1),
            ("1 2", 2..3),
            ("", 0..0),
            ("2^0.5", 2..5),
            ("1.2.3", 0..5),
            ("3 *", 3..3),
            ("2^99999", 0..7),
            ("pi^2147483647 * pi", 0..13),
            ("pi^-2147483647 / pi^2", 0..14),
            ("pi^65", 0..5),
        ];
        for (text, span) in cases {
            let err = parse_expression(text).unwrap_err();
            assert_eq!(&err.span, span, "{text}: {}", err.message);
        }
    }
}
