//! The TUI's files, second round (issue 22), through the real loop: a file
//! changed on disk since it was opened, another user's file, a FIFO where
//! the map was, a FIFO in the picker's folders or typed in it, and the
//! recovery files (a planted link, an older one kept, both offered).

mod common;

use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::mpsc;
use std::time::Duration;

use common::tui::{Session, scratch};
use evopath::tui::popups::{Popup, Question};
use evopath::tui::{self, Options};
use evopath_engine::map::{Map, Source};
use ratatui::crossterm::event::{KeyCode, KeyModifiers};

fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "mkfifo {}", path.display());
}

fn is_fifo(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_fifo())
}

/// The TUI on the map file `file`, its maps folder `maps_dir`.
fn session_on(file: &Path, maps_dir: &Path) -> Session {
    let options = Options {
        offer_recovery: true,
        maps_dir: maps_dir.to_path_buf(),
        ..common::tui::options()
    };
    let map = Map::load(file).unwrap();
    Session::start(map, Source::File(file.to_path_buf()), options, (120, 40))
}

/// Add an obstacle (a click on a free cell).
fn edit(s: &mut Session) {
    let at = s.cell(0, 9);
    s.down(at).up(at);
    s.run();
    assert!(s.dirty());
}

/// Run `f` in a thread; fail if it has not ended within 20 s (it waited
/// on a FIFO).
fn within<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(Duration::from_secs(20)) {
        Ok(v) => v,
        Err(_) => panic!("{what} did not end within 20 s: the TUI froze"),
    }
}

fn ztype_in(dir: &Path, name: &str) -> PathBuf {
    let file = dir.join(name);
    std::fs::write(&file, evopath_engine::map::BUILTIN[2].1).unwrap();
    file
}

#[test]
fn a_file_changed_on_disk_is_not_overwritten_without_asking() {
    let scratch = scratch();
    let file = ztype_in(scratch.path(), "z.toml");
    let mut s = session_on(&file, scratch.path());
    edit(&mut s);
    // Another TUI saves the file meanwhile.
    let mut theirs = Map::initial();
    theirs.name = "theirs".into();
    let text = theirs.to_toml();
    std::fs::write(&file, &text).unwrap();
    s.ch('w');
    s.run();
    let screen = s.screen();
    assert!(screen.contains("changed on disk since you"), "{screen}");
    let asked = matches!(
        s.app.popups().open(),
        Some(Popup::Question(Question::Changed(saving))) if saving.path == file
    );
    assert!(asked, "{screen}");
    assert!(screen.contains("r: reload"), "{screen}");
    s.ch('n');
    s.run();
    assert_eq!(std::fs::read_to_string(&file).unwrap(), text, "theirs kept");
    assert!(s.dirty());
    // `r` reads their version.
    s.ch('w');
    s.ch('r');
    s.run();
    assert_eq!(s.map().name, "theirs", "{:?}", s.status());
    assert!(!s.dirty());
    // Changed again, then `y` overwrites it with these edits.
    edit(&mut s);
    std::fs::write(&file, evopath_engine::map::BUILTIN[2].1).unwrap();
    s.ch('w');
    s.ch('y');
    s.run();
    assert!(!s.dirty(), "{:?}", s.status());
    assert_eq!(Map::load(&file).unwrap(), *s.map());
    // Saved: the next save of the same file asks nothing.
    edit(&mut s);
    s.ch('w');
    s.run();
    assert!(!s.dirty(), "{:?}", s.status());
}

#[test]
fn another_users_file_is_asked_about_and_keeps_its_owner_and_mode() {
    let scratch = scratch();
    let file = ztype_in(scratch.path(), "z.toml");
    std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o664)).unwrap();
    let root = evopath_engine::save::my_uid() == 0;
    if root {
        std::os::unix::fs::chown(&file, Some(4321), Some(4321)).unwrap();
    }
    let mut s = session_on(&file, scratch.path());
    edit(&mut s);
    s.ch('w');
    s.run();
    if root {
        let asked = matches!(
            s.app.popups().open(),
            Some(Popup::Question(Question::Foreign { owner: 4321, .. }))
        );
        assert!(asked, "{}", s.screen());
        assert!(s.screen().contains("another user"), "{}", s.screen());
        s.ch('n');
        s.run();
        assert!(s.dirty(), "not saved");
        s.ch('w');
        s.ch('y');
        s.run();
    }
    assert!(!s.dirty(), "{:?}", s.status());
    assert_eq!(Map::load(&file).unwrap(), *s.map());
    let m = std::fs::metadata(&file).unwrap();
    assert_eq!(m.permissions().mode() & 0o7777, 0o664, "the mode is kept");
    if root {
        assert_eq!((m.uid(), m.gid()), (4321, 4321), "the owner is kept");
    } else {
        eprintln!("not root: the owner part is tested in the engine's unit tests");
    }
}

#[test]
fn a_fifo_where_the_map_was_is_never_replaced() {
    let scratch = scratch();
    let file = ztype_in(scratch.path(), "z.toml");
    let path = file.clone();
    let (status, dirty) = within("saving over a FIFO", move || {
        let mut s = session_on(&path, path.parent().unwrap());
        edit(&mut s);
        std::fs::remove_file(&path).unwrap();
        mkfifo(&path);
        s.ch('w');
        s.ch('y'); // the file changed on disk: overwrite
        s.run();
        (s.status().unwrap_or_default().to_string(), s.dirty())
    });
    assert!(
        status.contains("a FIFO (named pipe), not a regular file"),
        "{status}"
    );
    assert!(dirty, "the edits are kept");
    assert!(is_fifo(&file));
}

#[test]
fn the_picker_lists_only_regular_files_and_never_waits_on_a_fifo() {
    let scratch = scratch();
    let dir = scratch.path().to_path_buf();
    let file = ztype_in(&dir, "z.toml");
    mkfifo(&dir.join("trap.toml"));
    let labels = within("opening the picker", move || {
        let mut s = session_on(&file, &dir);
        s.ch('o');
        s.run();
        let Some(Popup::Picker(p)) = s.app.popups().open() else {
            panic!("the picker is open: {}", s.screen())
        };
        p.entries()
            .iter()
            .map(tui::picker::label)
            .collect::<Vec<_>>()
    });
    assert!(labels.iter().any(|l| l.ends_with("z.toml")), "{labels:?}");
    assert!(!labels.iter().any(|l| l.contains("trap")), "{labels:?}");
}

#[test]
fn a_fifo_typed_in_the_picker_is_refused_at_once() {
    let scratch = scratch();
    let dir = scratch.path().to_path_buf();
    let file = ztype_in(&dir, "z.toml");
    let fifo = dir.join("typed.toml");
    mkfifo(&fifo);
    let typed = fifo.display().to_string();
    let (status, name) = within("opening a FIFO", move || {
        let mut s = session_on(&file, &dir);
        s.ch('o');
        for c in typed.chars() {
            s.ch(c);
        }
        s.key(KeyCode::Enter, KeyModifiers::NONE);
        s.run();
        (
            s.status().unwrap_or_default().to_string(),
            s.map().name.clone(),
        )
    });
    assert!(status.contains("cannot open"), "{status}");
    assert!(status.contains("a FIFO (named pipe)"), "{status}");
    assert_eq!(name, Map::builtin("ztype").unwrap().name);
}

#[test]
fn a_planted_recovery_link_is_not_written_through_and_an_older_file_is_kept() {
    let scratch = scratch();
    let dir = scratch.path();
    let file = ztype_in(dir, "z.toml");
    let source = Source::File(file.clone());
    let outside = dir.join("outside.toml");
    std::os::unix::fs::symlink(&outside, dir.join("z.toml.recover")).unwrap();
    let mut edited = Map::load(&file).unwrap();
    edited.clear_obstacles();
    let first = tui::recovery::write(&edited, &source).unwrap();
    assert_eq!(first, dir.join("z.toml.recover-2"));
    assert!(!outside.exists(), "nothing written through the link");
    let mut again = edited.clone();
    again.name = "again".into();
    std::thread::sleep(Duration::from_millis(20));
    let second = tui::recovery::write(&again, &source).unwrap();
    assert_eq!(second, dir.join("z.toml.recover-3"));
    assert_eq!(Map::load(&first).unwrap(), edited, "the older one is kept");
    // The next open offers both, newest first (never the link).
    let mut s = session_on(&file, dir);
    let offered = |s: &Session| match s.app.popups().open() {
        Some(Popup::Question(Question::Recover { path, .. })) => Some(path.clone()),
        _ => None,
    };
    assert_eq!(offered(&s), Some(second.clone()), "{}", s.screen());
    s.ch('n');
    s.run();
    assert_eq!(offered(&s), Some(first.clone()), "{}", s.screen());
    s.ch('y');
    s.run();
    assert_eq!(*s.map(), edited);
    assert_eq!(offered(&s), None);
}
