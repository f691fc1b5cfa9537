//! Limits on hostile or mistaken input (`docs/limits.md`): every file prism reads goes through
//! [`read_bytes`] / [`read_text`], which refuse a file larger than the input limit *before*
//! reading it (and stop reading at the limit when the size is not known in advance), and which
//! refuse FIFOs, devices and sockets, which may never end. An include graph is bounded in
//! files and bytes ([`IncludeBudget`]) and the worker count in threads ([`cap_threads`]).
//!
//! Overrides (environment, so every subcommand and library caller sees the same rule):
//! * `PRISM_MAX_INPUT_BYTES`: the per-file limit, and the total of an include graph
//!   (default [`DEFAULT_MAX_INPUT_BYTES`] = 256 MiB; a number with an optional `K`, `M` or `G`
//!   suffix, powers of 1024);
//! * `PRISM_ALLOW_SPECIAL_FILES=1`: read FIFOs and devices too (still stopping at the limit).

use std::fmt;
use std::io::Read;
use std::path::Path;

use crate::error::{Error, InputError, Location};

/// Default limit on the size of one input file (and on an include graph's total).
pub const DEFAULT_MAX_INPUT_BYTES: u64 = 256 << 20;
/// Environment variable overriding [`DEFAULT_MAX_INPUT_BYTES`].
pub const MAX_INPUT_ENV: &str = "PRISM_MAX_INPUT_BYTES";
/// Environment variable that, set to `1`, allows FIFOs and devices as inputs.
pub const ALLOW_SPECIAL_ENV: &str = "PRISM_ALLOW_SPECIAL_FILES";
/// Most files one scene's include graph may read (each `<include>` counts, repeats too).
pub const MAX_INCLUDE_FILES: usize = 1024;
/// Most worker threads per core: `--threads` above this multiple is capped (with a note).
pub const THREADS_PER_CORE: usize = 4;

/// Parse a byte count with an optional binary suffix: `1000`, `64K`, `256M`, `2G`.
pub fn parse_bytes(s: &str) -> Option<u64> {
    let s = s.trim();
    let (num, mult) = match s.char_indices().last()? {
        (i, 'k' | 'K') => (&s[..i], 1u64 << 10),
        (i, 'm' | 'M') => (&s[..i], 1 << 20),
        (i, 'g' | 'G') => (&s[..i], 1 << 30),
        _ => (s, 1),
    };
    num.trim().parse::<u64>().ok()?.checked_mul(mult)
}

/// The input limit in bytes: `PRISM_MAX_INPUT_BYTES`, or 256 MiB.
pub fn max_input_bytes() -> Result<u64, InputError> {
    match std::env::var(MAX_INPUT_ENV) {
        Err(_) => Ok(DEFAULT_MAX_INPUT_BYTES),
        Ok(v) => parse_bytes(&v).filter(|&b| b > 0).ok_or_else(|| {
            InputError::msg(format!("`{v}` is not a byte count"))
                .in_file(MAX_INPUT_ENV)
                .with_hint("e.g. 1048576, 512M or 2G")
        }),
    }
}

fn special_allowed() -> bool {
    std::env::var(ALLOW_SPECIAL_ENV).is_ok_and(|v| v == "1")
}

/// Why a read was refused.
#[derive(Debug)]
pub enum ReadFailure {
    /// The operating system's error (missing file, no permission, a directory, …).
    Io(std::io::Error),
    /// The file holds more than `limit` bytes (`size` when known before reading).
    TooLarge {
        /// The limit in force.
        limit: u64,
        /// The file's size, when the file system knew it.
        size: Option<u64>,
    },
    /// A FIFO, device or socket (which may never end).
    NotRegular(&'static str),
    /// `PRISM_MAX_INPUT_BYTES` does not parse.
    BadLimit(InputError),
    /// Not UTF-8 text (valid up to this byte offset).
    NotText(usize),
}

fn mib(b: u64) -> String {
    if b >= 1 << 20 && b.is_multiple_of(1 << 20) { format!("{} MiB", b >> 20) } else { format!("{b} bytes") }
}

impl fmt::Display for ReadFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadFailure::Io(e) => write!(f, "{e}"),
            ReadFailure::TooLarge { limit, size: Some(s) } => write!(
                f,
                "the file is {s} bytes, over the {} input limit (set {MAX_INPUT_ENV} to raise it)",
                mib(*limit)
            ),
            ReadFailure::TooLarge { limit, size: None } => write!(
                f,
                "the input goes on past the {} input limit (set {MAX_INPUT_ENV} to raise it)",
                mib(*limit)
            ),
            ReadFailure::NotRegular(kind) => {
                write!(f, "a {kind}, not a regular file (set {ALLOW_SPECIAL_ENV}=1 to read it anyway)")
            }
            ReadFailure::BadLimit(e) => write!(f, "{e}"),
            ReadFailure::NotText(at) => write!(f, "not UTF-8 text (byte offset {at})"),
        }
    }
}

impl ReadFailure {
    /// As a CLI error on `path` (exit 2: an input the user named): `PATH: what`.
    pub fn into_error(self, path: &Path) -> Error {
        match self {
            ReadFailure::Io(e) => Error::read(path, e),
            ReadFailure::BadLimit(e) => Error::Input(e),
            other => Error::Input(InputError::new(Location::path(path), other.to_string())),
        }
    }
}

#[cfg(unix)]
fn special_kind(ft: &std::fs::FileType) -> Option<&'static str> {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_fifo() {
        Some("FIFO")
    } else if ft.is_char_device() || ft.is_block_device() {
        Some("device")
    } else if ft.is_socket() {
        Some("socket")
    } else {
        None
    }
}

#[cfg(not(unix))]
fn special_kind(_ft: &std::fs::FileType) -> Option<&'static str> {
    None
}

/// Read at most the input limit of `path`: refused before reading when the file system says
/// it is larger, or when it is a FIFO or device; otherwise read through `take(limit + 1)`, so
/// a file that grows (or a device) costs at most limit + 1 bytes.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, ReadFailure> {
    let limit = max_input_bytes().map_err(ReadFailure::BadLimit)?;
    read_bytes_within(path, limit)
}

/// The checks made before reading, for readers that open files themselves (image readers):
/// not a FIFO or device, and not larger than `limit`. Returns the file's metadata.
pub fn check_input_within(path: &Path, limit: u64) -> Result<std::fs::Metadata, ReadFailure> {
    let meta = std::fs::metadata(path).map_err(ReadFailure::Io)?;
    let ft = meta.file_type();
    if let Some(kind) = special_kind(&ft)
        && !special_allowed()
    {
        return Err(ReadFailure::NotRegular(kind));
    }
    if ft.is_file() && meta.len() > limit {
        return Err(ReadFailure::TooLarge { limit, size: Some(meta.len()) });
    }
    Ok(meta)
}

/// [`check_input_within`] under the current input limit.
pub fn check_input(path: &Path) -> Result<(), Error> {
    let limit = max_input_bytes()?;
    check_input_within(path, limit).map(|_| ()).map_err(|e| e.into_error(path))
}

/// Every file read through this module so far (canonical paths), so the CLI can refuse an
/// output that is one of the run's inputs (a scene, an include, a spectrum).
static READ_LOG: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());

/// The files read so far through [`read_bytes`] (canonical paths, each once).
pub fn inputs_read() -> Vec<std::path::PathBuf> {
    READ_LOG.lock().map(|l| l.clone()).unwrap_or_default()
}

fn log_read(path: &Path) {
    let p = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    if let Ok(mut l) = READ_LOG.lock()
        && !l.contains(&p)
    {
        l.push(p);
    }
}

/// [`read_bytes`] with an explicit limit.
pub fn read_bytes_within(path: &Path, limit: u64) -> Result<Vec<u8>, ReadFailure> {
    let meta = check_input_within(path, limit)?;
    log_read(path);
    let ft = meta.file_type();
    let file = std::fs::File::open(path).map_err(ReadFailure::Io)?;
    let cap = if ft.is_file() { meta.len().min(limit) as usize } else { 0 };
    let mut buf = Vec::with_capacity(cap);
    file.take(limit + 1).read_to_end(&mut buf).map_err(ReadFailure::Io)?;
    if buf.len() as u64 > limit {
        return Err(ReadFailure::TooLarge { limit, size: None });
    }
    Ok(buf)
}

/// [`read_bytes`] as UTF-8 text.
pub fn read_text(path: &Path) -> Result<String, ReadFailure> {
    let bytes = read_bytes(path)?;
    String::from_utf8(bytes).map_err(|e| ReadFailure::NotText(e.utf8_error().valid_up_to()))
}

/// [`read_text`] with the failure as an [`Error`] on `path`.
pub fn read_input(path: &Path) -> Result<String, Error> {
    read_text(path).map_err(|e| e.into_error(path))
}

/// What an include graph has read so far, against its budget: at most [`MAX_INCLUDE_FILES`]
/// files and the input limit in bytes in total (a graph under the depth limit can still fan
/// out exponentially: 3 includes per level over 14 levels is 4.8 million files).
#[derive(Clone, Debug)]
pub struct IncludeBudget {
    /// Files read (the top-level file included).
    pub files: usize,
    /// Bytes read.
    pub bytes: u64,
    /// The byte budget.
    pub max_bytes: u64,
}

impl IncludeBudget {
    /// A fresh budget with the current input limit as its byte budget.
    pub fn new() -> Result<Self, InputError> {
        Ok(IncludeBudget { files: 0, bytes: 0, max_bytes: max_input_bytes()? })
    }

    /// Count a file of `len` bytes; an error message when the budget is spent.
    pub fn take(&mut self, len: usize) -> Result<(), String> {
        self.files += 1;
        self.bytes += len as u64;
        if self.files > MAX_INCLUDE_FILES {
            return Err(format!(
                "the include graph reads more than {MAX_INCLUDE_FILES} files (an include fan-out?)"
            ));
        }
        if self.bytes > self.max_bytes {
            return Err(format!(
                "the include graph reads more than {} in total (set {MAX_INPUT_ENV} to raise it)",
                mib(self.max_bytes)
            ));
        }
        Ok(())
    }
}

/// Cap a requested worker count at [`THREADS_PER_CORE`] × the cores; returns the count to
/// use and, when it was capped, a one-line note.
pub fn cap_threads(requested: Option<usize>) -> (Option<usize>, Option<String>) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let max = cores * THREADS_PER_CORE;
    match requested {
        Some(t) if t > max => {
            (Some(max), Some(format!("--threads {t} capped at {max} ({THREADS_PER_CORE} × {cores} cores)")))
        }
        other => (other, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_counts_parse_with_binary_suffixes() {
        assert_eq!(parse_bytes("1000"), Some(1000));
        assert_eq!(parse_bytes("64K"), Some(64 << 10));
        assert_eq!(parse_bytes("256m"), Some(256 << 20));
        assert_eq!(parse_bytes("2G"), Some(2 << 30));
        assert_eq!(parse_bytes("x"), None);
        assert_eq!(parse_bytes(""), None);
    }

    #[test]
    fn a_file_over_the_limit_is_refused_and_one_at_it_is_read() {
        let p = std::env::temp_dir().join(format!("prism-limit-{}.txt", std::process::id()));
        std::fs::write(&p, vec![b'a'; 100]).unwrap();
        assert_eq!(read_bytes_within(&p, 100).unwrap().len(), 100);
        let e = read_bytes_within(&p, 99).unwrap_err();
        assert!(matches!(e, ReadFailure::TooLarge { limit: 99, size: Some(100) }), "{e}");
        std::fs::remove_file(&p).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_refused_without_reading() {
        let e = read_bytes_within(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert!(matches!(e, ReadFailure::NotRegular("device")), "{e}");
    }

    #[test]
    fn the_include_budget_counts_files_and_bytes() {
        let mut b = IncludeBudget { files: 0, bytes: 0, max_bytes: 10 };
        assert!(b.take(6).is_ok());
        assert!(b.take(5).unwrap_err().contains("more than 10 bytes"));
        let mut b = IncludeBudget { files: MAX_INCLUDE_FILES - 1, bytes: 0, max_bytes: 10 };
        assert!(b.take(0).is_ok());
        assert!(b.take(0).unwrap_err().contains("files"));
    }

    #[test]
    fn threads_are_capped_at_a_multiple_of_the_cores() {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        assert_eq!(cap_threads(Some(1)), (Some(1), None));
        assert_eq!(cap_threads(None), (None, None));
        let (t, note) = cap_threads(Some(100_000));
        assert_eq!(t, Some(cores * THREADS_PER_CORE));
        assert!(note.unwrap().contains("capped"));
    }
}
