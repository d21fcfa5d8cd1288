//! Printing in thesis notation: `s3`, `c34` = cos(q3 + q4), `q̇4`, with exact coefficients.
//! Joints are numbered from 1, as in the thesis.

use core::fmt;

use super::Rational;
use super::expr::Expr;
use super::term::{Key, Trig};
use super::var::{MAX_JOINTS, Var};

fn coefficient(c: &Rational) -> String {
    c.to_decimal().unwrap_or_else(|| c.to_string())
}

fn trig(t: &Trig) -> String {
    let used: Vec<(usize, i8)> =
        t.k.iter()
            .enumerate()
            .filter(|(_, k)| **k != 0)
            .map(|(i, k)| (i + 1, *k))
            .collect();
    let prefix = if t.sin { "s" } else { "c" };
    if t.constant_coefficients().iter().all(|&k| k == 0) && used.iter().all(|&(_, k)| k == 1) {
        let indices: Vec<String> = used.iter().map(|(i, _)| i.to_string()).collect();
        let wide = used.iter().any(|&(i, _)| i >= 10);
        return format!("{prefix}{}", indices.join(if wide { "," } else { "" }));
    }
    let mut angle = String::new();
    for (n, &(i, k)) in used.iter().enumerate() {
        let sign = if k < 0 {
            "-"
        } else if n > 0 {
            "+"
        } else {
            ""
        };
        let sep = if n > 0 { " " } else { "" };
        let space = if n > 0 { " " } else { "" };
        let mag = k.unsigned_abs();
        let mag = if mag == 1 {
            String::new()
        } else {
            mag.to_string()
        };
        // Constant angles (slots after the joints) are φ1, φ2, ….
        let symbol = if i > MAX_JOINTS {
            format!("φ{}", i - MAX_JOINTS)
        } else {
            format!("q{i}")
        };
        angle.push_str(&format!("{sep}{sign}{space}{mag}{symbol}"));
    }
    let name = if t.sin { "sin" } else { "cos" };
    format!("{name}({angle})")
}

fn var(v: Var) -> String {
    match v {
        Var::Q(i) => format!("q{}", i + 1),
        Var::Qd(i) => format!("q̇{}", i + 1),
        Var::Qdd(i) => format!("q̈{}", i + 1),
    }
}

/// The factors of a term's key, without the coefficient.
fn factors(key: &Key) -> Vec<String> {
    let mut out: Vec<String> = key
        .mono
        .factors()
        .map(|(v, e)| {
            if e == 1 {
                var(v)
            } else {
                format!("{}^{e}", var(v))
            }
        })
        .collect();
    if !key.trig.is_one() {
        out.insert(0, trig(&key.trig));
    }
    out
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return write!(f, "0");
        }
        // Reading order: simpler basis functions first (fewer joints, then lower joints), cos
        // before sin, then by monomial. The stored order is the canonical one; this is only
        // presentation.
        let mut terms: Vec<&(Key, Rational)> = self.terms.iter().collect();
        terms.sort_by_key(|(key, _)| {
            let joints: Vec<usize> = (0..key.trig.k.len())
                .filter(|&i| key.trig.k[i] != 0)
                .collect();
            (
                joints.len(),
                joints,
                key.trig.k.map(|x| x.unsigned_abs()),
                key.trig.sin,
                key.mono,
            )
        });
        for (n, (key, c)) in terms.into_iter().enumerate() {
            let negative = c.signum() < 0;
            match (n, negative) {
                (0, true) => write!(f, "-")?,
                (0, false) => {}
                (_, true) => write!(f, " - ")?,
                (_, false) => write!(f, " + ")?,
            }
            let magnitude = c.abs();
            let parts = factors(key);
            if parts.is_empty() {
                write!(f, "{}", coefficient(&magnitude))?;
            } else if magnitude == Rational::ONE {
                write!(f, "{}", parts.join(" "))?;
            } else {
                write!(f, "{} {}", coefficient(&magnitude), parts.join(" "))?;
            }
        }
        Ok(())
    }
}
