//! Saving a file so that a reader sees the old one or the new one, never a
//! part: maps, figures and reports are all written so.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Write `contents` to `path` so that a reader sees the old file or the new
/// one, never a part: a temporary file with a random name, created
/// exclusively in the same folder (tempfile), flushed to disk, renamed over
/// the target, and the folder flushed.
///
/// A symbolic link is written through to its target. An existing file
/// keeps its permissions; a read-only one is refused. A path that names a
/// folder, or no file at all, is refused. On failure nothing at `path`
/// changes and no temporary file is left.
pub fn save_atomic(path: &Path, contents: &str) -> std::io::Result<()> {
    save_bytes(path, contents.as_bytes())
}

/// [`save_atomic`] for bytes (a GIF, say).
pub fn save_bytes(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let mut file = Saving::begin(path)?;
    file.write_all(contents)?;
    file.finish()
}

/// A file being written so that a reader sees the old one or the new one,
/// never a part, as [`save_atomic`] does, for contents that come bit by bit
/// (a terminal recording): [`Saving::begin`] makes the temporary file
/// beside `path` (and refuses what `save_atomic` refuses), writes go to it,
/// and [`Saving::finish`] flushes it and renames it over `path`. Dropped
/// without `finish`, it leaves `path` as it was and no temporary file.
pub struct Saving {
    tmp: tempfile::NamedTempFile,
    target: PathBuf,
    dir: PathBuf,
    existing: Option<std::fs::Permissions>,
}

impl Saving {
    pub fn begin(path: &Path) -> std::io::Result<Saving> {
        let target = resolve_links(path)?;
        let name = target.file_name().filter(|n| !n.is_empty());
        if name.is_none() || path.as_os_str().to_string_lossy().ends_with('/') {
            return Err(std::io::Error::other("the path names a folder, not a file"));
        }
        let existing = match std::fs::metadata(&target) {
            Ok(m) if m.is_dir() => {
                return Err(std::io::Error::other("the path names a folder, not a file"));
            }
            Ok(m) if m.permissions().readonly() => {
                return Err(std::io::Error::other(
                    "the file is read-only; make it writable or save under another name",
                ));
            }
            Ok(m) => Some(m.permissions()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(e),
        };
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".evopath-").suffix(".tmp");
        // A new file gets the usual permissions (0666 less the umask), not the
        // private ones of a temporary file; an existing file's are copied below.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = existing.as_ref().map_or(0o666, |p| p.mode() & 0o7777);
            builder.permissions(std::fs::Permissions::from_mode(mode));
        }
        // The temporary file's own name means nothing to the user: say which
        // folder could not take a new file, and why.
        let tmp = builder.tempfile_in(&dir).map_err(|e| {
            let why = match e.kind() {
                std::io::ErrorKind::NotFound => "it does not exist".to_string(),
                std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
                _ => std::io::Error::from(e.kind()).to_string(),
            };
            std::io::Error::new(
                e.kind(),
                format!(
                    "no new file can be made in the folder {}: {why}",
                    dir.display()
                ),
            )
        })?;
        Ok(Saving {
            tmp,
            target,
            dir,
            existing,
        })
    }

    /// Flush what was written and put it at the path.
    pub fn finish(self) -> std::io::Result<()> {
        let Saving {
            mut tmp,
            target,
            dir,
            existing,
        } = self;
        tmp.flush()?;
        if let Some(permissions) = existing {
            tmp.as_file().set_permissions(permissions)?;
        }
        tmp.as_file().sync_all()?;
        tmp.persist(&target).map_err(|e| e.error)?;
        // The rename is durable once the folder is flushed too (not every
        // platform can open a folder for that; the data is already on disk).
        if let Ok(d) = std::fs::File::open(&dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

impl Write for Saving {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.tmp.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.tmp.flush()
    }
}

/// Follow symbolic links from `path` to the file they name (which need not
/// exist yet); at most 40 links, as the kernel allows.
fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)?;
                current = match current.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}
