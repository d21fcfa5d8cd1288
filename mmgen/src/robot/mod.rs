//! Robot descriptions: TOML text → validated [`Robot`].
//!
//! The pipeline is parse (TOML syntax, via `toml`'s spanned tree) → read (each value's type and
//! range, in `schema`, into a `draft`) → validate (rules relating values, in `validate`). Every
//! problem found is kept, so one run reports them all, each with its file:line:col.

mod assemble;
mod diagnostic;
mod draft;
mod exact;
pub(crate) mod frames;
mod joints;
mod model;
mod reader;
mod schema;
mod summary;
pub(crate) mod urdf;
mod validate;

pub use diagnostic::{Diagnostic, Diagnostics};
pub use exact::{Exact, ExprError, parse_expression};
pub use model::*;
#[cfg(feature = "cli")]
pub(crate) use schema::is_identifier;
pub use urdf::{
    Chain as UrdfChain, Located, Urdf, UrdfInertia, UrdfInertial, UrdfJoint, UrdfJointKind,
    UrdfLimit, UrdfLink, UrdfOrigin,
};

use toml::de::DeTable;

/// Why a description file could not be loaded. `Display` renders what the command line prints.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read. The I/O error is part of the message, not a `source()`,
    /// so that reporters that walk the chain do not print it twice.
    #[error("error: cannot read {}: {reason}", path.display())]
    Io {
        /// The file, as given.
        path: std::path::PathBuf,
        /// What reading it reported.
        reason: std::io::Error,
    },
    /// The file was read but is not a valid description.
    #[error(transparent)]
    Invalid(#[from] Diagnostics),
}

impl Robot {
    /// Reads and validates a description file; messages name it as given.
    ///
    /// # Errors
    /// [`LoadError::Io`] if it cannot be read, [`LoadError::Invalid`] with every problem found
    /// otherwise.
    pub fn from_path(path: &std::path::Path) -> Result<Robot, LoadError> {
        let source = std::fs::read_to_string(path).map_err(|reason| LoadError::Io {
            path: path.to_path_buf(),
            reason,
        })?;
        Ok(Robot::from_toml(&path.display().to_string(), &source)?)
    }

    /// Parses and validates a description. `file` names the source in messages, and the files
    /// it names (`[urdf] file`) are found relative to `file`'s directory.
    ///
    /// # Errors
    /// Every syntax, type, range and consistency problem found, rendered by
    /// [`Diagnostics`]'s `Display`.
    pub fn from_toml(file: &str, source: &str) -> Result<Robot, Diagnostics> {
        let dir = std::path::Path::new(file)
            .parent()
            .unwrap_or(std::path::Path::new(""));
        Self::from_toml_in(file, source, dir)
    }

    /// [`Robot::from_toml`] with the files the description names found relative to `dir`
    /// (for a caller that shows `file` shortened, like the `mobile_manipulator!` macro).
    ///
    /// # Errors
    /// As [`Robot::from_toml`].
    pub fn from_toml_in(
        file: &str,
        source: &str,
        dir: &std::path::Path,
    ) -> Result<Robot, Diagnostics> {
        let fail = |items: Vec<Diagnostic>| {
            let mut items = items;
            items.sort_by_key(|d| (d.span.start, d.span.end));
            items.dedup();
            Diagnostics {
                file: file.to_owned(),
                source: source.to_owned(),
                items,
            }
        };
        if urdf::misplaced::is_xml(file, source) {
            return Err(urdf::misplaced::diagnostics(file, source));
        }
        let doc = match DeTable::parse(source) {
            Ok(doc) => doc,
            Err(e) => {
                let span = e.span().unwrap_or(0..0);
                let message = e.message().trim_end_matches('.').trim().to_owned();
                return Err(fail(vec![Diagnostic::new(
                    span,
                    format!(
                        "TOML syntax: {}",
                        message.lines().next().unwrap_or("invalid TOML")
                    ),
                )]));
            }
        };
        let mut reader = reader::Reader {
            file,
            source,
            errors: Vec::new(),
            angles: frames::Angles::default(),
            external: None,
            sources: Vec::new(),
            dir,
        };
        let draft = schema::read(&mut reader, doc.get_ref(), doc.span());
        validate::cross(&mut reader, &draft);
        match (reader.errors.is_empty(), reader.external) {
            (true, None) => Ok(Robot {
                files: reader.sources,
                ..draft.robot
            }),
            (true, Some(urdf)) => Err(urdf),
            (false, _) => Err(fail(reader.errors)),
        }
    }
}
