//! A walker over the spanned TOML tree that reads typed values and collects every problem it
//! meets instead of stopping at the first.
//!
//! serde's derive stops at the first unknown key or wrong type and forgets a float's literal
//! text; both matter here (validation must report everything, and decimals stay exact), so the
//! description is read from `toml`'s spanned `DeTable` instead.

use core::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::diagnostic::Diagnostic;
use super::exact::{Exact, parse_expression};
use crate::sym::{DecimalError, MAX_DECIMAL_EXPONENT, Rational};

/// A spanned TOML value.
pub(crate) type Value<'i> = Spanned<DeValue<'i>>;

/// Accumulates diagnostics while reading.
pub(crate) struct Reader<'s> {
    /// The file, as messages name it.
    pub file: &'s str,
    pub source: &'s str,
    pub errors: Vec<Diagnostic>,
    /// The constant-angle symbols and roundings met so far.
    pub angles: super::frames::Angles,
    /// Problems found in another file the description names (its URDF), located there.
    pub external: Option<super::diagnostic::Diagnostics>,
    /// Other files the description was read from (its URDF).
    pub sources: Vec<std::path::PathBuf>,
    /// Where the files the description names are found.
    pub dir: &'s std::path::Path,
}

/// The TOML type name of a value, as used in messages.
fn type_name(value: &DeValue<'_>) -> &'static str {
    match value {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a datetime",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// "entry" or "entries".
pub(crate) fn entries(n: usize) -> &'static str {
    if n == 1 { "entry" } else { "entries" }
}

/// Levenshtein distance, for "did you mean" hints.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The closest of `candidates` to `word`, if it is plausibly a typo of it.
pub(crate) fn suggest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .filter(|&(d, c)| d <= 2.max(c.len() / 3))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// A table being read: its keys, where it is, and what it is called in messages.
pub(crate) struct Table<'t, 'i> {
    pub table: &'t DeTable<'i>,
    pub span: Range<usize>,
    pub what: String,
    /// The document's root table, whose problems are reported as file-level.
    pub is_document: bool,
}

impl<'t, 'i> Table<'t, 'i> {
    /// The value of `key`, if present.
    pub fn get(&self, key: &str) -> Option<&'t Value<'i>> {
        self.table.get(key)
    }

    /// The value of `key`, or a "missing key" diagnostic.
    pub fn require(&self, r: &mut Reader<'_>, key: &str) -> Option<&'t Value<'i>> {
        let value = self.table.get(key);
        if value.is_none() {
            let message = format!("missing key `{key}` in {}", self.what);
            r.errors.push(if self.is_document {
                Diagnostic::file_level(message)
                    .with_help(format!("add `{key}` (see the README's format reference)"))
            } else {
                Diagnostic::new(self.header_span(r.source), message)
            });
        }
        value
    }

    /// Where to point for a problem with the table as a whole: its `[header]` line, or the
    /// first line of an inline table.
    pub fn header_span(&self, source: &str) -> Range<usize> {
        let start = self.span.start.min(source.len());
        let end = source[start..]
            .find('\n')
            .map_or(source.len(), |i| start + i);
        start..end.max(start)
    }
}

impl<'s> Reader<'s> {
    /// `file:line:col` of a byte offset, for notes that outlive the reading.
    pub fn location(&self, offset: usize) -> String {
        let (line, col, _) = super::diagnostic::locate(self.source, offset);
        format!("{}:{line}:{col}", self.file)
    }

    pub fn error(&mut self, span: Range<usize>, message: impl Into<String>) {
        self.errors.push(Diagnostic::new(span, message));
    }

    /// Opens `value` as a table that may only hold `keys`; every other key is reported.
    pub fn table<'t, 'i>(
        &mut self,
        value: &'t Value<'i>,
        what: impl Into<String>,
        keys: &[&str],
    ) -> Option<Table<'t, 'i>> {
        let what = what.into();
        let DeValue::Table(table) = value.get_ref() else {
            self.error(
                value.span(),
                format!(
                    "{what} must be a table, found {}",
                    type_name(value.get_ref())
                ),
            );
            return None;
        };
        self.check_keys(table, &what, keys);
        Some(Table {
            table,
            span: value.span(),
            what,
            is_document: false,
        })
    }

    /// Reports every key of `table` that is not in `keys`, with a suggestion where one fits.
    pub fn check_keys(&mut self, table: &DeTable<'_>, what: &str, keys: &[&str]) {
        for (key, _) in table.iter() {
            let name: &str = key.get_ref();
            if keys.contains(&name) {
                continue;
            }
            let mut d = Diagnostic::new(key.span(), format!("unknown key `{name}` in {what}"));
            d = match suggest(name, keys) {
                Some(s) => d.with_help(format!("did you mean `{s}`?")),
                None => d.with_help(format!("expected one of: {}", keys.join(", "))),
            };
            self.errors.push(d);
        }
    }

    pub fn wrong_type(&mut self, value: &Value<'_>, what: &str, expected: &str) {
        self.error(
            value.span(),
            format!(
                "{what} must be {expected}, found {}",
                type_name(value.get_ref())
            ),
        );
    }

    pub fn string<'v>(&mut self, value: &'v Value<'_>, what: &str) -> Option<&'v str> {
        match value.get_ref() {
            DeValue::String(s) => Some(s.as_ref()),
            _ => {
                self.wrong_type(value, what, "a string");
                None
            }
        }
    }

    /// One of a fixed set of strings.
    pub fn choice<T: Copy>(
        &mut self,
        value: &Value<'_>,
        what: &str,
        options: &[(&str, T)],
    ) -> Option<T> {
        let text = self.string(value, what)?;
        if let Some(&(_, v)) = options.iter().find(|(name, _)| *name == text) {
            return Some(v);
        }
        let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
        let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
        let mut d = Diagnostic::new(
            value.span(),
            format!(
                "unknown {what} \"{text}\", expected {}",
                quoted.join(" or ")
            ),
        );
        if let Some(s) = suggest(text, &names) {
            d = d.with_help(format!("did you mean \"{s}\"?"));
        }
        self.errors.push(d);
        None
    }

    pub fn integer(&mut self, value: &Value<'_>, what: &str) -> Option<i64> {
        match value.get_ref() {
            DeValue::Integer(i) => match i64::from_str_radix(i.as_str(), i.radix()) {
                Ok(v) => Some(v),
                Err(_) => {
                    self.error(value.span(), format!("{what} is out of range"));
                    None
                }
            },
            _ => {
                self.wrong_type(value, what, "an integer");
                None
            }
        }
    }

    pub fn array<'t, 'i>(&mut self, value: &'t Value<'i>, what: &str) -> Option<&'t [Value<'i>]> {
        match value.get_ref() {
            DeValue::Array(items) => Some(items),
            _ => {
                self.wrong_type(value, what, "an array");
                None
            }
        }
    }

    /// An exact number: a TOML integer or float read from its literal text, or an expression
    /// string (see [`super::exact`]).
    pub fn exact(&mut self, value: &Value<'_>, what: &str) -> Option<Exact> {
        let span = value.span();
        match value.get_ref() {
            DeValue::Integer(i) => match Rational::parse_integer(i.as_str(), i.radix()) {
                Some(v) => Some(Exact::rational(v)),
                None => {
                    self.error(span, format!("{what} is not an integer"));
                    None
                }
            },
            DeValue::Float(f) => {
                let text = f.as_str();
                if text.contains("inf") || text.contains("nan") {
                    self.error(span, format!("{what} must be finite, got {text}"));
                    return None;
                }
                match Rational::parse_decimal(text) {
                    Ok(v) => Some(Exact::rational(v)),
                    Err(DecimalError::Exponent(_)) => {
                        self.error(
                            span,
                            format!(
                                "{what} ({text}) has an exponent beyond ±{MAX_DECIMAL_EXPONENT}"
                            ),
                        );
                        None
                    }
                    Err(DecimalError::Syntax(_)) => {
                        self.error(span, format!("{what} ({text}) is not a decimal number"));
                        None
                    }
                }
            }
            DeValue::String(text) => {
                let located = self
                    .string_content(span.clone())
                    .filter(|(_, raw)| *raw == text.as_ref());
                match parse_expression(text) {
                    Ok(v) => Some(v),
                    Err(e) => {
                        // Point inside the string when its source text is the decoded text;
                        // with escapes or a trimmed newline, positions differ: point at all of it.
                        let (start, end) = match located {
                            Some((offset, _)) => (offset + e.span.start, offset + e.span.end),
                            None => (span.start, span.end),
                        };
                        let start = start.min(span.end);
                        let end = end.clamp(start, span.end);
                        self.errors.push(
                            Diagnostic::new(start..end, format!("in {what}: {}", e.message))
                                .with_help("a number is a TOML number or a string such as \"-pi/2\" or \"0.5 * 0.184^2 / 12\""),
                        );
                        None
                    }
                }
            }
            _ => {
                self.wrong_type(value, what, "a number");
                None
            }
        }
    }

    /// A string value's raw source text between its quotes, with the byte offset where it
    /// starts; `None` for anything but a one-line string.
    fn string_content(&self, span: Range<usize>) -> Option<(usize, &'s str)> {
        let text = self.source.get(span.clone())?;
        if text.len() < 2 || text.starts_with("\"\"\"") || text.starts_with("'''") {
            return None;
        }
        Some((span.start + 1, &text[1..text.len() - 1]))
    }

    /// A plain rational: an exact number without π.
    pub fn rational(&mut self, value: &Value<'_>, what: &str) -> Option<Rational> {
        let exact = self.exact(value, what)?;
        if exact.pi_power != 0 {
            self.error(value.span(), format!("{what} cannot contain π"));
            return None;
        }
        Some(exact.value)
    }

    /// A rational that must satisfy `ok`; `rule` completes "… must be {rule}".
    pub fn rational_where(
        &mut self,
        value: &Value<'_>,
        what: &str,
        rule: &str,
        ok: impl Fn(&Rational) -> bool,
    ) -> Option<Rational> {
        let v = self.rational(value, what)?;
        if ok(&v) {
            Some(v)
        } else {
            let literal = self.source.get(value.span()).unwrap_or("").trim();
            self.error(
                value.span(),
                format!("{what} must be {rule}, got {literal}"),
            );
            None
        }
    }

    /// An exact value, π allowed (`"pi/2"`), whose rational factor must satisfy `ok` (π's
    /// powers are positive, so a sign rule on the factor is the rule on the value); `rule`
    /// completes "… must be {rule}".
    pub fn exact_where(
        &mut self,
        value: &Value<'_>,
        what: &str,
        rule: &str,
        ok: impl Fn(&Rational) -> bool,
    ) -> Option<Exact> {
        let v = self.exact(value, what)?;
        if ok(&v.value) {
            Some(v)
        } else {
            let literal = self.source.get(value.span()).unwrap_or("").trim();
            self.error(
                value.span(),
                format!("{what} must be {rule}, got {literal}"),
            );
            None
        }
    }

    /// A fixed-length list of items read by `item`; the list is `None` if any item failed.
    pub fn list<T>(
        &mut self,
        value: &Value<'_>,
        what: &str,
        len: usize,
        mut item: impl FnMut(&mut Self, &Value<'_>, &str) -> Option<T>,
    ) -> Option<Vec<T>> {
        let items = self.array(value, what)?;
        if items.len() != len {
            self.error(
                value.span(),
                format!(
                    "{what} must have {len} {}, found {}",
                    entries(len),
                    items.len()
                ),
            );
            return None;
        }
        let mut out = Vec::with_capacity(len);
        let mut ok = true;
        for (i, v) in items.iter().enumerate() {
            match item(self, v, &format!("{what}[{i}]")) {
                Some(x) => out.push(x),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// A 3-vector of rationals.
    pub fn vec3(&mut self, value: &Value<'_>, what: &str) -> Option<[Rational; 3]> {
        let v = self.list(value, what, 3, |r, v, w| r.rational(v, w))?;
        let [x, y, z]: [Rational; 3] = v.try_into().ok()?;
        Some([x, y, z])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_catch_typos_only() {
        let keys = ["mass", "com", "inertia", "limits"];
        assert_eq!(suggest("mas", &keys), Some("mass"));
        assert_eq!(suggest("inertai", &keys), Some("inertia"));
        assert_eq!(suggest("colour", &keys), None);
    }
}
