//! What a save does to the user's files: permissions kept, read-only files
//! and folders refused, links written through, temporary files random and
//! never left behind, long names, and comments kept where nothing changed.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

mod support;

use evopath_engine::map::{Cell, Map};

fn mode(p: &Path) -> u32 {
    std::fs::metadata(p).unwrap().permissions().mode() & 0o777
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn edited() -> Map {
    let mut m = Map::initial();
    m.set_obstacle(Cell::new(5, 5), true);
    m
}

#[test]
fn a_save_keeps_the_permissions_of_the_file_it_replaces() {
    let scratch = support::scratch();
    let dir = scratch.path().to_path_buf();
    let p = dir.join("private.toml");
    std::fs::write(&p, Map::initial().to_toml()).unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o600)).unwrap();
    edited().save(&p).unwrap();
    assert_eq!(mode(&p), 0o600);
    assert_eq!(Map::load(&p).unwrap(), edited());
    assert_eq!(names(&dir), ["private.toml"], "no temporary file left");
}

#[test]
fn a_new_file_gets_the_usual_permissions_not_a_temporary_files() {
    let scratch = support::scratch();
    let dir = scratch.path().to_path_buf();
    let p = dir.join("new.toml");
    edited().save(&p).unwrap();
    // 0666 less the umask: readable by the group at least under the usual 022 / 002.
    assert_ne!(mode(&p) & 0o044, 0, "mode {:o}", mode(&p));
}

#[test]
fn a_read_only_file_is_refused_and_left_as_it_was() {
    let scratch = support::scratch();
    let dir = scratch.path().to_path_buf();
    let p = dir.join("locked.toml");
    std::fs::write(&p, "# mine\n").unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o444)).unwrap();
    let e = edited().save(&p).unwrap_err().to_string();
    assert!(e.contains("read-only"), "{e}");
    assert!(e.contains("locked.toml"), "{e}");
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "# mine\n");
    assert_eq!(names(&dir), ["locked.toml"]);
}

#[test]
fn a_link_is_written_through_to_its_target() {
    let scratch = support::scratch();
    let dir = scratch.path().to_path_buf();
    let target = dir.join("real.toml");
    std::fs::write(&target, Map::initial().to_toml()).unwrap();
    let link = dir.join("link.toml");
    std::os::unix::fs::symlink("real.toml", &link).unwrap();
    edited().save(&link).unwrap();
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(Map::load(&target).unwrap(), edited());
    // A dangling link creates its target.
    let dangling = dir.join("dangling.toml");
    std::os::unix::fs::symlink("made.toml", &dangling).unwrap();
    edited().save(&dangling).unwrap();
    assert_eq!(Map::load(&dir.join("made.toml")).unwrap(), edited());
}

#[test]
fn a_planted_link_at_the_old_temporary_name_is_not_followed() {
    let scratch = support::scratch();
    let dir = scratch.path().to_path_buf();
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious\n").unwrap();
    // The name a save once used for its temporary file.
    let planted = dir.join(format!(".m.toml.{}.tmp", std::process::id()));
    std::os::unix::fs::symlink(&victim, &planted).unwrap();
    edited().save(&dir.join("m.toml")).unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious\n");
    assert_eq!(Map::load(&dir.join("m.toml")).unwrap(), edited());
}

#[test]
fn a_legal_long_name_saves() {
    let scratch = support::scratch();
    let dir = scratch.path().to_path_buf();
    let name = format!("{}.toml", "n".repeat(245));
    assert_eq!(name.len(), 250);
    let p = dir.join(&name);
    edited().save(&p).unwrap();
    assert_eq!(Map::load(&p).unwrap(), edited());
    assert_eq!(names(&dir), [name]);
}

#[test]
fn a_folder_is_not_a_file_name() {
    let scratch = support::scratch();
    let dir = scratch.path().to_path_buf();
    let sub = dir.join("somedir");
    std::fs::create_dir(&sub).unwrap();
    for p in [sub.clone(), PathBuf::from(format!("{}/", sub.display()))] {
        let e = edited().save(&p).unwrap_err().to_string();
        assert!(e.contains("folder"), "{e}");
    }
    assert!(names(&sub).is_empty());
}

#[test]
fn comments_and_layout_stay_where_nothing_changed() {
    let original = "# My map, drawn by hand.\nname = \"hand\" # the title\nwidth = 4\nheight = 3\n\n# Cells, bottom row first.\nobstacles = [6, 7] # the wall\nstart = 1\ntarget = 12\n\n[objective]\n# Safety matters a lot here.\ngamma = 20\n";
    let map = Map::from_toml(original, None).unwrap();
    // Unchanged: the same text.
    assert_eq!(map.to_toml_over(original), original);
    // One obstacle more and another weight: only those values change.
    let mut m = map.clone();
    m.set_obstacle(Cell::new(3, 1), true);
    m.objective.alpha = 2.0;
    let text = m.to_toml_over(original);
    assert_eq!(Map::from_toml(&text, None).unwrap(), m);
    for kept in [
        "# My map, drawn by hand.",
        "name = \"hand\" # the title",
        "# Cells, bottom row first.",
        "# the wall",
        "# Safety matters a lot here.",
        "gamma = 20",
    ] {
        assert!(text.contains(kept), "lost {kept:?} in\n{text}");
    }
    assert!(text.contains("obstacles = [6, 7, 8]"), "{text}");
    assert!(text.contains("alpha = 2"), "{text}");
    // The picture form keeps its comments too.
    let builtin = evopath_engine::map::BUILTIN[0].1;
    let mut b = Map::initial();
    b.planner.waypoints = 3;
    let text = b.to_toml_over(builtin);
    assert_eq!(Map::from_toml(&text, None).unwrap(), b);
    let comments = |t: &str| {
        t.lines()
            .filter(|l| l.trim_start().starts_with('#'))
            .count()
    };
    assert_eq!(comments(&text), comments(builtin));
}

#[test]
fn dropped_events_leave_the_file_without_them() {
    let original = evopath_engine::map::BUILTIN[0].1;
    let mut m = Map::initial();
    assert!(!m.events.is_empty());
    m.events.clear();
    let text = m.to_toml_over(original);
    assert!(!text.contains("[[events]]"), "{text}");
    assert_eq!(Map::from_toml(&text, None).unwrap(), m);
}
