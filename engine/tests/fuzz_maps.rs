//! A bounded fuzz run of the map reader: arbitrary bytes and structured
//! mutations of the three built-in maps go to `Map::from_toml`. It must never
//! panic, every error is exactly one line (nothing unprintable in it, no
//! reader internals, at most 240 characters), and every map it accepts
//! writes out (`to_toml`) and reads back equal. `fuzz_drives.rs` does the
//! same for `[drive]`, `[[movers]]` and event ticks, and drives what loads.
//!
//! The case counts are fixed so the run takes a few seconds in CI; failures
//! proptest finds are kept in `tests/fuzz_maps.proptest-regressions` and
//! replayed first on the next run.

use std::path::Path;

use evopath_engine::map::Map;
use evopath_engine::text::is_unprintable;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

const MAPS: [&str; 3] = [
    include_str!("../../maps/initial.toml"),
    include_str!("../../maps/modified.toml"),
    include_str!("../../maps/ztype.toml"),
];

/// Cases per property: enough to reach every mutation kind on every map
/// many times, few enough for a few seconds in a debug build.
const CASES: u32 = 512;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: CASES,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..ProptestConfig::default()
    }
}

/// The contract on any input text, as a plain function so regression cases
/// can call it too.
fn check(text: &str) -> Result<(), String> {
    for path in [None, Some(Path::new("fuzz.toml"))] {
        match Map::from_toml(text, path) {
            Ok(map) => {
                let written = map.to_toml();
                match Map::from_toml(&written, None) {
                    Ok(back) if back == map => {}
                    Ok(back) => {
                        return Err(format!(
                            "round trip changed the map:\n{map:?}\n!=\n{back:?}\nwritten:\n{written}"
                        ));
                    }
                    Err(e) => {
                        return Err(format!(
                            "the written map does not load: {e}\nwritten:\n{written}"
                        ));
                    }
                }
            }
            Err(e) => {
                let message = e.to_string();
                if message.chars().any(is_unprintable) || message.trim().is_empty() {
                    return Err(format!(
                        "not one line free of control and bidi characters: {message:?}"
                    ));
                }
                if message.chars().count() > 240 {
                    return Err(format!("a message over 240 characters: {message:?}"));
                }
                for internal in ["untagged", "invalid type", "expected f64", "$__toml"] {
                    if message.contains(internal) {
                        return Err(format!("reader internals in {message:?}"));
                    }
                }
            }
        }
    }
    Ok(())
}

/// `s` as a TOML basic string with every character written as an escape.
fn escaped(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        out.push_str(&format!("\\U{:08X}", c as u32));
    }
    out.push('"');
    out
}

/// One structured edit of a map file.
#[derive(Clone, Debug)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    ReplaceLine(usize, String),
    /// Replace the i-th number (a run of digits, with its sign and
    /// fraction) by another token.
    ReplaceNumber(usize, String),
    /// Insert `key = value` (or a table header) before a line.
    InsertKey(usize, String),
    Truncate(usize),
    InsertControl(usize, char),
    /// Replace the i-th picture glyph (`.`, `#`, `S`, `T`) by another
    /// character.
    SwapGlyph(usize, char),
}

/// Numbers that stress the reader: huge, negative, fractional, special
/// floats, and things that are not numbers at all.
fn odd_number() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "0",
            "-0",
            "1",
            "-1",
            "2",
            "1023",
            "1024",
            "1025",
            "1048576",
            "4294967295",
            "4294967296",
            "9223372036854775807",
            "-9223372036854775808",
            "99999999999999999999999",
            "0x10",
            "0o7",
            "0b1",
            "1_000",
            "0.5",
            "1.0",
            "-2.5",
            "1e3",
            "1e308",
            "1e400",
            "-1e400",
            "1e-320",
            "nan",
            "+inf",
            "-inf",
            "\"7\"",
            "\"x\"",
            "true",
            "[]",
            "[1, 2]",
            "{}",
            "{ from = [1], to = [2] }",
            "1979-05-27T07:32:00Z",
            "",
            "=",
        ])
        .prop_map(str::to_string),
        any::<i64>().prop_map(|n| n.to_string()),
        any::<f64>().prop_map(|x| format!("{x:?}")),
    ]
}

/// Keys of the map format (top level and in tables) and some that are not.
fn some_key() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "name",
            "description",
            "width",
            "height",
            "obstacles",
            "start",
            "target",
            "grid",
            "events",
            "objective",
            "planner",
            "alpha",
            "beta",
            "gamma",
            "c",
            "k",
            "penalty",
            "smoothness",
            "waypoints",
            "mode",
            "ranking",
            "ps",
            "ga",
            "pso",
            "step",
            "move",
            "add",
            "remove",
            "from",
            "to",
            "\"name\"",
            "'width'",
            "\"\"",
            "\"a\\nb\"",
            "\"\\u001b\"",
            "objective.alpha",
            "planner.ga.population",
        ])
        .prop_map(str::to_string),
        "[a-z_]{1,10}",
    ]
}

fn some_value() -> impl Strategy<Value = String> {
    prop_oneof![
        odd_number(),
        prop::sample::select(vec![
            "\"heading\"",
            "\"turn\"",
            "\"cell\"",
            "\"continuous\"",
            "\"guided\"",
            "\"\"\"\n. .\nS T\n\"\"\"",
            "\"S T\"",
            "[62, 72]",
            "[0]",
            "[101]",
            "{}",
            // Control characters through TOML escapes and multi-line strings.
            "\"a\\nb\"",
            "\"\\r\"",
            "\"\\t\"",
            "\"\\u0000\"",
            "\"\\u001b[31m\"",
            "\"\\u2028\"",
            "\"\\U0010FFFF\"",
            "'''x\ny'''",
            "\"\"\"a\nb\"\"\"",
        ])
        .prop_map(str::to_string),
        "\"[ -~]{0,12}\"",
    ]
}

fn insertion() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (some_key(), some_value()).prop_map(|(k, v)| format!("{k} = {v}")),
        1 => prop::sample::select(vec![
            "[objective]",
            "[planner]",
            "[planner.ps]",
            "[planner.ga]",
            "[planner.pso]",
            "[[events]]",
            "[events]",
            "[name]",
            "[[objective]]",
        ])
        .prop_map(str::to_string),
    ]
}

fn control_char() -> impl Strategy<Value = char> {
    prop::sample::select(vec![
        '\0', '\x01', '\x07', '\x08', '\t', '\n', '\x0b', '\x0c', '\r', '\x1b', '\x7f', '\u{85}',
        '\u{a0}', '\u{2028}', '\u{2029}', '\u{202e}', '\u{feff}', '\u{fffd}',
    ])
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        2 => any::<usize>().prop_map(Mutation::DeleteLine),
        2 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (any::<usize>(), "[ -~]{0,40}").prop_map(|(i, s)| Mutation::ReplaceLine(i, s)),
        4 => (any::<usize>(), odd_number()).prop_map(|(i, s)| Mutation::ReplaceNumber(i, s)),
        3 => (any::<usize>(), insertion()).prop_map(|(i, s)| Mutation::InsertKey(i, s)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        1 => (any::<usize>(), control_char()).prop_map(|(i, c)| Mutation::InsertControl(i, c)),
        3 => (any::<usize>(), prop::sample::select(vec!['.', '#', 'S', 'T', 'x', ' ', '\n']))
            .prop_map(|(i, c)| Mutation::SwapGlyph(i, c)),
    ]
}

/// The byte ranges of the numbers in `text`: digit runs with a leading
/// `-`/`+` and a fraction or exponent.
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let mut start = i;
            if start > 0 && matches!(b[start - 1], b'-' | b'+') {
                start -= 1;
            }
            while i < b.len() && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'_')) {
                i += 1;
            }
            out.push(start..i);
        } else {
            i += 1;
        }
    }
    out
}

/// The byte offsets of the glyphs of the `grid` picture, if there is one.
fn glyphs(text: &str) -> Vec<usize> {
    let Some(start) = text.find("grid = \"\"\"") else {
        return Vec::new();
    };
    let body = start + "grid = \"\"\"".len();
    let end = text[body..].find("\"\"\"").map_or(text.len(), |e| body + e);
    text[body..end]
        .char_indices()
        .filter(|(_, c)| matches!(c, '.' | '#' | 'S' | 'T'))
        .map(|(i, _)| body + i)
        .collect()
}

fn floor_boundary(text: &str, mut at: usize) -> usize {
    at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn mutate(base: &str, edits: &[Mutation]) -> String {
    let mut text = base.to_string();
    for edit in edits {
        let mut lines: Vec<String> = text.split('\n').map(str::to_string).collect();
        let n = lines.len();
        match edit {
            Mutation::DeleteLine(i) => {
                lines.remove(i % n);
            }
            Mutation::DuplicateLine(i) => {
                let k = i % n;
                lines.insert(k, lines[k].clone());
            }
            Mutation::ReplaceLine(i, s) => lines[i % n] = s.clone(),
            Mutation::InsertKey(i, s) => lines.insert(i % (n + 1), s.clone()),
            Mutation::ReplaceNumber(i, s) => {
                let found = numbers(&text);
                if !found.is_empty() {
                    let r = found[i % found.len()].clone();
                    text.replace_range(r, s);
                }
                continue;
            }
            Mutation::Truncate(i) => {
                let at = floor_boundary(&text, i % (text.len() + 1));
                text.truncate(at);
                continue;
            }
            Mutation::SwapGlyph(i, c) => {
                let glyphs = glyphs(&text);
                if !glyphs.is_empty() {
                    let at = glyphs[i % glyphs.len()];
                    text.replace_range(at..at + 1, c.encode_utf8(&mut [0; 4]));
                }
                continue;
            }
            Mutation::InsertControl(i, c) => {
                let at = floor_boundary(&text, i % (text.len() + 1));
                text.insert(at, *c);
                continue;
            }
        }
        text = lines.join("\n");
    }
    text
}

/// Bytes: anything, or mostly the characters TOML is made of.
fn some_bytes() -> impl Strategy<Value = Vec<u8>> {
    let toml_ish =
        prop::sample::select(b"[]{}=\"'#.,-+_ \n\tSTabcdefghijklmnopqrstuvwxyz0123456789".to_vec());
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..600),
        prop::collection::vec(toml_ish, 0..600),
    ]
}

proptest! {
    #![proptest_config(config())]

    /// (a) Arbitrary bytes, read as lossy UTF-8.
    #[test]
    fn arbitrary_bytes(bytes in some_bytes()) {
        let text = String::from_utf8_lossy(&bytes);
        check(&text).map_err(TestCaseError::fail)?;
    }

    /// (a') A built-in map's first bytes followed by arbitrary ones.
    #[test]
    fn builtin_prefix_then_bytes(which in 0..MAPS.len(), cut in any::<usize>(), bytes in some_bytes()) {
        let base = MAPS[which];
        let at = floor_boundary(base, cut % (base.len() + 1));
        let text = format!("{}{}", &base[..at], String::from_utf8_lossy(&bytes));
        check(&text).map_err(TestCaseError::fail)?;
    }

    /// (b) Structured mutations of the built-in maps.
    #[test]
    fn mutated_builtin_maps(
        which in 0..MAPS.len(),
        edits in prop::collection::vec(mutation(), 1..5),
    ) {
        let text = mutate(MAPS[which], &edits);
        check(&text).map_err(TestCaseError::fail)?;
    }

    /// (c) Any name and description, written with TOML escapes: the map
    /// loads, keeps them exactly, and round-trips.
    #[test]
    fn any_name_and_description(which in 0..MAPS.len(), name in any::<String>(), description in any::<String>()) {
        let mut lines: Vec<String> = MAPS[which].lines().map(str::to_string).collect();
        lines.retain(|l| !l.starts_with("name =") && !l.starts_with("description ="));
        lines.insert(0, format!("name = {}", escaped(&name)));
        lines.insert(1, format!("description = {}", escaped(&description)));
        let text = lines.join("\n");
        let map = Map::from_toml(&text, None).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(&map.name, &name);
        prop_assert_eq!(&map.description, &description);
        check(&text).map_err(TestCaseError::fail)?;
    }
}

#[test]
fn the_builtin_maps_themselves_pass() {
    for text in MAPS {
        assert!(Map::from_toml(text, None).is_ok());
        check(text).unwrap();
    }
}

#[test]
fn every_mutation_kind_changes_the_text() {
    let base = MAPS[0];
    let cases = [
        Mutation::DeleteLine(0),
        Mutation::DuplicateLine(3),
        Mutation::ReplaceLine(1, "x = 1".into()),
        Mutation::ReplaceNumber(0, "-1".into()),
        Mutation::InsertKey(2, "width = 5".into()),
        Mutation::Truncate(10),
        Mutation::InsertControl(5, '\0'),
        Mutation::SwapGlyph(7, '#'),
    ];
    for m in cases {
        let text = mutate(base, std::slice::from_ref(&m));
        assert_ne!(text, base, "{m:?}");
        check(&text).unwrap();
    }
}

/// Regression cases found by fuzzing: a name quoted from the file in a
/// serde message had its control characters raw, so the error was not one
/// line (and could carry terminal escapes).
#[test]
fn regression_error_names_with_control_characters_are_one_line() {
    let cases = [
        "\n[objective]\nsmoothness = \"a\\nb\"\n",
        "\n[planner]\nmode = \"a\\nb\"\n",
        "\n[planner]\nranking = \"a\\rb\"\n",
        "\n[planner.ga]\nencoding = \"a\\nb\"\n",
        "\n[objective]\n\"x\\ny\" = 1\n",
        "\n[planner.pso]\n\"\\u001b[31m\" = 1\n",
        "\n\"a\\nb\" = 1\n",
    ];
    for extra in cases {
        let text = format!("{}{extra}", MAPS[0]);
        let message = Map::from_toml(&text, None).unwrap_err().to_string();
        assert!(
            !message.chars().any(char::is_control),
            "{extra:?} gives {message:?}"
        );
    }
}
