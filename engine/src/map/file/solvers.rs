//! A solver's table of a map file (`[planner.ps]`, `[planner.ga]`,
//! `[planner.pso]`): read over the solver's own defaults, so that a table
//! names only what it changes, with the position and a plain message for
//! every error; keys that older files used read as today's.

use std::collections::BTreeMap;
use std::ops::Range;

use serde::Serialize;
use serde::de::DeserializeOwned;
use toml::Spanned;

use super::{BadValue, MapErrorKind, Refusal, UnknownKey};
use crate::number::SettingError;

/// A solver's table as the file has it: every key and value with its place.
pub(super) type Table = BTreeMap<Spanned<String>, Spanned<toml::Value>>;

/// Keys of older map files and what they read as: (solver, old key, today's
/// keys). `ps.perturb = N` is `restart_perturb = N`; `ps.polish_radius = N`
/// is `polish = false` for 0, else `polish = true` and `local_radius = N`.
pub const OLD_KEYS: &[(&str, &str, &[&str])] = &[
    ("ps", "perturb", &["restart_perturb"]),
    ("ps", "polish_radius", &["polish", "local_radius"]),
];

/// One key of the file's table, as today's key.
struct Entry {
    key: String,
    key_span: Range<usize>,
    value: toml::Value,
    value_span: Range<usize>,
}

/// The settings of `solver` read from its table over `defaults`, then
/// checked by `validate`.
pub(super) fn read<T: Serialize + DeserializeOwned>(
    solver: &'static str,
    table: &Spanned<Table>,
    defaults: &T,
    validate: fn(&T) -> Result<(), SettingError>,
) -> Result<T, Refusal> {
    let entries = today(solver, table.get_ref());
    // Serializing plain settings structs into a table cannot fail.
    let base = toml::Table::try_from(defaults).unwrap_or_default();
    for e in &entries {
        if !base.contains_key(&e.key) {
            return Err((
                MapErrorKind::UnknownKey(Box::new(UnknownKey {
                    table: format!("planner.{solver}"),
                    key: crate::text::one_line(&e.key),
                    hint: nearest(&e.key, base.keys().map(String::as_str)),
                })),
                Some(e.key_span.clone()),
            ));
        }
    }
    let settings: T = match over(&base, &entries) {
        Ok(s) => s,
        Err(message) => {
            return Err(culprit::<T>(
                solver,
                &base,
                &entries,
                &message,
                table.span(),
            ));
        }
    };
    validate(&settings).map_err(|error| {
        // The position of the key the error names, where the table has it.
        let span = entries
            .iter()
            .find(|e| e.key == setting_named(&error))
            .map(|e| e.value_span.clone())
            .unwrap_or(table.span());
        (MapErrorKind::Setting { solver, error }, Some(span))
    })?;
    Ok(settings)
}

/// `base` with `entries` written over it, as settings.
fn over<T: DeserializeOwned>(base: &toml::Table, entries: &[Entry]) -> Result<T, String> {
    let mut merged = base.clone();
    for e in entries {
        merged.insert(e.key.clone(), e.value.clone());
    }
    toml::Value::Table(merged)
        .try_into()
        .map_err(|e: toml::de::Error| e.message().to_string())
}

/// The error of the first entry that does not read on its own, at its
/// value, in plain words: a value of another kind than the setting's (a
/// number for a switch), or one that the setting does not take (an unknown
/// name, a negative count).
fn culprit<T: DeserializeOwned>(
    solver: &'static str,
    base: &toml::Table,
    entries: &[Entry],
    message: &str,
    table: Range<usize>,
) -> Refusal {
    for e in entries {
        let Some(default) = base.get(&e.key) else {
            continue;
        };
        let alone = over::<T>(base, std::slice::from_ref(e));
        if same_kind(default, &e.value) && alone.is_ok() {
            continue;
        }
        let named = alone.err().as_deref().and_then(expected_from);
        return (
            MapErrorKind::Value(Box::new(BadValue {
                key: format!("{solver}.{}", e.key),
                expected: named.unwrap_or_else(|| expected_of(default).to_string()),
                got: shown(&e.value),
            })),
            Some(e.value_span.clone()),
        );
    }
    (
        MapErrorKind::Syntax(crate::text::one_line(message)),
        Some(table),
    )
}

/// Whether `value` is of the kind of `default` (an integer where a number
/// is asked is a number).
fn same_kind(default: &toml::Value, value: &toml::Value) -> bool {
    matches!(
        (default, value),
        (toml::Value::Boolean(_), toml::Value::Boolean(_))
            | (toml::Value::Integer(_), toml::Value::Integer(_))
            | (
                toml::Value::Float(_),
                toml::Value::Float(_) | toml::Value::Integer(_)
            )
            | (toml::Value::String(_), toml::Value::String(_))
    )
}

/// What a value of the kind of `default` is, in words.
fn expected_of(default: &toml::Value) -> &'static str {
    match default {
        toml::Value::Boolean(_) => "true or false",
        toml::Value::Integer(_) => "a whole number, 0 or more",
        toml::Value::Float(_) => "a number",
        toml::Value::String(_) => "one of its names",
        _ => "a value",
    }
}

/// The names a reader's message lists ("expected one of `a`, `b`"), in
/// words.
fn expected_from(message: &str) -> Option<String> {
    let (_, list) = message.split_once("expected one of ")?;
    let names: Vec<&str> = list
        .split(", ")
        .map(|n| n.trim().trim_matches('`'))
        .collect();
    Some(format!("one of {}", names.join(", ")))
}

/// A value as the user wrote it, short: a long number in exponent form, a
/// long text cut.
pub(crate) fn shown(value: &toml::Value) -> String {
    let text = match value {
        toml::Value::Float(f) => short_number(*f),
        toml::Value::Table(_) => "a table".into(),
        toml::Value::Array(_) => "a list".into(),
        toml::Value::Datetime(_) => "a date-time".into(),
        other => other.to_string(),
    };
    let text = crate::text::one_line(&text);
    if text.chars().count() > 40 {
        format!("{}…", text.chars().take(40).collect::<String>())
    } else {
        text
    }
}

/// A number in at most a dozen characters or so ([`crate::text::number`]).
pub(crate) fn short_number(f: f64) -> String {
    crate::text::number(f)
}

/// The key a setting error names.
fn setting_named(error: &SettingError) -> &'static str {
    match error {
        SettingError::Range { name, .. }
        | SettingError::Count { name, .. }
        | SettingError::Within { name, .. }
        | SettingError::AtMost { name, .. } => name,
    }
}

/// The file's entries under today's keys.
fn today(solver: &str, table: &Table) -> Vec<Entry> {
    let mut out = Vec::with_capacity(table.len());
    for (k, v) in table {
        let (key, key_span) = (k.get_ref().as_str(), k.span());
        let (value, value_span) = (v.get_ref().clone(), v.span());
        let entry = |key: &str, value: toml::Value| Entry {
            key: key.to_string(),
            key_span: key_span.clone(),
            value,
            value_span: value_span.clone(),
        };
        match (solver, key, &value) {
            ("ps", "perturb", _) => out.push(entry("restart_perturb", value)),
            ("ps", "polish_radius", toml::Value::Integer(n)) => {
                out.push(entry("polish", toml::Value::Boolean(*n > 0)));
                if *n > 0 {
                    out.push(entry("local_radius", value.clone()));
                }
            }
            // A polish radius that is not a count is refused as one.
            ("ps", "polish_radius", _) => out.push(entry("local_radius", value)),
            _ => out.push(entry(key, value)),
        }
    }
    out
}

/// The known key nearest to `key` (at most two edits away), as a hint.
fn nearest<'a>(key: &str, known: impl Iterator<Item = &'a str>) -> Option<String> {
    known
        .map(|k| (edits(key, k), k))
        .filter(|(d, _)| *d <= 2)
        .min()
        .map(|(_, k)| k.to_string())
}

/// The edit distance between two short words.
fn edits(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut prev = row[0];
        row[0] = i;
        for j in 1..=b.len() {
            let next = (prev + usize::from(a[i - 1] != b[j - 1]))
                .min(row[j] + 1)
                .min(row[j - 1] + 1);
            prev = row[j];
            row[j] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_keys_are_a_few_edits_away() {
        let known = ["polish", "window", "local_radius"];
        assert_eq!(nearest("polsh", known.into_iter()), Some("polish".into()));
        assert_eq!(nearest("windw", known.into_iter()), Some("window".into()));
        assert_eq!(nearest("elsewhere", known.into_iter()), None);
    }

    #[test]
    fn numbers_are_shown_short() {
        assert_eq!(short_number(5e-324), "5e-324");
        assert_eq!(short_number(0.5), "0.5");
        assert_eq!(short_number(1e300), "1e300");
    }
}
