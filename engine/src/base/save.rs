//! Reading and writing the user's files safely: maps, figures and reports.
//!
//! - Only regular files are read or replaced: a FIFO, a device node, a
//!   socket or a folder is refused with one line naming what it is, and a
//!   read never waits on one (it is opened without blocking, then looked
//!   at).
//! - A save is atomic: a reader sees the old file or the new one, never a
//!   part; an existing file keeps its permissions and its owner.
//! - A new file can be made exclusively ([`save_new`]): never over
//!   anything, never through a link.
//! - A set of files goes into a folder all or nothing ([`save_set`]).

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

mod set;

pub use set::{SetError, check_set, save_set};

/// What a path names, in words, when it is not a regular file (`None` for
/// a regular file).
pub fn not_regular(file_type: std::fs::FileType) -> Option<&'static str> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if file_type.is_char_device() {
            return Some("a character device");
        }
        if file_type.is_block_device() {
            return Some("a block device");
        }
        if file_type.is_socket() {
            return Some("a socket");
        }
    }
    if file_type.is_dir() {
        return Some("a folder");
    }
    if file_type.is_symlink() {
        return Some("a symbolic link");
    }
    (!file_type.is_file()).then_some("not a regular file")
}

/// The refusal of a path that names `what` (see [`not_regular`]).
fn refusal(what: &str) -> std::io::Error {
    std::io::Error::other(format!(
        "it is {what}, not a regular file: only regular files are read or replaced"
    ))
}

/// Open the regular file at `path` (or that a link names) for reading,
/// without waiting: a FIFO with no writer or a device is refused at once.
pub fn open_regular(path: &Path) -> std::io::Result<(std::fs::File, std::fs::Metadata)> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(rustix::fs::OFlags::NONBLOCK.bits() as i32);
    }
    let file = options.open(path)?;
    let meta = file.metadata()?;
    match not_regular(meta.file_type()) {
        Some(what) => Err(refusal(what)),
        None => Ok((file, meta)),
    }
}

/// Read the text of the regular file at `path` (or of the regular file a
/// link names), at most `max` bytes. The file is opened without waiting
/// (a FIFO with no writer does not block), then refused unless it is a
/// regular file; a file over `max` bytes is refused before it is read.
pub fn read_regular(path: &Path, max: u64) -> std::io::Result<String> {
    let (file, meta) = open_regular(path)?;
    let too_big = || {
        std::io::Error::other(format!(
            "larger than {} MB, the most a map file may be",
            max / (1024 * 1024)
        ))
    };
    if meta.len() > max {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    file.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(too_big());
    }
    String::from_utf8(bytes).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "the file is not UTF-8 text",
        )
    })
}

/// The user id this program runs as (its effective one).
#[cfg(unix)]
pub fn my_uid() -> u32 {
    rustix::process::geteuid().as_raw()
}

/// Whether a file owned by `owner` belongs to another user than `me`:
/// replacing it needs the user's word.
pub fn foreign(owner: u32, me: u32) -> bool {
    owner != me
}

/// The owner of the existing file that a save to `path` would replace
/// (through links), when that is another user than this program's.
pub fn foreign_owner(path: &Path) -> Option<u32> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let meta = std::fs::metadata(path).ok()?;
        let owner = meta.uid();
        foreign(owner, my_uid()).then_some(owner)
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        None
    }
}

/// What a save would replace at `path`, its links followed: the target's
/// path and its metadata if it exists. Refused: a path that names a
/// folder, a FIFO, a device node, a socket; a read-only file.
fn target_of(path: &Path) -> std::io::Result<(PathBuf, Option<std::fs::Metadata>)> {
    let target = resolve_links(path)?;
    let name = target.file_name().filter(|n| !n.is_empty());
    if name.is_none() || path.as_os_str().to_string_lossy().ends_with('/') {
        return Err(std::io::Error::other("the path names a folder, not a file"));
    }
    match std::fs::metadata(&target) {
        Ok(m) if m.is_dir() => Err(std::io::Error::other("the path names a folder, not a file")),
        Ok(m) if !m.is_file() => Err(refusal(not_regular(m.file_type()).unwrap_or("special"))),
        Ok(m) if m.permissions().readonly() => Err(std::io::Error::other(
            "the file is read-only; make it writable or save under another name",
        )),
        Ok(m) => Ok((target, Some(m))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok((target, None)),
        Err(e) => Err(e),
    }
}

/// Whether a save to `path` may go ahead: `Err` with the reason it would
/// be refused (see [`save_atomic`]).
pub fn check_replaceable(path: &Path) -> std::io::Result<()> {
    target_of(path).map(|_| ())
}

/// The folder a file at `target` is in (`.` for a bare name).
fn folder_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A new temporary file in `dir` holding `contents`, flushed to disk,
/// with the mode and owner of `existing` (or the usual mode of a new file,
/// 0666 less the umask). The error names the folder, not the temporary
/// file, whose name means nothing to the user.
fn temporary_in(
    dir: &Path,
    contents: &[u8],
    existing: Option<&std::fs::Metadata>,
) -> std::io::Result<tempfile::NamedTempFile> {
    let mut tmp = new_temporary(dir, existing)?;
    tmp.write_all(contents)?;
    seal(&tmp, existing)?;
    Ok(tmp)
}

/// An empty temporary file in `dir` with the mode of `existing` (or the
/// usual mode of a new file); the error names the folder.
fn new_temporary(
    dir: &Path,
    existing: Option<&std::fs::Metadata>,
) -> std::io::Result<tempfile::NamedTempFile> {
    let mut builder = tempfile::Builder::new();
    builder.prefix(".evopath-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = existing.map_or(0o666, |m| m.permissions().mode() & 0o7777);
        builder.permissions(std::fs::Permissions::from_mode(mode));
    }
    builder.tempfile_in(dir).map_err(|e| {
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
    })
}

/// A written temporary file made ready to take the place of `existing`:
/// its owner and permissions, and flushed to disk.
fn seal(
    tmp: &tempfile::NamedTempFile,
    existing: Option<&std::fs::Metadata>,
) -> std::io::Result<()> {
    if let Some(m) = existing {
        keep_owner(tmp.as_file(), m)?;
        tmp.as_file().set_permissions(m.permissions())?;
    }
    tmp.as_file().sync_all()
}

/// Give `file` the owner and group of `existing`, when they differ from
/// its own; refused when that cannot be done (another user's file is
/// never handed to this one).
fn keep_owner(file: &std::fs::File, existing: &std::fs::Metadata) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let own = file.metadata()?;
        if (own.uid(), own.gid()) != (existing.uid(), existing.gid()) {
            std::os::unix::fs::fchown(file, Some(existing.uid()), Some(existing.gid())).map_err(
                |e| {
                    std::io::Error::new(
                        e.kind(),
                        format!(
                            "the file belongs to user {} and its owner cannot be kept ({e}); save under another name",
                            existing.uid()
                        ),
                    )
                },
            )?;
        }
    }
    let _ = (file, existing);
    Ok(())
}

/// Flush a folder, so that a rename in it is durable (not every platform
/// can open a folder for that; the data is already on disk).
fn sync_folder(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Write `contents` to `path` so that a reader sees the old file or the new
/// one, never a part: a temporary file with a random name, created
/// exclusively in the same folder (tempfile), flushed to disk, renamed over
/// the target, and the folder flushed.
///
/// A symbolic link is written through to its target. An existing file
/// keeps its permissions and its owner; a read-only one is refused. A path
/// that names a folder, a FIFO, a device node or a socket, or no file at
/// all, is refused. On failure nothing at `path` changes and no temporary
/// file is left.
pub fn save_atomic(path: &Path, contents: &str) -> std::io::Result<()> {
    save_bytes(path, contents.as_bytes())
}

/// [`save_atomic`] for bytes (a GIF, say).
pub fn save_bytes(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let (target, existing) = target_of(path)?;
    let dir = folder_of(&target);
    let tmp = temporary_in(&dir, contents, existing.as_ref())?;
    put_in_place(tmp, &target, &dir)
}

/// The sealed temporary file renamed over `target`, the folder flushed.
/// The target is looked at again just before the rename: what appeared
/// meanwhile is refused as it would have been before.
fn put_in_place(tmp: tempfile::NamedTempFile, target: &Path, dir: &Path) -> std::io::Result<()> {
    if let Ok(m) = std::fs::metadata(target)
        && let Some(what) = not_regular(m.file_type())
    {
        return Err(refusal(what));
    }
    tmp.persist(target).map_err(|e| e.error)?;
    sync_folder(dir);
    Ok(())
}

/// A file being written so that a reader sees the old one or the new one,
/// never a part, as [`save_atomic`] does, for contents that come bit by bit
/// (a terminal recording): [`Saving::begin`] makes the temporary file
/// beside `path` (and refuses what `save_atomic` refuses), writes go to it,
/// and [`Saving::finish`] seals it and renames it over `path`. Dropped
/// without `finish`, it leaves `path` as it was and no temporary file.
pub struct Saving {
    tmp: tempfile::NamedTempFile,
    target: PathBuf,
    dir: PathBuf,
    existing: Option<std::fs::Metadata>,
}

impl Saving {
    pub fn begin(path: &Path) -> std::io::Result<Saving> {
        let (target, existing) = target_of(path)?;
        let dir = folder_of(&target);
        let tmp = new_temporary(&dir, existing.as_ref())?;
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
        seal(&tmp, existing.as_ref())?;
        put_in_place(tmp, &target, &dir)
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

/// Write `contents` to a new file at `path`: refused (`AlreadyExists`)
/// when anything is there, a link too (never followed). Atomic: the file
/// appears whole, or not at all.
pub fn save_new(path: &Path, contents: &str) -> std::io::Result<()> {
    let dir = folder_of(path);
    let tmp = temporary_in(&dir, contents.as_bytes(), None)?;
    place_new(tmp.path(), path)?;
    sync_folder(&dir);
    Ok(())
}

/// Give the file at `from` the new name `to` in the same file system,
/// never replacing anything at `to` (a link there is not followed); the
/// old name goes.
fn place_new(from: &Path, to: &Path) -> std::io::Result<()> {
    std::fs::hard_link(from, to)?;
    std::fs::remove_file(from)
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

#[cfg(test)]
mod tests;
