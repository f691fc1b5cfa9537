//! Temporary files for atomic writes: an unpredictable name beside the target, created
//! exclusively (`O_CREAT | O_EXCL`, so nothing that already exists there, a planted symlink
//! included, is ever opened), registered while it lives so that SIGINT or SIGTERM removes it
//! ([`install_signal_cleanup`]), fsync'd before the rename and the directory fsync'd after.
//!
//! The random part of the name is 64 bits from std's `RandomState` (seeded from the operating
//! system's random source per process) hashed with the clock, the pid and a counter.

use std::ffi::CString;
use std::hash::{BuildHasher, Hasher};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicPtr, AtomicU64, Ordering};

/// Live temporary files the signal handler removes (a fixed table: the handler may not
/// allocate or lock). Each slot holds a `CString` leaked by [`TempFile::create`].
const SLOTS: usize = 32;
static LIVE: [AtomicPtr<libc::c_char>; SLOTS] = [const { AtomicPtr::new(std::ptr::null_mut()) }; SLOTS];
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// 64 unpredictable bits.
fn random_u64() -> u64 {
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
    h.write_u128(now.as_nanos());
    h.write_u32(std::process::id());
    h.write_u64(COUNTER.fetch_add(1, Ordering::Relaxed));
    h.finish()
}

/// A temporary file beside an output, removed on drop unless [`TempFile::persist`] renamed it.
#[derive(Debug)]
pub struct TempFile {
    path: PathBuf,
    slot: Option<usize>,
    done: bool,
}

impl TempFile {
    /// Create `.NAME.prism-XXXXXXXXXXXXXXXX.EXT` in `dir` exclusively (retrying on the unlikely
    /// collision) and register it for removal on a signal.
    pub fn create(dir: &Path, name: &str, ext: &str) -> std::io::Result<TempFile> {
        for _ in 0..16 {
            let path = dir.join(format!(".{name}.prism-{:016x}.{ext}", random_u64()));
            match std::fs::OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(_) => {
                    let slot = register(&path);
                    return Ok(TempFile { path, slot, done: false });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        }
        Err(std::io::Error::new(std::io::ErrorKind::AlreadyExists, "no free temporary name"))
    }

    /// The temporary path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// fsync the file, rename it to `target`, fsync the directory (unix).
    pub fn persist(mut self, target: &Path) -> std::io::Result<()> {
        std::fs::File::open(&self.path)?.sync_all()?;
        std::fs::rename(&self.path, target)?;
        self.done = true;
        #[cfg(unix)]
        if let Some(dir) = target.parent() {
            let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
            std::fs::File::open(dir)?.sync_all()?;
        }
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if let Some(i) = self.slot {
            let p = LIVE[i].swap(std::ptr::null_mut(), Ordering::SeqCst);
            if !p.is_null() {
                // SAFETY: the pointer came from CString::into_raw in `register` and was taken
                // out of the table by the swap above, so it is freed once.
                drop(unsafe { CString::from_raw(p) });
            }
        }
        if !self.done {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

fn register(path: &Path) -> Option<usize> {
    use std::os::unix::ffi::OsStrExt;
    let c = CString::new(path.as_os_str().as_bytes()).ok()?.into_raw();
    for (i, slot) in LIVE.iter().enumerate() {
        if slot.compare_exchange(std::ptr::null_mut(), c, Ordering::SeqCst, Ordering::SeqCst).is_ok() {
            return Some(i);
        }
    }
    // SAFETY: `c` came from into_raw just above and was stored nowhere.
    drop(unsafe { CString::from_raw(c) });
    None
}

/// The temporary files alive now (for tests).
pub fn live_count() -> usize {
    LIVE.iter().filter(|s| !s.load(Ordering::SeqCst).is_null()).count()
}

extern "C" fn on_signal(sig: libc::c_int) {
    for slot in &LIVE {
        let p = slot.load(Ordering::SeqCst);
        if !p.is_null() {
            // SAFETY: unlink is async-signal-safe; `p` is a NUL-terminated path owned by the
            // table (a TempFile frees it only after taking it out of its slot).
            unsafe { libc::unlink(p) };
        }
    }
    // SAFETY: _exit is async-signal-safe; 128 + signal number is the shell's convention.
    unsafe { libc::_exit(128 + sig) };
}

/// Remove live temporary files on SIGINT and SIGTERM, then exit with 128 + the signal (130
/// for Ctrl-C). The CLI installs this once at start.
pub fn install_signal_cleanup() {
    let handler: extern "C" fn(libc::c_int) = on_signal;
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: the handler only calls async-signal-safe functions (atomic loads, unlink,
        // _exit); the sigaction struct is zero-initialised then filled.
        unsafe {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = handler as libc::sighandler_t;
            libc::sigemptyset(&mut sa.sa_mask);
            libc::sigaction(sig, &sa, std::ptr::null_mut());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unpredictable_and_created_exclusively() {
        let dir = std::env::temp_dir();
        let a = TempFile::create(&dir, "x.png", "png").unwrap();
        let b = TempFile::create(&dir, "x.png", "png").unwrap();
        assert_ne!(a.path(), b.path());
        assert!(a.path().exists() && b.path().exists());
        let (pa, pb) = (a.path().to_path_buf(), b.path().to_path_buf());
        drop(a);
        drop(b);
        assert!(!pa.exists() && !pb.exists(), "dropped temp files are removed");
    }
}
