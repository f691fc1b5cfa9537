//! Errors and their exit codes (conventions §6).
//!
//! Bad input (a file that does not parse, a value out of range, a usage mistake) is an
//! [`Error::Input`] and maps to exit code 2 with one line
//! `error: FILE:LINE:COL: what is wrong (hint)`. Anything else is an internal failure (exit 1).

use std::fmt;
use std::path::Path;

/// Where in an input a problem was found. Every part is optional: a CLI flag has no file,
/// a whole-file problem has no line.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Location {
    /// File name as the user gave it (or a flag name such as `--cos`).
    pub file: Option<String>,
    /// 1-based line.
    pub line: Option<usize>,
    /// 1-based column.
    pub col: Option<usize>,
}

impl Location {
    /// A whole file.
    pub fn file(file: impl Into<String>) -> Self {
        Location { file: Some(file.into()), line: None, col: None }
    }

    /// A whole file, by path.
    pub fn path(path: &Path) -> Self {
        Self::file(path.display().to_string())
    }

    /// A line and column in a file.
    pub fn at(file: impl Into<String>, line: usize, col: usize) -> Self {
        Location { file: Some(file.into()), line: Some(line), col: Some(col) }
    }

    /// A line in a file.
    pub fn line(file: impl Into<String>, line: usize) -> Self {
        Location { file: Some(file.into()), line: Some(line), col: None }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{file}")?;
            if let Some(line) = self.line {
                write!(f, ":{line}")?;
                if let Some(col) = self.col {
                    write!(f, ":{col}")?;
                }
            }
        }
        Ok(())
    }
}

/// A problem with what the user gave us: exit code 2.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputError {
    /// Where the problem is.
    pub location: Location,
    /// What is wrong.
    pub message: String,
    /// How to fix it, if we can say.
    pub hint: Option<String>,
}

impl InputError {
    /// An error at `location`.
    pub fn new(location: Location, message: impl Into<String>) -> Self {
        InputError { location, message: message.into(), hint: None }
    }

    /// An error that is not tied to a file (a CLI value, a parameter).
    pub fn msg(message: impl Into<String>) -> Self {
        Self::new(Location::default(), message)
    }

    /// Add a hint (printed in parentheses after the message).
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    /// Attach a file name if the error does not carry one yet.
    pub fn in_file(mut self, file: impl Into<String>) -> Self {
        if self.location.file.is_none() {
            self.location.file = Some(file.into());
        }
        self
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.location.file.is_some() {
            write!(f, "{}: ", self.location)?;
        }
        write!(f, "{}", self.message)?;
        if let Some(h) = &self.hint {
            write!(f, " ({h})")?;
        }
        Ok(())
    }
}

impl std::error::Error for InputError {}

/// Every error the library returns.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: exit code 2.
    #[error("{0}")]
    Input(#[from] InputError),
    /// An I/O failure on a path we were asked to read or write. Reading a missing input is
    /// bad input (exit 2); failing to write is an internal failure (exit 1).
    #[error("{path}: {source}")]
    Io {
        /// The path as the user gave it.
        path: String,
        /// The underlying I/O error.
        source: std::io::Error,
        /// true when the path was an input the user named
        input: bool,
    },
    /// Something that should not happen: exit code 1.
    #[error("internal error: {0}")]
    Internal(String),
}

impl Error {
    /// The process exit code for this error (conventions §6).
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) => 2,
            Error::Io { input: true, .. } => 2,
            Error::Io { input: false, .. } => 1,
            Error::Internal(_) => 1,
        }
    }

    /// An [`Error::Input`] at `location`.
    pub fn input(location: Location, message: impl Into<String>) -> Self {
        Error::Input(InputError::new(location, message))
    }

    /// Reading `path` (an input the user named) failed.
    pub fn read(path: &Path, source: std::io::Error) -> Self {
        Error::Io { path: path.display().to_string(), source, input: true }
    }

    /// Writing `path` failed.
    pub fn write(path: &Path, source: std::io::Error) -> Self {
        Error::Io { path: path.display().to_string(), source, input: false }
    }
}

/// prism's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn input_error_formats_file_line_col_and_hint() {
        let e = InputError::new(Location::at("a.toml", 3, 7), "unknown field `colr`")
            .with_hint("did you mean `color`?");
        assert_eq!(e.to_string(), "a.toml:3:7: unknown field `colr` (did you mean `color`?)");
        assert_eq!(Error::from(e).exit_code(), 2);
    }

    #[test]
    fn error_without_location_is_just_the_message() {
        assert_eq!(InputError::msg("bad").to_string(), "bad");
        assert_eq!(Error::Internal("x".into()).exit_code(), 1);
    }
}

/// The candidate closest to `name` by edit distance, if it is close enough to be a likely typo
/// (distance ≤ max(2, len/3)). Used for "did you mean" hints.
pub fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = edit_distance(&name.to_ascii_lowercase(), &c.to_ascii_lowercase());
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    let limit = (name.chars().count() / 3).max(2);
    best.filter(|(d, _)| *d <= limit).map(|(_, c)| c)
}

/// A "did you mean `x`?" hint, or a list of valid names when nothing is close.
pub fn did_you_mean(name: &str, candidates: &[&str]) -> String {
    match nearest(name, candidates.iter().copied()) {
        Some(c) => format!("did you mean `{c}`?"),
        None if candidates.is_empty() => "none are defined".to_string(),
        None => format!("expected one of: {}", candidates.join(", ")),
    }
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod suggest_tests {
    use super::*;

    #[test]
    fn suggests_close_names_only() {
        let c = ["albedo", "alpha", "distribution"];
        assert_eq!(nearest("albdeo", c), Some("albedo"));
        assert_eq!(nearest("distrbution", c), Some("distribution"));
        assert_eq!(nearest("zzzzzz", c), None);
        assert_eq!(did_you_mean("alpah", &c), "did you mean `alpha`?");
        assert!(did_you_mean("qqqqqq", &c).starts_with("expected one of"));
    }
}
