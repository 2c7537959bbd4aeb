//! Writing output files so that a reader never sees half a file and nothing but the named
//! file changes.
//!
//! [`Destination::of`] says where a path leads:
//! - `-` is standard output;
//! - a regular file (or a name that does not exist yet) is written under a temporary name
//!   beside it and renamed over it when complete, so it is replaced whole or not at all;
//! - a symbolic link is followed to its target, which is written that way (the temporary file
//!   sits beside the target, and the link stays a link);
//! - a FIFO, a device or any other file that is not regular (`/dev/stdout`, a named pipe) is
//!   written to directly, once the output is complete, and never replaced.
//!
//! [`write_with`] takes a writer that needs a path of its own (plot backends, MCAP) and
//! [`write_bytes`] bytes at hand.

use crate::error::{IoError, OutputError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Where an output path leads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// Standard output (the path `-`).
    Stdout,
    /// A regular file, existing or not, at this path (symbolic links followed): written
    /// beside it under a temporary name and renamed over it.
    Regular(PathBuf),
    /// A FIFO, device or other file that is not regular: written directly, never replaced.
    Special(PathBuf),
}

fn failure(path: &Path, e: impl Into<IoError>) -> OutputError {
    OutputError::Write {
        path: path.display().to_string(),
        source: e.into(),
    }
}

/// Most symbolic links followed before giving up (as Linux does).
const MAX_LINKS: usize = 40;

impl Destination {
    /// Where `path` leads; an error for a directory or a loop of links.
    ///
    /// ```
    /// use bike_core::io::output::Destination;
    /// use std::path::Path;
    /// assert_eq!(Destination::of(Path::new("-")).unwrap(), Destination::Stdout);
    /// assert_eq!(
    ///     Destination::of(Path::new("/dev/null")).unwrap(),
    ///     Destination::Special("/dev/null".into())
    /// );
    /// ```
    pub fn of(path: &Path) -> Result<Self, OutputError> {
        if path.as_os_str() == "-" {
            return Ok(Destination::Stdout);
        }
        // Follow the links by hand, so that a dangling link still names its target; a link
        // into /proc (as /dev/stdout is) names an open file of this process, written as is.
        let mut target = path.to_path_buf();
        for _ in 0..=MAX_LINKS {
            let meta = match std::fs::symlink_metadata(&target) {
                Ok(m) => m,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    return Ok(Destination::Regular(target));
                }
                Err(e) => return Err(failure(path, e)),
            };
            let kind = meta.file_type();
            if kind.is_symlink() {
                let next = std::fs::read_link(&target).map_err(|e| failure(path, e))?;
                if next.starts_with("/proc") || target.starts_with("/proc") {
                    return Ok(Destination::Special(path.to_path_buf()));
                }
                target = match target.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                };
            } else if kind.is_file() {
                return Ok(Destination::Regular(target));
            } else if kind.is_dir() {
                return Err(failure(
                    path,
                    std::io::Error::new(std::io::ErrorKind::IsADirectory, "it is a directory"),
                ));
            } else {
                return Ok(Destination::Special(target));
            }
        }
        Err(failure(
            path,
            std::io::Error::other("too many levels of symbolic links"),
        ))
    }
}

/// A temporary name in `dir` for output bound for `path`, keeping its extension (writers
/// choose their format by it) and unique within this process.
fn temporary_in(dir: &Path, path: &Path) -> PathBuf {
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let n = COUNT.fetch_add(1, Ordering::Relaxed);
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let id = std::process::id();
    dir.join(match path.extension() {
        Some(ext) => format!(".{stem}.tmp-{id}-{n}.{}", ext.to_string_lossy()),
        None => format!(".{stem}.tmp-{id}-{n}"),
    })
}

/// Write an output file: `write` writes the complete file at the path it is given (a
/// temporary one), which then becomes `path` as [`Destination`] says. On any failure the
/// temporary file is removed and `path` is left as it was. `write`'s errors become the
/// message of the [`OutputError`].
pub fn write_with<E: std::fmt::Display>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), OutputError> {
    let destination = Destination::of(path)?;
    let tmp = match &destination {
        Destination::Regular(target) => {
            let dir = match target.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            };
            temporary_in(&dir, target)
        }
        Destination::Stdout | Destination::Special(_) => temporary_in(&std::env::temp_dir(), path),
    };
    let result = write(&tmp)
        .map_err(|e| failure(path, std::io::Error::other(e.to_string())))
        .and_then(|()| match &destination {
            Destination::Regular(target) => {
                std::fs::rename(&tmp, target).map_err(|e| failure(path, e))
            }
            Destination::Stdout | Destination::Special(_) => std::fs::read(&tmp)
                .map_err(|e| failure(path, e))
                .and_then(|bytes| deliver(&destination, path, &bytes)),
        });
    if result.is_err() || !matches!(destination, Destination::Regular(_)) {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Write `bytes` as the file `path` ([`Destination`] says how).
///
/// ```
/// let dir = std::env::temp_dir().join(format!("bike-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("out.txt");
/// bike_core::io::output::write_bytes(&path, b"one\n").unwrap();
/// bike_core::io::output::write_bytes(&path, b"two\n").unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "two\n");
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    match Destination::of(path)? {
        Destination::Regular(_) => write_with(path, |tmp| {
            std::fs::File::create(tmp).and_then(|mut f| {
                f.write_all(bytes)?;
                f.sync_all()
            })
        }),
        other => deliver(&other, path, bytes),
    }
}

/// Write complete output to standard output or a file that is not regular.
fn deliver(destination: &Destination, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    match destination {
        Destination::Stdout => {
            let mut out = std::io::stdout().lock();
            out.write_all(bytes)
                .and_then(|()| out.flush())
                .map_err(|e| failure(path, e))
        }
        Destination::Special(target) => std::fs::OpenOptions::new()
            .write(true)
            .open(target)
            .and_then(|mut f| f.write_all(bytes))
            .map_err(|e| failure(path, e)),
        Destination::Regular(_) => unreachable!("regular files are renamed into place"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bike-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn regular_files_are_replaced_whole() {
        let dir = scratch("regular");
        let path = dir.join("a.csv");
        write_bytes(&path, b"first").unwrap();
        write_bytes(&path, b"second").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        assert_eq!(entries(&dir), ["a.csv"]);
        // A failing writer leaves the old file and no temporary one.
        let e = write_with(&path, |_| Err("encoder failed")).unwrap_err();
        assert!(e.to_string().contains("encoder failed"), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        assert_eq!(entries(&dir), ["a.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn links_are_written_through_to_their_targets() {
        let dir = scratch("links");
        std::fs::create_dir(dir.join("data")).unwrap();
        let target = dir.join("data/real.csv");
        std::fs::write(&target, "old").unwrap();
        let link = dir.join("link.csv");
        std::os::unix::fs::symlink("data/real.csv", &link).unwrap();
        write_bytes(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        assert_eq!(entries(&dir.join("data")), ["real.csv"]);
        // A dangling link creates its target.
        let dangling = dir.join("dangling.csv");
        std::os::unix::fs::symlink("data/made.csv", &dangling).unwrap();
        write_with(&dangling, |tmp| std::fs::write(tmp, "made")).unwrap();
        assert_eq!(std::fs::read(dir.join("data/made.csv")).unwrap(), b"made");
        assert!(
            std::fs::symlink_metadata(&dangling)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        // A loop of links is an error, not a hang.
        std::os::unix::fs::symlink("loop-b", dir.join("loop-a")).unwrap();
        std::os::unix::fs::symlink("loop-a", dir.join("loop-b")).unwrap();
        assert!(write_bytes(&dir.join("loop-a"), b"x").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn fifos_and_devices_are_written_directly() {
        let dir = scratch("fifo");
        let fifo = dir.join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo");
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(&fifo).unwrap())
        };
        write_with(&fifo, |tmp| std::fs::write(tmp, "through the pipe")).unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        assert!(!std::fs::metadata(&fifo).unwrap().file_type().is_file());
        assert_eq!(entries(&dir), ["pipe"]);
        assert_eq!(
            Destination::of(Path::new("/dev/stdout")).unwrap(),
            Destination::Special("/dev/stdout".into())
        );
        write_bytes(Path::new("/dev/null"), b"nothing").unwrap();
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn directories_are_refused() {
        let dir = scratch("dir");
        let e = write_bytes(&dir, b"x").unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
