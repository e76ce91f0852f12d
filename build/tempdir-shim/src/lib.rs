//! The part of `tempdir` 0.3's API that ale-sys's build script uses (`TempDir::new(prefix)`,
//! `path()`, `AsRef<Path>`, removal on drop), on `std` alone: a directory
//! `$TMPDIR/PREFIX.PID.N` created with `create_dir` (which fails rather than reuse an existing
//! one), removed with everything in it when the value is dropped.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A directory that is removed when this value is dropped.
#[derive(Debug)]
pub struct TempDir {
    path: Option<PathBuf>,
}

impl TempDir {
    /// A new directory named `PREFIX.PID.N` in the system's temporary directory.
    pub fn new(prefix: &str) -> io::Result<TempDir> {
        TempDir::new_in(std::env::temp_dir(), prefix)
    }

    /// A new directory named `PREFIX.PID.N` in `tmpdir`.
    pub fn new_in<P: AsRef<Path>>(tmpdir: P, prefix: &str) -> io::Result<TempDir> {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        for _ in 0..1000 {
            let n = COUNTER.fetch_add(1, Ordering::SeqCst);
            let path = tmpdir
                .as_ref()
                .join(format!("{prefix}.{}.{n}", std::process::id()));
            match std::fs::create_dir(&path) {
                Ok(()) => return Ok(TempDir { path: Some(path) }),
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        }
        Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            "no free temporary directory name after 1000 tries",
        ))
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        self.path.as_deref().unwrap_or(Path::new(""))
    }

    /// The directory, no longer removed on drop.
    pub fn into_path(mut self) -> PathBuf {
        self.path.take().unwrap_or_default()
    }

    /// Removes the directory now, reporting an error.
    pub fn close(mut self) -> io::Result<()> {
        match self.path.take() {
            Some(p) => std::fs::remove_dir_all(p),
            None => Ok(()),
        }
    }
}

impl AsRef<Path> for TempDir {
    fn as_ref(&self) -> &Path {
        self.path()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if let Some(p) = self.path.take() {
            let _ = std::fs::remove_dir_all(p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_directory_is_made_fresh_and_removed_on_drop() {
        let a = TempDir::new("rac-shim").unwrap();
        let b = TempDir::new("rac-shim").unwrap();
        assert_ne!(a.path(), b.path());
        std::fs::write(a.path().join("f"), "x").unwrap();
        let p = a.path().to_path_buf();
        drop(a);
        assert!(!p.exists());
        let kept = b.into_path();
        assert!(kept.is_dir());
        std::fs::remove_dir_all(kept).unwrap();
    }
}
