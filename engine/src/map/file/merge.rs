//! Writing a map over the text of the file it came from: what the map
//! changes is written into that text with toml_edit, and its comments,
//! order and layout stay where nothing changed.

use super::read::parse;
use super::write::write;
use crate::map::Map;

/// The map as TOML written over `original`, the text of a map file: every
/// setting that `map` changes is written into it, and its comments, order
/// and layout stay where nothing changed. None when `original` does not
/// parse as a map or the merge would not read back as `map` (the caller
/// then writes the file anew).
pub(in crate::map) fn update(original: &str, map: &Map) -> Option<String> {
    let base = parse(original).ok()?;
    let mut doc: toml_edit::DocumentMut = original.parse().ok()?;
    let old: toml_edit::DocumentMut = write(&base).parse().ok()?;
    let new: toml_edit::DocumentMut = write(map).parse().ok()?;
    let list_form = doc.contains_key("obstacles");
    let moved =
        base.obstacles != map.obstacles || base.start != map.start || base.target != map.target;
    if list_form && moved {
        {
            let numbers: toml_edit::Array = map.obstacles().map(|c| map.number(c) as i64).collect();
            set_value(doc.as_table_mut(), "obstacles", numbers.into());
            set_value(
                doc.as_table_mut(),
                "start",
                (map.number(map.start) as i64).into(),
            );
            set_value(
                doc.as_table_mut(),
                "target",
                (map.number(map.target) as i64).into(),
            );
        }
    }
    merge(
        doc.as_table_mut(),
        old.as_table(),
        new.as_table(),
        list_form,
    );
    let text = doc.to_string();
    (parse(&text).ok()? == *map).then_some(text)
}

/// Write into `doc` each value of `new` that differs from `old`, and remove
/// what `old` has and `new` has not. Tables recurse; arrays of tables (the
/// events) are replaced whole when they differ.
fn merge(
    doc: &mut dyn toml_edit::TableLike,
    old: &dyn toml_edit::TableLike,
    new: &dyn toml_edit::TableLike,
    skip_grid: bool,
) {
    use toml_edit::Item;
    let same = |a: Option<&Item>, b: &Item| {
        a.is_some_and(|a| a.to_string().trim() == b.to_string().trim())
    };
    for (key, item) in new.iter() {
        if skip_grid && key == "grid" {
            continue;
        }
        match item {
            Item::Table(t) => {
                let empty = toml_edit::Table::new();
                let old_t = old.get(key).and_then(Item::as_table_like).unwrap_or(&empty);
                if doc.get(key).and_then(Item::as_table_like).is_none() {
                    let mut fresh = toml_edit::Table::new();
                    fresh.set_implicit(true);
                    doc.insert(key, Item::Table(fresh));
                }
                if let Some(d) = doc.get_mut(key).and_then(Item::as_table_like_mut) {
                    merge(d, old_t, t, false);
                }
            }
            Item::Value(v) => {
                if !same(old.get(key), item) {
                    set_value(doc, key, v.clone());
                }
            }
            Item::ArrayOfTables(_) => {
                if !same(old.get(key), item) {
                    match doc.get_mut(key) {
                        Some(d) => *d = item.clone(),
                        None => {
                            doc.insert(key, item.clone());
                        }
                    }
                }
            }
            Item::None => {}
        }
    }
    let gone: Vec<String> = old
        .iter()
        .filter(|(k, _)| new.get(k).is_none() && !(skip_grid && *k == "grid"))
        .map(|(k, _)| k.to_string())
        .collect();
    for k in gone {
        doc.remove(&k);
    }
}

/// Set `key` to `value`, keeping the comment and spacing around the value
/// that the file had there.
fn set_value(doc: &mut dyn toml_edit::TableLike, key: &str, mut value: toml_edit::Value) {
    let decor = doc
        .get(key)
        .and_then(toml_edit::Item::as_value)
        .map(|v| v.decor().clone());
    match decor {
        Some(d) => *value.decor_mut() = d,
        None => value.decor_mut().clear(),
    }
    // Replacing the item in place keeps the key, and with it the comments
    // and blank lines above it.
    match doc.get_mut(key) {
        Some(item) => *item = toml_edit::Item::Value(value),
        None => {
            doc.insert(key, toml_edit::Item::Value(value));
        }
    }
}
