//! Output paths checked before any work (`docs/limits.md`): the folder exists, is a folder
//! (not a path through a file) and is writable; the output is not an existing folder; every
//! output differs from the others and from every input, compared as canonical paths (so
//! `./a.png`, `a.png` and a symlink to it are one file).

use std::path::{Path, PathBuf};

use crate::error::{Error, InputError};

fn bad(flag: &str, msg: String) -> Error {
    Error::Input(InputError::msg(msg).in_file(flag))
}

/// The folder an output path writes into (`.` for a bare name).
pub fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Check that `dir` exists, is a folder and accepts a new file; `flag` and `path` name the
/// output in the message.
pub fn check_dir(flag: &str, path: &Path, dir: &Path) -> Result<(), Error> {
    let shown = path.display();
    if !dir.exists() {
        // a path through a file: some ancestor exists and is not a folder
        let through_file = dir.ancestors().skip(1).find(|a| !a.as_os_str().is_empty() && a.exists());
        if let Some(a) = through_file.filter(|a| !a.is_dir()) {
            return Err(bad(flag, format!("`{shown}`: `{}` is a file, not a folder", a.display())));
        }
        return Err(bad(flag, format!("`{shown}`: the folder `{}` does not exist", dir.display())));
    }
    if !dir.is_dir() {
        return Err(bad(flag, format!("`{shown}`: `{}` is a file, not a folder", dir.display())));
    }
    // a probe file says "writable" for what the OS will actually allow (ACLs, read-only mounts)
    match super::temp::TempFile::create(dir, "probe", "tmp") {
        Ok(_) => Ok(()),
        Err(e) => Err(bad(flag, format!("`{shown}`: cannot write in the folder `{}`: {e}", dir.display()))),
    }
}

/// Check an output folder before any work: `path` is an existing folder or does not exist yet,
/// and the folder (or, when it is still to be created, its parent) accepts files.
pub fn check_output_dir(flag: &str, path: &Path) -> Result<(), Error> {
    if path.exists() && !path.is_dir() {
        return Err(bad(flag, format!("`{}` exists and is not a folder", path.display())));
    }
    let dir = if path.is_dir() { path.to_path_buf() } else { parent_dir(path) };
    check_dir(flag, path, &dir)
}

/// The canonical form of a path that may not exist yet: its folder canonicalised, joined with
/// its name.
pub fn canonical(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let dir = parent_dir(path);
    let dir = dir.canonicalize().unwrap_or(dir);
    match path.file_name() {
        Some(n) => dir.join(n),
        None => dir,
    }
}

/// Check one output file `path` given by `flag`: its folder (see [`check_dir`]), and that
/// it is not an existing folder. Returns its canonical path.
pub fn check_file(flag: &str, path: &Path) -> Result<PathBuf, Error> {
    if path.as_os_str().is_empty() || path.file_name().is_none() {
        return Err(bad(flag, format!("`{}` does not name a file", path.display())));
    }
    check_dir(flag, path, &parent_dir(path))?;
    if path.is_dir() {
        return Err(bad(flag, format!("`{}` is an existing folder", path.display()))
            .map_hint("give a file name, e.g. out.png"));
    }
    Ok(canonical(path))
}

/// Outputs (flag, canonical path) must differ from each other and from every input.
pub fn check_distinct(outputs: &[(&str, PathBuf)], inputs: &[PathBuf]) -> Result<(), Error> {
    for (i, (flag, p)) in outputs.iter().enumerate() {
        if let Some((other, _)) = outputs[..i].iter().find(|(_, q)| q == p) {
            return Err(bad(flag, format!("`{}` is the same file as {other}", p.display())));
        }
        if let Some(input) = inputs.iter().map(|q| canonical(q)).find(|q| q == p) {
            return Err(bad(
                flag,
                format!("`{}` is an input of this run; it would be overwritten", input.display()),
            ));
        }
    }
    Ok(())
}

trait MapHint {
    fn map_hint(self, hint: &str) -> Self;
}

impl MapHint for Error {
    fn map_hint(self, hint: &str) -> Self {
        match self {
            Error::Input(e) => Error::Input(e.with_hint(hint)),
            other => other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("prism-paths-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn missing_folder_path_through_a_file_and_folder_named_like_the_image() {
        let d = tmp("a");
        let e = check_file("-o", &d.join("nodir/x.png")).unwrap_err().to_string();
        assert!(e.contains("-o: ") && e.contains("does not exist"), "{e}");
        std::fs::write(d.join("f"), "").unwrap();
        let e = check_file("-o", &d.join("f/x.png")).unwrap_err().to_string();
        assert!(e.contains("is a file, not a folder"), "{e}");
        std::fs::create_dir(d.join("im.png")).unwrap();
        let e = check_file("-o", &d.join("im.png")).unwrap_err().to_string();
        assert!(e.contains("existing folder"), "{e}");
        assert!(check_file("-o", &d.join("ok.png")).is_ok());
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 2, "the probe file is gone");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn outputs_differ_from_each_other_and_the_inputs_as_canonical_paths() {
        let d = tmp("b");
        let a = check_file("-o", &d.join("a.png")).unwrap();
        let a2 = check_file("--stats", &d.join(".").join("a.png")).unwrap();
        let e = check_distinct(&[("-o", a.clone()), ("--stats", a2)], &[]).unwrap_err().to_string();
        assert!(e.starts_with("--stats: ") && e.contains("the same file as -o"), "{e}");
        std::fs::write(d.join("s.toml"), "").unwrap();
        let s = check_file("-o", &d.join("s.toml")).unwrap();
        let e = check_distinct(&[("-o", s)], &[d.join("./s.toml")]).unwrap_err().to_string();
        assert!(e.contains("is an input"), "{e}");
        assert!(check_distinct(&[("-o", a)], &[d.join("s.toml")]).is_ok());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
