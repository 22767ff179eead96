use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::Path;
use std::time::{Duration, Instant};

use super::set::save_set_failing;
use super::*;

fn mkfifo(path: &Path) {
    let ok = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "mkfifo {}", path.display());
}

fn is_fifo(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_fifo())
}

#[test]
fn a_fifo_is_never_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.svg");
    mkfifo(&fifo);
    let e = save_atomic(&fifo, "<svg/>").unwrap_err().to_string();
    assert!(e.contains("a FIFO (named pipe), not a regular file"), "{e}");
    assert!(is_fifo(&fifo), "the FIFO is still there");
    // Nor through a link to it.
    let link = dir.path().join("link.svg");
    std::os::unix::fs::symlink(&fifo, &link).unwrap();
    assert!(save_atomic(&link, "<svg/>").is_err());
    assert!(is_fifo(&fifo));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn a_device_is_never_replaced() {
    // /dev/null itself is only looked at: the refusal comes before any write.
    let e = check_replaceable(Path::new("/dev/null"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("a character device"), "{e}");
}

#[test]
fn reading_a_fifo_does_not_wait() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("map.toml");
    mkfifo(&fifo);
    let started = Instant::now();
    let (tx, rx) = std::sync::mpsc::channel();
    let path = fifo.clone();
    std::thread::spawn(move || {
        let _ = tx.send(read_regular(&path, 1024).map_err(|e| e.to_string()));
    });
    let got = rx
        .recv_timeout(Duration::from_secs(20))
        .expect("read_regular returned (it did not wait for a writer)");
    let e = got.unwrap_err();
    assert!(e.contains("FIFO"), "{e}");
    assert!(started.elapsed() < Duration::from_secs(20));
}

#[test]
fn reading_stops_at_the_cap() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    std::fs::write(&big, vec![b'#'; 2 * 1024 * 1024 + 1]).unwrap();
    let e = read_regular(&big, 2 * 1024 * 1024).unwrap_err().to_string();
    assert!(e.contains("larger than 2 MB"), "{e}");
    assert_eq!(
        read_regular(&big, 4 * 1024 * 1024).unwrap().len(),
        2 * 1024 * 1024 + 1
    );
    let e = read_regular(Path::new("/dev/zero"), 1024)
        .unwrap_err()
        .to_string();
    assert!(e.contains("character device"), "{e}");
}

#[test]
fn a_replaced_file_keeps_its_mode_and_owner() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a.toml");
    std::fs::write(&file, "old").unwrap();
    std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o640)).unwrap();
    let root = my_uid() == 0;
    if root {
        std::os::unix::fs::chown(&file, Some(4321), Some(4321)).unwrap();
    }
    save_atomic(&file, "new").unwrap();
    let m = std::fs::metadata(&file).unwrap();
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "new");
    assert_eq!(m.permissions().mode() & 0o7777, 0o640);
    if root {
        assert_eq!((m.uid(), m.gid()), (4321, 4321));
        assert_eq!(foreign_owner(&file), Some(4321));
    } else {
        assert_eq!(foreign_owner(&file), None);
    }
}

#[test]
fn another_users_file_is_foreign() {
    assert!(foreign(1000, 0));
    assert!(foreign(0, 1000));
    assert!(!foreign(1000, 1000));
    assert_eq!(foreign_owner(Path::new("/nonexistent/evopath")), None);
}

#[test]
fn a_new_file_is_never_written_over_anything() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a.recover");
    save_new(&file, "one").unwrap();
    let e = save_new(&file, "two").unwrap_err();
    assert_eq!(e.kind(), std::io::ErrorKind::AlreadyExists);
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "one");
    // A planted link, dangling or not, is not written through.
    let outside = dir.path().join("outside");
    let link = dir.path().join("b.recover");
    std::os::unix::fs::symlink(&outside, &link).unwrap();
    assert!(save_new(&link, "two").is_err());
    assert!(!outside.exists());
    let leftovers = std::fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(leftovers, 2, "no temporary file is left");
}

#[test]
fn a_set_refuses_links_and_existing_files_before_any_write() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    std::fs::create_dir(&out).unwrap();
    let outside = dir.path().join("outside.svg");
    std::os::unix::fs::symlink(&outside, out.join("a.svg")).unwrap();
    let files: [(&str, &[u8]); 2] = [("a.svg", b"A"), ("README.md", b"R")];
    for force in [false, true] {
        let e = save_set(&out, &files, force).unwrap_err();
        assert!(matches!(&e, SetError::Refused(m) if m.contains("a.svg is a symbolic link")));
    }
    assert!(!outside.exists(), "nothing was created outside the folder");
    assert!(!out.join("README.md").exists());
    std::fs::remove_file(out.join("a.svg")).unwrap();
    std::fs::write(out.join("a.svg"), "old").unwrap();
    let e = save_set(&out, &files, false).unwrap_err();
    assert!(e.to_string().contains("a.svg exists: pass --force"), "{e}");
    assert_eq!(std::fs::read_to_string(out.join("a.svg")).unwrap(), "old");
    std::fs::set_permissions(out.join("a.svg"), std::fs::Permissions::from_mode(0o600)).unwrap();
    save_set(&out, &files, true).unwrap();
    assert_eq!(std::fs::read_to_string(out.join("a.svg")).unwrap(), "A");
    let mode = std::fs::metadata(out.join("a.svg"))
        .unwrap()
        .permissions()
        .mode();
    assert_eq!(mode & 0o7777, 0o600, "a replaced file keeps its mode");
    assert_eq!(std::fs::read_to_string(out.join("README.md")).unwrap(), "R");
    let e = check_set(&out, &["../b.svg"], true).unwrap_err();
    assert!(e.to_string().contains("not a plain file name"), "{e}");
}

#[test]
fn a_file_that_appears_after_the_check_is_kept() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    let files: [(&str, &[u8]); 2] = [("a.svg", b"A"), ("README.md", b"R")];
    check_set(&out, &["a.svg", "README.md"], false).unwrap();
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("README.md"), "mine").unwrap();
    let e = save_set(&out, &files, false).unwrap_err();
    assert!(e.to_string().contains("README.md exists"), "{e}");
    assert_eq!(
        std::fs::read_to_string(out.join("README.md")).unwrap(),
        "mine"
    );
    assert!(!out.join("a.svg").exists());
}

#[test]
fn a_full_disk_leaves_nothing_half_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    let files: [(&str, &[u8]); 3] = [("a.svg", b"A"), ("b.svg", b"B"), ("README.md", b"R")];
    let e = save_set_failing(&out, &files, false, Some(2)).unwrap_err();
    let SetError::Io(m) = &e else {
        panic!("an I/O failure: {e:?}")
    };
    assert!(m.starts_with(&out.display().to_string()), "{m}");
    assert!(m.contains("No space left on device"), "{m}");
    assert!(
        !m.contains(".evopath-"),
        "the temporary folder is not named: {m}"
    );
    assert!(!out.exists(), "the folder made for the set is gone again");
    // Into a folder that was there: it is left as it was.
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "keep").unwrap();
    assert!(save_set_failing(&out, &files, false, Some(1)).is_err());
    let left: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("notes.txt")]);
}
