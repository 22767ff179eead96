//! The docs against the program: docs/model.md's built-in maps (the cells
//! it lists and the pictures it shows) and the README's claims about map
//! files and commands.

mod common;

use common::{evopath, scratch, stderr, stdout, write};
use evopath_engine::map::{BUILTIN, Map};

fn model_md() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/model.md"))
        .expect("docs/model.md")
}

/// The numbers of a brace group: "12, 13" or "31-36".
fn cells_of(group: &str) -> Vec<usize> {
    let mut out = Vec::new();
    for part in group.split(',') {
        let part = part.trim();
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b): (usize, usize) =
                    (a.trim().parse().expect("a"), b.trim().parse().expect("b"));
                out.extend(a..=b);
            }
            None => out.push(
                part.parse()
                    .unwrap_or_else(|_| panic!("a cell number: {part:?}")),
            ),
        }
    }
    out
}

/// Each built-in map's paragraph in the "Built-in maps" section: from the
/// line that starts with its name in backticks to the end of the picture
/// after it.
fn paragraph<'a>(section: &'a str, name: &str) -> &'a str {
    let start = section
        .find(&format!("\n`{name}`"))
        .unwrap_or_else(|| panic!("docs/model.md describes `{name}`"));
    let rest = &section[start..];
    let open = rest.find("```").expect("a picture");
    let close = rest[open + 3..].find("```").expect("the picture ends") + open + 3;
    &rest[..close]
}

#[test]
fn the_built_in_maps_in_the_model_are_the_programs() {
    let text = model_md();
    let start = text.find("## Built-in maps").expect("the section");
    let end = text[start + 3..]
        .find("\n## ")
        .map_or(text.len(), |e| e + start + 3);
    let section = &text[start..end];
    for (name, _) in BUILTIN {
        let map = Map::builtin(name).expect("built-in");
        let par = paragraph(section, name);
        let (words, picture) = par.split_at(par.find("```").expect("a picture"));
        let mut listed: Vec<usize> = Vec::new();
        let mut rest = words;
        while let Some(open) = rest.find('{') {
            let close = rest[open..].find('}').expect("a closed brace") + open;
            listed.extend(cells_of(&rest[open + 1..close]));
            rest = &rest[close + 1..];
        }
        listed.sort_unstable();
        assert_eq!(
            listed,
            map.obstacle_numbers(),
            "docs/model.md lists the obstacles of `{name}`"
        );
        let drawn: Vec<&str> = picture
            .trim_start_matches("```")
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        let real = map.picture();
        let real: Vec<&str> = real.lines().map(str::trim).collect();
        assert_eq!(drawn, real, "docs/model.md draws `{name}` as it is");
    }
}

#[test]
fn a_map_saved_new_writes_every_setting_and_loads_back() {
    // The README: a new file (the TUI's save of a built-in map) is written
    // in the picture form with every setting.
    let map = Map::initial();
    let text = map.to_toml();
    for table in [
        "[objective]",
        "[planner]",
        "[planner.ps]",
        "[planner.ga]",
        "[planner.pso]",
        "[drive]",
    ] {
        assert!(text.contains(table), "{table} in\n{text}");
    }
    for key in ["alpha", "beta", "gamma", "c", "k", "penalty", "smoothness"] {
        assert!(
            text.lines()
                .any(|l| l.trim_start().starts_with(&format!("{key} ="))),
            "{key}"
        );
    }
    for key in [
        "waypoints",
        "mode",
        "ranking",
        "speed",
        "replan",
        "margin",
        "max_ticks",
        "event_ticks",
    ] {
        assert!(
            text.lines()
                .any(|l| l.trim_start().starts_with(&format!("{key} ="))),
            "{key}"
        );
    }
    assert_eq!(Map::from_toml(&text, None).ok(), Some(map));
}

#[test]
fn optimum_in_continuous_mode_says_why_not() {
    let o = evopath(&["optimum", "--map", "initial", "--mode", "continuous"]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(err.contains("continuous"), "{err}");
    assert!(
        err.contains("cell mode"),
        "the message says where it is defined: {err}"
    );
}

#[test]
fn show_on_a_benchmark_map_suggests_import() {
    let dir = scratch("show-map");
    let path = write(
        &dir,
        "tiny.map",
        "type octile\nheight 2\nwidth 2\nmap\n..\n..\n",
    );
    let o = evopath(&["show", "--map", &path]);
    assert!(!o.status.success(), "{}", stdout(&o));
    let err = stderr(&o);
    assert!(err.contains("evopath import"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
