//! What every byte of output passes through on its way to a file: nothing by default,
//! or an [`OutputHook`] a caller hands the writers ([`WriteHook`]) to watch or refuse
//! writes, so that a test can make the k-th write of a kind of file fail as a full disk
//! (`ENOSPC`), a refused permission (`EACCES`) or a short write would, without filling a
//! disk. The hook is a value held by each writer, never a global.

use std::fmt;
use std::io::{self, Write};
use std::path::Path;
use std::sync::Arc;

/// A watcher of output writes (module docs).
pub trait OutputHook: Send + Sync + fmt::Debug {
    /// Asked before `len` bytes are written to `path` (the file the writer is
    /// producing, not its temporary name): `Ok(n)` lets the first `n.min(len)` bytes
    /// through (fewer than `len` is a short write; 0 means the device took nothing, which
    /// the writer reports as a failed write), an error fails the write with it.
    fn admit(&self, path: &Path, len: usize) -> io::Result<usize>;
}

/// The hook a writer consults, if any; [`WriteHook::none`] (the default) writes straight
/// to the file system.
#[derive(Clone, Debug, Default)]
pub struct WriteHook(Option<Arc<dyn OutputHook>>);

impl WriteHook {
    /// No hook: writes go straight to the file system.
    pub fn none() -> WriteHook {
        WriteHook(None)
    }

    /// Every write consults `hook`.
    pub fn new(hook: Arc<dyn OutputHook>) -> WriteHook {
        WriteHook(Some(hook))
    }

    /// How many of `len` bytes bound for `path` may be written (all without a hook).
    pub fn admit(&self, path: &Path, len: usize) -> io::Result<usize> {
        match &self.0 {
            None => Ok(len),
            Some(h) => h.admit(path, len).map(|n| n.min(len)),
        }
    }

    /// Writes all of `buf` to `w` for the file `path` as [`Write::write_all`] does, the
    /// hook admitting each piece; a short admission writes what was admitted and fails
    /// with [`io::ErrorKind::WriteZero`], as a device that stops taking bytes does.
    pub fn write_all(&self, path: &Path, w: &mut dyn Write, buf: &[u8]) -> io::Result<()> {
        let n = self.admit(path, buf.len())?;
        w.write_all(&buf[..n])?;
        if n < buf.len() {
            return Err(short_write(n, buf.len()));
        }
        Ok(())
    }
}

fn short_write(n: usize, len: usize) -> io::Error {
    io::Error::new(
        io::ErrorKind::WriteZero,
        format!("short write: {n} of {len} bytes written"),
    )
}

/// A writer for the file `path` whose every write the hook admits first.
pub(crate) struct Hooked<'a, W: Write> {
    pub(crate) inner: W,
    pub(crate) path: &'a Path,
    pub(crate) hook: &'a WriteHook,
}

impl<W: Write> Write for Hooked<'_, W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if buf.is_empty() {
            return self.inner.write(buf);
        }
        match self.hook.admit(self.path, buf.len())? {
            0 => Err(short_write(0, buf.len())),
            n => self.inner.write(&buf[..n]),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Lets `allow` writes through whole, then half of the next one, then nothing.
    #[derive(Debug)]
    struct Shortens {
        allow: usize,
        seen: AtomicUsize,
    }

    impl OutputHook for Shortens {
        fn admit(&self, _: &Path, len: usize) -> io::Result<usize> {
            let k = self.seen.fetch_add(1, Ordering::Relaxed);
            Ok(if k < self.allow {
                len
            } else if k == self.allow {
                len / 2
            } else {
                0
            })
        }
    }

    #[test]
    fn a_short_admission_writes_what_was_admitted_and_fails() {
        let hook = WriteHook::new(Arc::new(Shortens {
            allow: 1,
            seen: AtomicUsize::new(0),
        }));
        let mut out = Vec::new();
        let p = Path::new("x.csv");
        hook.write_all(p, &mut out, b"abcd").unwrap();
        let err = hook.write_all(p, &mut out, b"efgh").unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::WriteZero);
        // The first write whole and half of the second: what a device that fills up
        // mid-write leaves.
        assert_eq!(out, b"abcdef");
        let mut w = Hooked {
            inner: Vec::new(),
            path: p,
            hook: &hook,
        };
        assert_eq!(
            w.write_all(b"ij").unwrap_err().kind(),
            io::ErrorKind::WriteZero
        );
        assert!(w.inner.is_empty());
    }
}
