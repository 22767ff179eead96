//! A set of files written into one folder all or nothing (a report, a
//! suite's maps): every file checked before any work and again at write
//! time; written into a temporary folder inside it first, so that a full
//! disk leaves nothing half-written; then each moved to its name, never
//! over a file that appeared meanwhile unless the user said `--force`,
//! never through a link.

use std::io::Write;
use std::path::{Component, Path, PathBuf};

use super::not_regular;

/// Why a set of files was not written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SetError {
    /// Something is in the way (a file without `force`, a link, a FIFO, a
    /// folder that is a file): the user's to resolve. Nothing was written.
    Refused(String),
    /// Writing failed (a full disk, no permission): nothing of the set was
    /// left in the folder.
    Io(String),
}

impl std::fmt::Display for SetError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SetError::Refused(m) | SetError::Io(m) => f.write_str(m),
        }
    }
}

/// Whether `path` may receive a file of the set: nothing there, or (with
/// `force`) a regular file. A link is refused whatever it names.
fn check_one(path: &Path, force: bool) -> Result<(), SetError> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(SetError::Refused(format!("{}: {e}", path.display()))),
        Ok(m) if m.file_type().is_symlink() => Err(SetError::Refused(format!(
            "{} is a symbolic link: files are never written through a link; remove it or choose another folder",
            path.display()
        ))),
        Ok(m) => match not_regular(m.file_type()) {
            Some(what) => Err(SetError::Refused(format!(
                "{} is {what}, not a regular file: it is not replaced",
                path.display()
            ))),
            None if force => Ok(()),
            None => Err(SetError::Refused(format!(
                "{} exists: pass --force to replace it, or choose another folder",
                path.display()
            ))),
        },
    }
}

/// Check, before any work, that the files `names` can be written into
/// `dir`: `dir` is a folder (or a link to one) or does not exist yet; each
/// name is a plain file name; nothing is at any of them, or with `force`
/// only regular files (never a link).
pub fn check_set(dir: &Path, names: &[&str], force: bool) -> Result<(), SetError> {
    match std::fs::metadata(dir) {
        Ok(m) if !m.is_dir() => {
            return Err(SetError::Refused(format!(
                "{} is not a folder: choose a folder to write into",
                dir.display()
            )));
        }
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(SetError::Refused(format!("{}: {e}", dir.display())));
        }
        _ => {}
    }
    for name in names {
        let mut parts = Path::new(name).components();
        if !matches!(
            (parts.next(), parts.next()),
            (Some(Component::Normal(_)), None)
        ) {
            return Err(SetError::Refused(format!(
                "{name:?} is not a plain file name: it would be written outside {}",
                dir.display()
            )));
        }
        check_one(&dir.join(name), force)?;
    }
    Ok(())
}

/// Write every file into `tmp` (a fresh folder); the first failure. The
/// tests' hook `fail_after` makes the write after that many files fail as
/// on a full disk.
fn write_all(
    tmp: &Path,
    files: &[(&str, &[u8])],
    fail_after: Option<usize>,
) -> std::io::Result<()> {
    for (written, (name, contents)) in files.iter().enumerate() {
        if fail_after.is_some_and(|n| written >= n) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::StorageFull,
                "No space left on device (injected)",
            ));
        }
        let mut f = std::fs::File::create_new(tmp.join(name))?;
        f.write_all(contents)?;
        f.sync_all()?;
    }
    Ok(())
}

/// Give the new file at `path` the permissions and owner of `existing`.
fn keep_looks(path: &Path, existing: &std::fs::Metadata) -> std::io::Result<()> {
    let file = std::fs::File::open(path)?;
    super::keep_owner(&file, existing)?;
    file.set_permissions(existing.permissions())
}

/// Move the written files from `tmp` to their names in `dir`, in order;
/// on failure the files that were new are removed again (a file replaced
/// with `force` stays replaced).
fn place_all(tmp: &Path, dir: &Path, files: &[(&str, &[u8])], force: bool) -> Result<(), SetError> {
    let mut placed: Vec<PathBuf> = Vec::new();
    let mut result = Ok(());
    for (name, _) in files {
        let from = tmp.join(name);
        let to = dir.join(name);
        let moved = check_one(&to, force).and_then(|()| {
            let existing = std::fs::symlink_metadata(&to).ok();
            let exists = existing.is_some();
            let done = match existing {
                // A replaced file keeps its permissions and owner.
                Some(m) => keep_looks(&from, &m).and_then(|()| std::fs::rename(&from, &to)),
                None => super::place_new(&from, &to),
            };
            done.map(|()| !exists).map_err(|e| match e.kind() {
                std::io::ErrorKind::AlreadyExists => SetError::Refused(format!(
                    "{} appeared while the files were made: pass --force to replace it",
                    to.display()
                )),
                _ => SetError::Io(format!("{}: cannot write {name}: {e}", dir.display())),
            })
        });
        match moved {
            Ok(true) => placed.push(to),
            Ok(false) => {}
            Err(e) => {
                result = Err(e);
                break;
            }
        }
    }
    if result.is_err() {
        for p in placed {
            let _ = std::fs::remove_file(p);
        }
    }
    result
}

/// Write `files` (name, contents) into `dir`, made if missing, all or
/// nothing: checked as [`check_set`] does, written into a temporary folder
/// inside `dir`, then moved to their names in order (so that a file that
/// links the others, written last, never links a missing one). A file
/// that appeared since the check is not replaced without `force`. On a
/// failure nothing new is left in `dir` (nor `dir`, if it was made here),
/// and the message names `dir`, not the temporary folder.
pub fn save_set(dir: &Path, files: &[(&str, &[u8])], force: bool) -> Result<(), SetError> {
    save_set_failing(dir, files, force, None)
}

/// [`save_set`], with the tests' hook of [`write_all`].
pub(super) fn save_set_failing(
    dir: &Path,
    files: &[(&str, &[u8])],
    force: bool,
    fail_after: Option<usize>,
) -> Result<(), SetError> {
    let names: Vec<&str> = files.iter().map(|(n, _)| *n).collect();
    check_set(dir, &names, force)?;
    let made = !dir.exists();
    std::fs::create_dir_all(dir)
        .map_err(|e| SetError::Io(format!("{}: cannot make the folder: {e}", dir.display())))?;
    let result = tempfile::Builder::new()
        .prefix(".evopath-")
        .tempdir_in(dir)
        .map_err(|e| {
            SetError::Io(format!(
                "{}: cannot write in the folder: {e}",
                dir.display()
            ))
        })
        .and_then(|tmp| {
            write_all(tmp.path(), files, fail_after).map_err(|e| {
                SetError::Io(format!(
                    "{}: cannot write the files ({e}): nothing was left there",
                    dir.display()
                ))
            })?;
            place_all(tmp.path(), dir, files, force)
        });
    if result.is_err() && made {
        let _ = std::fs::remove_dir(dir);
    }
    super::sync_folder(dir);
    result
}
