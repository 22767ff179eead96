//! The engine is a stack of layers: each module uses only modules of lower
//! layers (the numbering is the one of `engine/src/lib.rs` and the README).
//!
//! What this test checks, and how:
//! - It parses every `.rs` file under `engine/src` with `syn` (whole files,
//!   not a text scan) and leaves out only items marked `#[cfg(test)]`,
//!   wherever they stand in the file.
//! - It collects every path the code names: `use` trees with their nested
//!   groups, renames and globs; paths in types, expressions and patterns;
//!   and `crate::`/`super::`/`self::` paths inside macro calls (whose
//!   bodies `syn` leaves as tokens). Paths through a name that a `use`
//!   brought in are followed to where the `use` points.
//! - It resolves each one to the module it names and fails when a module
//!   names one of its own layer's other units or of a higher layer.
//! - Inside one unit, the files must not use each other in a circle
//!   (a file may use its parent module, which holds the unit's shared
//!   vocabulary).
//! - Every file belongs to a unit of the table below, or is a declaration
//!   file (`lib.rs`, a layer folder's `mod.rs`) that holds nothing but
//!   `mod` items and re-exports.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use syn::visit::Visit;

/// The layers, lowest first: (number, units). A unit is a module as
/// `lib.rs` exports it (`evopath_engine::geometry`), wherever its folder
/// puts its file.
const LAYERS: &[(u32, &[&str])] = &[
    (1, &["geometry", "number", "text", "save"]),
    (2, &["solver"]),
    (3, &["map"]),
    (4, &["objective"]),
    (5, &["optimum", "reference"]),
    (6, &["planning", "method"]),
    (7, &["experiment", "scenario", "drive"]),
    (8, &["suite", "figure"]),
    (9, &["animation"]),
    (10, &["report"]),
];

/// Folders of `src` that group units of a layer and are not units
/// themselves.
const LAYER_FOLDERS: &[&str] = &["base", "plan", "study"];

fn layer(unit: &str) -> Option<u32> {
    LAYERS
        .iter()
        .find(|(_, units)| units.contains(&unit))
        .map(|(n, _)| *n)
}

/// The module path of a file relative to `src` (`solver/mod.rs` -> solver,
/// `base/geometry.rs` -> base, geometry; `lib.rs` -> the crate root).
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

/// The unit an absolute module path (without `crate`) lies in: its first
/// name, or its second below a layer folder. None for the crate root and
/// the layer folders themselves.
fn unit_of(path: &[String]) -> Option<String> {
    match path {
        [folder, unit, ..] if LAYER_FOLDERS.contains(&folder.as_str()) => Some(unit.clone()),
        [folder] if LAYER_FOLDERS.contains(&folder.as_str()) => None,
        [first, ..] => Some(first.clone()),
        [] => None,
    }
}

fn is_test_only(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().is_ident("cfg")
            && a.meta.require_list().is_ok_and(|l| {
                l.tokens
                    .to_string()
                    .split(|c: char| !c.is_alphanumeric() && c != '_')
                    .any(|w| w == "test")
            })
    })
}

/// Every path a file names, as written (a leading `crate`, `super` or
/// `self` kept), and the names its `use` items bind.
#[derive(Default)]
struct Names {
    paths: Vec<Vec<String>>,
    /// Name bound by a `use` -> the path it stands for.
    bound: BTreeMap<String, Vec<String>>,
    /// Whether the file holds anything but `mod` items and `pub use`.
    code: bool,
}

impl Names {
    fn use_tree(&mut self, prefix: &mut Vec<String>, tree: &syn::UseTree) {
        match tree {
            syn::UseTree::Path(p) => {
                prefix.push(p.ident.to_string());
                self.use_tree(prefix, &p.tree);
                prefix.pop();
            }
            syn::UseTree::Name(n) => {
                let name = n.ident.to_string();
                let mut full = prefix.clone();
                if name != "self" {
                    full.push(name.clone());
                }
                let bound = if name == "self" {
                    prefix.last().cloned().unwrap_or_default()
                } else {
                    name
                };
                self.bound.insert(bound, full.clone());
                self.paths.push(full);
            }
            syn::UseTree::Rename(r) => {
                let mut full = prefix.clone();
                if r.ident != "self" {
                    full.push(r.ident.to_string());
                }
                self.bound.insert(r.rename.to_string(), full.clone());
                self.paths.push(full);
            }
            syn::UseTree::Glob(_) => self.paths.push(prefix.clone()),
            syn::UseTree::Group(g) => {
                for t in &g.items {
                    self.use_tree(prefix, t);
                }
            }
        }
    }

    /// `crate::a::b`, `super::x` or `self::y` paths among the tokens of a
    /// macro call.
    fn tokens(&mut self, tokens: proc_macro2::TokenStream) {
        let flat: Vec<proc_macro2::TokenTree> = tokens.into_iter().collect();
        let mut i = 0;
        while i < flat.len() {
            if let proc_macro2::TokenTree::Group(g) = &flat[i] {
                self.tokens(g.stream());
                i += 1;
                continue;
            }
            let mut path = Vec::new();
            let mut j = i;
            while let Some(proc_macro2::TokenTree::Ident(id)) = flat.get(j) {
                path.push(id.to_string());
                let colons = matches!(
                    (flat.get(j + 1), flat.get(j + 2)),
                    (Some(proc_macro2::TokenTree::Punct(a)), Some(proc_macro2::TokenTree::Punct(b)))
                        if a.as_char() == ':' && b.as_char() == ':'
                );
                if !colons {
                    break;
                }
                j += 3;
            }
            if path.len() > 1 && ["crate", "super", "self"].contains(&path[0].as_str()) {
                self.paths.push(path);
                i = j + 1;
            } else {
                i += 1;
            }
        }
    }
}

impl<'ast> Visit<'ast> for Names {
    fn visit_item(&mut self, item: &'ast syn::Item) {
        let attrs: &[syn::Attribute] = match item {
            syn::Item::Mod(m) => &m.attrs,
            syn::Item::Fn(f) => &f.attrs,
            syn::Item::Impl(i) => &i.attrs,
            syn::Item::Use(u) => &u.attrs,
            syn::Item::Struct(s) => &s.attrs,
            syn::Item::Enum(e) => &e.attrs,
            syn::Item::Const(c) => &c.attrs,
            syn::Item::Static(s) => &s.attrs,
            syn::Item::Trait(t) => &t.attrs,
            syn::Item::Type(t) => &t.attrs,
            syn::Item::Macro(m) => &m.attrs,
            _ => &[],
        };
        if is_test_only(attrs) {
            return;
        }
        match item {
            syn::Item::Mod(m) if m.content.is_none() => {}
            syn::Item::Use(u) if !matches!(u.vis, syn::Visibility::Inherited) => {
                self.use_tree(&mut Vec::new(), &u.tree)
            }
            syn::Item::Use(u) => {
                self.code = true;
                self.use_tree(&mut Vec::new(), &u.tree)
            }
            _ => {
                self.code = true;
                syn::visit::visit_item(self, item);
            }
        }
    }

    fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
        if !is_test_only(&f.attrs) {
            syn::visit::visit_impl_item_fn(self, f);
        }
    }

    fn visit_path(&mut self, p: &'ast syn::Path) {
        self.paths
            .push(p.segments.iter().map(|s| s.ident.to_string()).collect());
        syn::visit::visit_path(self, p);
    }

    fn visit_macro(&mut self, m: &'ast syn::Macro) {
        self.tokens(m.tokens.clone());
        syn::visit::visit_macro(self, m);
    }
}

/// What one file names: the absolute module paths (without `crate`) of
/// every reference that goes through `crate`, `super`, `self` or a name a
/// `use` bound to one of those, and whether it holds code.
fn references(code: &str, here: &[String]) -> Result<(Vec<Vec<String>>, bool), String> {
    let file = syn::parse_file(code).map_err(|e| format!("does not parse: {e}"))?;
    let mut names = Names::default();
    names.visit_file(&file);
    // `super` of `a/b.rs` (module a::b) is a; of `a/mod.rs` (module a) it
    // is the crate root.
    let module: Vec<String> = here.to_vec();
    let resolve = |path: &[String], bound: &BTreeMap<String, Vec<String>>| -> Option<Vec<String>> {
        let mut out;
        let mut rest = path;
        match path.first().map(String::as_str) {
            Some("crate") => {
                out = Vec::new();
                rest = &path[1..];
            }
            Some("super") | Some("self") => {
                out = module.clone();
                while let Some(first) = rest.first() {
                    match first.as_str() {
                        "super" => {
                            out.pop()?;
                        }
                        "self" => {}
                        _ => break,
                    }
                    rest = &rest[1..];
                }
            }
            Some(first) => {
                let target = bound.get(first)?;
                if target.first().map(String::as_str) == Some(first) {
                    // `use std::x` or an external crate.
                    return None;
                }
                let mut via = target.clone();
                via.extend_from_slice(&path[1..]);
                return Some(via);
            }
            None => return None,
        }
        out.extend_from_slice(rest);
        Some(out)
    };
    let mut out = Vec::new();
    for p in &names.paths {
        let mut at = p.clone();
        // Follow names bound by `use` until the path is absolute.
        for _ in 0..8 {
            match at.first().map(String::as_str) {
                Some("crate") | Some("super") | Some("self") => break,
                Some(first) if names.bound.contains_key(first) => {
                    match resolve(&at, &names.bound) {
                        Some(next) if next != at => at = next,
                        _ => break,
                    }
                }
                _ => break,
            }
        }
        if let Some(abs) = resolve(&at, &BTreeMap::new()) {
            out.push(abs);
        }
    }
    Ok((out, names.code))
}

/// The layer violations of one file of module `here`: (its unit, the unit
/// it names).
fn violations(code: &str, here: &[String]) -> Result<Vec<(String, String)>, String> {
    let (refs, _) = references(code, here)?;
    let from = unit_of(here).ok_or("not in a unit")?;
    let lf = layer(&from).ok_or_else(|| format!("{from} is in no layer"))?;
    let mut bad = BTreeSet::new();
    for r in refs {
        let Some(to) = unit_of(&r) else { continue };
        if to == from {
            continue;
        }
        match layer(&to) {
            Some(lt) if lt < lf => {}
            _ => {
                bad.insert((from.clone(), to));
            }
        }
    }
    Ok(bad.into_iter().collect())
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src is readable").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The files of `src` with their module paths and text.
fn sources() -> Vec<(PathBuf, Vec<String>, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    files
        .into_iter()
        .map(|f| {
            let rel = f.strip_prefix(&src).unwrap().to_path_buf();
            let text = std::fs::read_to_string(&f).unwrap();
            let module = module_of(&rel);
            (rel, module, text)
        })
        .collect()
}

/// The file that holds module `path` (or the nearest module above it
/// that has a file), among `modules`.
fn file_of<'m>(
    path: &[String],
    modules: &'m BTreeMap<Vec<String>, PathBuf>,
) -> Option<&'m PathBuf> {
    (1..=path.len()).rev().find_map(|n| modules.get(&path[..n]))
}

/// Circles among the files of one unit, each as a list of files.
fn circles(edges: &BTreeMap<PathBuf, BTreeSet<PathBuf>>) -> Vec<Vec<PathBuf>> {
    fn walk(
        at: &PathBuf,
        edges: &BTreeMap<PathBuf, BTreeSet<PathBuf>>,
        stack: &mut Vec<PathBuf>,
        done: &mut BTreeSet<PathBuf>,
        found: &mut Vec<Vec<PathBuf>>,
    ) {
        if let Some(i) = stack.iter().position(|s| s == at) {
            found.push(stack[i..].to_vec());
            return;
        }
        if done.contains(at) {
            return;
        }
        stack.push(at.clone());
        for next in edges.get(at).into_iter().flatten() {
            walk(next, edges, stack, done, found);
        }
        stack.pop();
        done.insert(at.clone());
    }
    let mut found = Vec::new();
    let mut done = BTreeSet::new();
    for start in edges.keys() {
        walk(start, edges, &mut Vec::new(), &mut done, &mut found);
    }
    found
}

/// Sibling files of a unit that use each other in a circle, from the
/// references of each file.
fn unit_circles(files: &[(PathBuf, Vec<String>, String)]) -> Vec<Vec<PathBuf>> {
    let modules: BTreeMap<Vec<String>, PathBuf> = files
        .iter()
        .map(|(rel, m, _)| (m.clone(), rel.clone()))
        .collect();
    let mut edges: BTreeMap<PathBuf, BTreeSet<PathBuf>> = BTreeMap::new();
    for (rel, module, text) in files {
        let Ok((refs, _)) = references(text, module) else {
            continue;
        };
        for r in refs {
            if unit_of(&r) != unit_of(module) {
                continue;
            }
            let Some(to) = file_of(&r, &modules) else {
                continue;
            };
            let to_module = module_of(to);
            // A file may use its ancestors (the unit's shared vocabulary).
            if to == rel || module.starts_with(&to_module) {
                continue;
            }
            edges.entry(rel.clone()).or_default().insert(to.clone());
        }
    }
    circles(&edges)
}

#[test]
fn every_module_uses_only_the_ones_below_it() {
    let files = sources();
    let mut bad = Vec::new();
    let mut checked = 0;
    for (rel, module, text) in &files {
        let Some(unit) = unit_of(module) else {
            // lib.rs and the layer folders' mod.rs: declarations only.
            match references(text, module) {
                Ok((_, false)) => {}
                Ok((_, true)) => bad.push(format!(
                    "{}: holds code, not only declarations",
                    rel.display()
                )),
                Err(e) => bad.push(format!("{}: {e}", rel.display())),
            }
            continue;
        };
        if layer(&unit).is_none() {
            bad.push(format!(
                "{}: unit {unit} is in no layer of the table",
                rel.display()
            ));
            continue;
        }
        match violations(text, module) {
            Ok(v) => bad.extend(
                v.into_iter()
                    .map(|(from, to)| format!("{}: {from} uses {to}", rel.display())),
            ),
            Err(e) => bad.push(format!("{}: {e}", rel.display())),
        }
        checked += 1;
    }
    for c in unit_circles(&files) {
        let names: Vec<String> = c.iter().map(|p| p.display().to_string()).collect();
        bad.push(format!("a circle: {}", names.join(" -> ")));
    }
    assert!(
        checked >= files.len() - 4,
        "only {checked} of {} files checked",
        files.len()
    );
    assert!(bad.is_empty(), "the layers are broken:\n{}", bad.join("\n"));
}

fn here(path: &str) -> Vec<String> {
    path.split("::").map(String::from).collect()
}

#[test]
fn an_upward_use_is_caught() {
    let code = "use crate::objective::Evaluator;\nuse super::Cell;\nuse crate::solver::Ranking;\n";
    assert_eq!(
        violations(code, &here("map::file")).unwrap(),
        [("map".to_string(), "objective".to_string())]
    );
    // Sideways within a layer is refused too.
    let code = "fn f() -> crate::scenario::Scenario { todo!() }\n";
    assert_eq!(
        violations(code, &here("study::drive")).unwrap(),
        [("drive".to_string(), "scenario".to_string())]
    );
}

#[test]
fn a_use_in_a_nested_group_is_caught() {
    let code = "use crate::{geometry::Point, solver::{Cost, executor::{self, Counted}}, objective::{segments::{self, Segments}}, study::report::Report};\n";
    assert_eq!(
        violations(code, &here("map::file")).unwrap(),
        [
            ("map".to_string(), "objective".to_string()),
            ("map".to_string(), "report".to_string())
        ]
    );
}

#[test]
fn paths_in_code_macros_and_through_uses_are_caught() {
    // A module brought in by `use`, then named in code.
    let code = "use crate::planning;\nfn f() { planning::plan(); }\n";
    assert_eq!(
        violations(code, &here("objective::evaluator")).unwrap(),
        [("objective".to_string(), "planning".to_string())]
    );
    // In a macro's tokens.
    let code = "fn f() { println!(\"{}\", crate::map::MAX_SIDE); }\n";
    assert_eq!(
        violations(code, &here("solver::executor")).unwrap(),
        [("solver".to_string(), "map".to_string())]
    );
    // After a test module, code is checked again.
    let code = "#[cfg(test)]\nmod tests { use crate::report::X; }\nfn late() { let _ = crate::suite::run; }\n";
    assert_eq!(
        violations(code, &here("base::geometry")).unwrap(),
        [("geometry".to_string(), "suite".to_string())]
    );
    // Test-only code may use anything.
    let code = "#[cfg(test)]\nmod tests { use crate::map::Map; }\n#[cfg(test)]\nfn helper() { crate::report::x(); }\n";
    assert!(violations(code, &here("solver::local")).unwrap().is_empty());
}

#[test]
fn a_circle_between_sibling_files_is_caught() {
    let files = vec![
        (
            PathBuf::from("solver/mod.rs"),
            here("solver"),
            "mod a;\nmod b;\n".to_string(),
        ),
        (
            PathBuf::from("solver/a.rs"),
            here("solver::a"),
            "use super::b::B;\npub struct A;\n".to_string(),
        ),
        (
            PathBuf::from("solver/b.rs"),
            here("solver::b"),
            "pub struct B(super::a::A);\nuse super::Cost;\n".to_string(),
        ),
    ];
    let found = unit_circles(&files);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].len(), 2);
    // Using the parent module is not a circle.
    let files = vec![
        (
            PathBuf::from("solver/mod.rs"),
            here("solver"),
            "mod a;\npub use a::A;\npub struct Cost;\n".to_string(),
        ),
        (
            PathBuf::from("solver/a.rs"),
            here("solver::a"),
            "use super::Cost;\npub struct A;\n".to_string(),
        ),
    ];
    assert!(unit_circles(&files).is_empty());
}

#[test]
fn the_engine_depends_on_no_terminal_or_command_line_crate() {
    let manifest =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml")).unwrap();
    let doc: toml::Table = manifest.parse().unwrap();
    let deps = doc["dependencies"].as_table().unwrap();
    assert!(deps.len() > 3, "{deps:?}");
    for banned in ["ratatui", "crossterm", "clap", "indicatif", "signal-hook"] {
        assert!(!deps.contains_key(banned), "the engine depends on {banned}");
    }
}
