//! One setting of a map by its map-file key (`--set`, the TUI's
//! parameters panel): read and changed through the map's own file format,
//! so that it is checked exactly as a map file is.

use super::MapErrorKind;
use super::read::parse;
use super::solvers::OLD_KEYS;
use super::write::write;
use crate::map::Map;

/// Where a setting lives in a map file: `alpha` (an `[objective]` key),
/// `waypoints` (a `[planner]` key), `ps.restarts` / `ga.population` /
/// `pso.swarm` (a solver's table), or a full path such as
/// `objective.gamma` or `planner.ga.bits`. The keys are looked up in `doc`,
/// the map written out with every setting, so they are the serde types' own;
/// an unknown last name is left for the map reader to refuse by name.
fn setting_path<'k>(
    doc: &toml_edit::DocumentMut,
    key: &'k str,
) -> Result<Vec<&'k str>, MapErrorKind> {
    use toml_edit::Item;
    let unknown = || MapErrorKind::UnknownSetting(crate::text::echo(key));
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(unknown());
    }
    let table = |path: &[&str]| {
        path.iter()
            .try_fold(doc.as_item(), |item, name| item.get(name))
            .is_some_and(Item::is_table_like)
    };
    let value_in = |t: &str, name: &str| {
        doc.get(t)
            .and_then(|t| t.get(name))
            .is_some_and(Item::is_value)
    };
    let path: Vec<&str> = match parts.as_slice() {
        [name] if value_in("objective", name) => vec!["objective", name],
        [name] if value_in("planner", name) => vec!["planner", name],
        [name] if value_in("drive", name) => vec!["drive", name],
        ["objective" | "planner" | "drive", _, ..] => parts,
        [first, _, ..] if table(&["planner", first]) => {
            std::iter::once("planner").chain(parts).collect()
        }
        _ => return Err(unknown()),
    };
    if !table(&path[..path.len() - 1]) {
        return Err(unknown());
    }
    Ok(path)
}

/// `map` with one setting changed, read and checked exactly as a map file's
/// (the same types, ranges and messages). `value` is a TOML value (`20`,
/// `0.5`, `true`, `"gray"`); a bare word is taken as a string.
pub(in crate::map) fn with_setting(map: &Map, key: &str, value: &str) -> Result<Map, MapErrorKind> {
    let value: toml_edit::Value = value
        .trim()
        .parse()
        .unwrap_or_else(|_| toml_edit::Value::from(value.trim()));
    let mut doc: toml_edit::DocumentMut = write(map)
        .parse()
        .map_err(|e: toml_edit::TomlError| MapErrorKind::Syntax(e.message().to_string()))?;
    let path = setting_path(&doc, key)?;
    let (last, tables) = path
        .split_last()
        .ok_or(MapErrorKind::UnknownSetting(crate::text::echo(key)))?;
    let table = tables
        .iter()
        .try_fold(doc.as_item_mut(), |item, name| item.get_mut(name))
        .and_then(toml_edit::Item::as_table_like_mut)
        .ok_or(MapErrorKind::UnknownSetting(crate::text::echo(key)))?;
    // An old key stands for today's keys: they go, so that it decides.
    if let [_, solver, _] = path.as_slice()
        && let Some((_, _, today)) = OLD_KEYS.iter().find(|(s, k, _)| s == solver && k == last)
    {
        for k in *today {
            table.remove(k);
        }
    }
    table.insert(last, toml_edit::Item::Value(value));
    parse(&doc.to_string()).map_err(|(kind, _)| kind)
}

/// The value of a setting as the map file writes it (None for a key that
/// names no setting).
pub(in crate::map) fn setting(map: &Map, key: &str) -> Option<String> {
    let doc: toml_edit::DocumentMut = write(map).parse().ok()?;
    let path = setting_path(&doc, key).ok()?;
    let item = path
        .iter()
        .try_fold(doc.as_item(), |item, name| item.get(name))?;
    Some(item.as_value()?.to_string().trim().to_string())
}
