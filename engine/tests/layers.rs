//! The engine is a stack: each module uses only the ones below it, and the
//! TUI is a stack of its own on top. This test reads every source file and
//! fails when a module names one on its own level or above (tests at the end
//! of a file, after `#[cfg(test)]`, may use anything).

use std::collections::BTreeSet;
use std::path::Path;

/// Each unit and its level; a unit may use only units on lower levels.
const LEVELS: &[(&str, u32)] = &[
    // engine
    ("geometry", 0),
    ("number", 0),
    ("text", 0),
    ("solver", 1),
    ("map", 2),
    ("objective", 3),
    ("reference", 3),
    ("optimum", 4),
    ("planning", 4),
    ("astar", 4),
    ("anyangle", 5),
    ("experiment", 5),
    ("drive", 5),
    ("scenario", 5),
    ("suite", 6),
    ("figure", 6),
    ("report", 7),
    // the TUI, on top of the engine
    ("tui::action", 10),
    ("tui::theme", 10),
    ("tui::edit", 10),
    ("tui::params", 10),
    ("tui::picker", 10),
    ("tui::export", 10),
    ("tui::recovery", 10),
    ("tui::worker", 10),
    ("tui::drive", 10),
    ("tui::keys", 11),
    ("tui::events", 11),
    ("tui::ui::layout", 11),
    ("tui::input", 12),
    ("tui::app", 13),
    ("tui::ui", 14),
    ("tui", 15),
];

fn level(unit: &str) -> Option<u32> {
    LEVELS.iter().find(|(u, _)| *u == unit).map(|(_, l)| *l)
}

/// The unit a module path belongs to.
fn unit(path: &[String]) -> String {
    match path {
        // The layer folders: a module keeps its own name (lib.rs re-exports
        // it so), and the folder's mod.rs only declares them.
        [folder, rest @ ..] if ["base", "plan", "study"].contains(&folder.as_str()) => {
            if rest.is_empty() {
                "crate".into()
            } else {
                unit(rest)
            }
        }
        [t, u, l, ..] if t == "tui" && u == "ui" && l == "layout" => "tui::ui::layout".into(),
        [t, u, ..] if t == "tui" => format!("tui::{u}"),
        [first, ..] => first.clone(),
        [] => "crate".into(),
    }
}

/// The module path of a file under src/ (`tui/ui/mod.rs` -> tui, ui).
fn module_of(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if let Some(last) = parts.pop() {
        let stem = last.trim_end_matches(".rs");
        if stem != "mod" && stem != "lib" {
            parts.push(stem.to_string());
        }
    }
    parts
}

/// Every module path that `code` (the file of module `here`) names through
/// `crate::` or `super::`.
fn references(code: &str, here: &[String]) -> BTreeSet<Vec<String>> {
    let code = code.split("#[cfg(test)]").next().unwrap_or("");
    let bytes: Vec<char> = code.chars().collect();
    let mut out = BTreeSet::new();
    let mut i = 0;
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    while i < bytes.len() {
        let rest: String = bytes[i..bytes.len().min(i + 7)].iter().collect();
        let starts_word = i == 0 || !ident(bytes[i - 1]);
        let (mut base, mut j) = if starts_word && rest.starts_with("crate::") {
            (Vec::new(), i + 7)
        } else if starts_word && rest.starts_with("super::") {
            let mut b = here.to_vec();
            b.pop();
            (b, i + 7)
        } else {
            i += 1;
            continue;
        };
        // Further `super::` steps.
        while bytes[j..].iter().take(7).collect::<String>() == "super::" {
            base.pop();
            j += 7;
        }
        // One name, or a `{a, b::c}` group (first name of each item).
        if bytes.get(j) == Some(&'{') {
            let end = bytes[j..]
                .iter()
                .position(|&c| c == '}')
                .map_or(bytes.len(), |e| j + e);
            let group: String = bytes[j + 1..end].iter().collect();
            for item in group.split(',') {
                let name: String = item.trim().chars().take_while(|&c| ident(c)).collect();
                let mut p = base.clone();
                // A module (lower case); `self` or an item names `base` itself.
                if name.starts_with(|c: char| c.is_lowercase()) && name != "self" {
                    p.push(name);
                }
                out.insert(p);
            }
            i = end;
        } else {
            let mut p = base.clone();
            let mut k = j;
            // Module names are lower case; the first other name is an item
            // of the module named so far.
            loop {
                let name: String = bytes[k..].iter().take_while(|&&c| ident(c)).collect();
                if !name.starts_with(|c: char| c.is_lowercase()) {
                    break;
                }
                k += name.chars().count();
                p.push(name);
                if bytes[k..].iter().take(2).collect::<String>() == "::" {
                    k += 2;
                } else {
                    break;
                }
            }
            out.insert(p);
            i = k.max(i + 1);
        }
    }
    out
}

/// The upward or sideways uses in one file: (from unit, to unit).
fn violations(code: &str, here: &[String]) -> Vec<(String, String)> {
    let from = unit(here);
    let Some(lf) = level(&from) else {
        return vec![(from, "<a unit missing from LEVELS>".into())];
    };
    let mut bad = Vec::new();
    for r in references(code, here) {
        // A reference inside the same unit, or to an item of the crate root.
        let to = unit(&r);
        if to == from {
            continue;
        }
        match level(&to) {
            Some(lt) if lt < lf => {}
            _ => bad.push((from.clone(), to)),
        }
    }
    bad
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src is readable").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn every_module_uses_only_the_ones_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut bad = Vec::new();
    let mut checked = 0;
    for f in files {
        let rel = f.strip_prefix(&src).unwrap().to_path_buf();
        let first = rel.iter().next().unwrap().to_string_lossy().into_owned();
        // The binary (main.rs and the CLI) sits on top of everything.
        if first == "main.rs" || first == "cli" || first == "lib.rs" {
            continue;
        }
        // A layer folder's mod.rs only declares the modules in it.
        if module_of(&rel).len() == 1 && ["base", "plan", "study"].contains(&first.as_str()) {
            continue;
        }
        let code = std::fs::read_to_string(&f).unwrap();
        for (from, to) in violations(&code, &module_of(&rel)) {
            bad.push(format!("{}: {from} uses {to}", rel.display()));
        }
        checked += 1;
    }
    assert!(checked > 20, "only {checked} files read");
    assert!(
        bad.is_empty(),
        "uses that go up the stack:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_check_catches_an_upward_use() {
    let here = vec!["map".to_string(), "file".to_string()];
    let code =
        "use crate::objective::Evaluator;\nuse super::{Cell, Map};\nuse crate::solver::Ranking;\n";
    assert_eq!(
        violations(code, &here),
        vec![("map".to_string(), "objective".to_string())]
    );
    let here = vec!["tui".to_string(), "ui".to_string(), "layout".to_string()];
    let code = "use super::super::app::View;\nuse crate::map::Map;\n";
    assert_eq!(
        violations(code, &here),
        vec![("tui::ui::layout".to_string(), "tui::app".to_string())]
    );
    let here = vec!["solver".to_string(), "local".to_string()];
    let code = "use super::driver::Counted;\n#[cfg(test)]\nmod tests { use crate::map::Map; }\n";
    assert!(violations(code, &here).is_empty());
}
