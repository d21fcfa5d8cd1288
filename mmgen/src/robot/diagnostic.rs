//! Description errors, rendered like rustc's: `file:line:col: error: message`, then the
//! offending source line with the span underlined.

use core::fmt;
use core::ops::Range;

/// One problem found in a description, located by a byte span of its source text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Byte range of the offending text in the description source.
    pub span: Range<usize>,
    /// What is wrong, lowercase, no trailing period.
    pub message: String,
    /// An optional hint on how to fix it, rendered as `= help: …`.
    pub help: Option<String>,
    /// `false` for a problem of the file as a whole (a missing table), which is reported at
    /// 1:1 without quoting a line that has nothing to do with it.
    pub quote: bool,
}

impl Diagnostic {
    /// A diagnostic without a help line.
    pub fn new(span: Range<usize>, message: impl Into<String>) -> Self {
        Self {
            span,
            message: message.into(),
            help: None,
            quote: true,
        }
    }

    /// A problem of the whole file, such as a missing table.
    pub fn file_level(message: impl Into<String>) -> Self {
        Self {
            quote: false,
            ..Self::new(0..0, message)
        }
    }

    /// Adds a help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

/// Every problem found in one description, with the source needed to render them.
///
/// `Display` renders all of them in source order, each as
///
/// ```text
/// robots/x.toml:12:8: error: mass must be ≥ 0, got -1.0
///    |
/// 12 | mass = -1.0
///    |        ^^^^
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostics {
    /// The file name shown in front of each message (as the user gave it).
    pub file: String,
    /// The whole description source.
    pub source: String,
    /// The problems, sorted by position.
    pub items: Vec<Diagnostic>,
}

/// Line (1-based), column (1-based, in characters) and the line's byte range for a byte offset.
pub(crate) fn locate(source: &str, offset: usize) -> (usize, usize, Range<usize>) {
    let offset = floor_char_boundary(source, offset.min(source.len()));
    let line_start = source[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = source[offset..]
        .find('\n')
        .map_or(source.len(), |i| offset + i);
    let line = source[..line_start].matches('\n').count() + 1;
    let col = source[line_start..offset].chars().count() + 1;
    (line, col, line_start..line_end)
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

impl Diagnostics {
    /// Line and column (both 1-based) where diagnostic `item` starts.
    pub fn line_col(&self, item: &Diagnostic) -> (usize, usize) {
        let (line, col, _) = locate(&self.source, item.span.start);
        (line, col)
    }

    fn render_one(&self, f: &mut fmt::Formatter<'_>, item: &Diagnostic) -> fmt::Result {
        let (line, col, range) = locate(&self.source, item.span.start);
        let text = self.source[range.clone()].trim_end_matches('\r');
        let gutter = line.to_string().len();
        let pad = " ".repeat(gutter);
        writeln!(f, "{}:{line}:{col}: error: {}", self.file, item.message)?;
        if !item.quote {
            if let Some(help) = &item.help {
                writeln!(f, "  = help: {help}")?;
            }
            return Ok(());
        }
        writeln!(f, "{pad} |")?;
        writeln!(f, "{line} | {text}")?;
        // Underline the span's part on this line (at least one caret).
        let start = range.start.max(item.span.start);
        let end = floor_char_boundary(&self.source, item.span.end.min(range.end).max(start));
        let start = floor_char_boundary(&self.source, start);
        let lead: String = self.source[range.start..start]
            .chars()
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        let width = self.source[start..end].chars().count().max(1);
        writeln!(f, "{pad} | {lead}{}", "^".repeat(width))?;
        if let Some(help) = &item.help {
            writeln!(f, "{pad} = help: {help}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostics {}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, item) in self.items.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            self.render_one(f, item)?;
        }
        let count = self.items.len();
        write!(
            f,
            "\nerror: {} is invalid: {count} error{}",
            self.file,
            if count == 1 { "" } else { "s" }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_like_rustc() {
        let source = "name = \"r\"\n\n[[joint]]\nmass = -1.0\n".to_owned();
        let start = source.find("-1.0").unwrap();
        let diagnostics = Diagnostics {
            file: "robots/x.toml".into(),
            source,
            items: vec![
                Diagnostic::new(start..start + 4, "mass must be ≥ 0, got -1.0")
                    .with_help("masses are in kg"),
            ],
        };
        assert_eq!(
            diagnostics.to_string(),
            "robots/x.toml:4:8: error: mass must be ≥ 0, got -1.0\n  |\n4 | mass = -1.0\n  |        ^^^^\n  = help: masses are in kg\n\nerror: robots/x.toml is invalid: 1 error"
        );
    }

    #[test]
    fn columns_count_characters_and_spans_clamp_to_the_line() {
        let source = "a = \"φφ\" # x\nb = 1".to_owned();
        let start = source.find('#').unwrap();
        let d = Diagnostics {
            file: "f".into(),
            source: source.clone(),
            items: vec![Diagnostic::new(start..source.len(), "m")],
        };
        assert_eq!(d.line_col(&d.items[0]), (1, 10));
        assert!(
            d.to_string()
                .contains(&format!("  | {}^^^\n", " ".repeat(9)))
        );
    }
}
