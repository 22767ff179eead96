//! Text that came from a user's file, made safe to print: every character
//! a terminal could act on (controls, bidi controls, line and paragraph
//! separators) written as a visible escape (`\u{1b}`), so that nothing from
//! a file reaches a terminal raw and a name cannot forge a line; numbers
//! echoed in messages shortened; long echoed values cut.

/// Whether `c` would not print as itself: a control character (newline,
/// carriage return and tab included), a bidi control (U+202A-U+202E,
/// U+2066-U+2069, U+200E, U+200F, U+061C), a line or paragraph separator
/// (U+2028, U+2029), or one of the noncharacters XML refuses (U+FFFE,
/// U+FFFF).
pub fn is_unprintable(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{202a}'..='\u{202e}'
                | '\u{2066}'..='\u{2069}'
                | '\u{200e}'
                | '\u{200f}'
                | '\u{061c}'
                | '\u{2028}'
                | '\u{2029}'
                | '\u{fffe}'
                | '\u{ffff}'
        )
}

/// `text` as it may be shown inside a line of output: a name, a
/// description, a value echoed in a message. Every character that
/// [`is_unprintable`] is escaped, newlines too, so nothing in it can start
/// a line of its own or reorder the line around it.
pub fn escape_display(text: &str) -> String {
    escape(text, |_| false)
}

/// `text` with every unprintable character except newline and tab escaped:
/// for whole multi-line outputs, whose own newlines stay.
pub fn escape_controls(text: &str) -> String {
    escape(text, |c| c == '\n' || c == '\t')
}

/// `text` as one line: [`escape_display`] of it without trailing space.
pub fn one_line(text: &str) -> String {
    escape_display(text.trim_end())
}

fn escape(text: &str, keep: impl Fn(char) -> bool) -> String {
    if !text.chars().any(|c| is_unprintable(c) && !keep(c)) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if is_unprintable(c) && !keep(c) {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    out
}

/// JSON text with every unprintable character that is still raw in it
/// (serde escapes only those below U+0020) written as a JSON escape
/// (`\u202e`): the same JSON value, safe on a terminal.
pub fn escape_json(json: &str) -> String {
    if !json.chars().any(is_unprintable) {
        return json.to_string();
    }
    let mut out = String::with_capacity(json.len() + 8);
    for c in json.chars() {
        if is_unprintable(c) {
            // Every unprintable character is in the Basic Multilingual Plane.
            out.push_str(&format!("\\u{:04x}", c as u32));
        } else {
            out.push(c);
        }
    }
    out
}

/// The most characters of a value echoed in a message: longer values are
/// cut (with an ellipsis), so that a message stays near 200 characters and
/// its explanation is never what is cut.
pub const MAX_ECHO: usize = 60;

/// `value` escaped as [`escape_display`] does and cut to [`MAX_ECHO`]
/// characters: what a message quotes of the user's input.
pub fn echo(value: &str) -> String {
    let escaped = escape_display(value);
    if escaped.chars().count() <= MAX_ECHO {
        return escaped;
    }
    let mut cut: String = escaped.chars().take(MAX_ECHO - 1).collect();
    cut.push('…');
    cut
}

/// A number as a message shows it: the shortest form that reads back as
/// the same value (`5e-324`, `1e300`, `0.1`), in exponent form when the
/// plain form would be long.
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "nan".to_string()
        } else if x > 0.0 {
            "inf".to_string()
        } else {
            "-inf".to_string()
        };
    }
    let plain = format!("{x}");
    if plain.len() <= 12 {
        return plain;
    }
    format!("{x:e}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controls_become_visible_escapes() {
        assert_eq!(escape_controls("a\u{1b}[2Jb\n\tc"), "a\\u{1b}[2Jb\n\tc");
        assert_eq!(one_line("a\nb\u{7}\n"), "a\\u{a}b\\u{7}");
        assert_eq!(one_line("plain"), "plain");
    }

    #[test]
    fn newlines_bidi_and_separators_are_escaped_for_display() {
        assert_eq!(escape_display("a\nerror: b"), "a\\u{a}error: b");
        assert_eq!(escape_display("x\ry"), "x\\u{d}y");
        for c in [
            '\u{202a}', '\u{202b}', '\u{202c}', '\u{202d}', '\u{202e}', '\u{2066}', '\u{2067}',
            '\u{2068}', '\u{2069}', '\u{2028}', '\u{2029}', '\t', '\u{85}',
        ] {
            let shown = escape_display(&format!("a{c}b"));
            assert!(!shown.chars().any(is_unprintable), "{c:?}: {shown:?}");
            assert!(shown.contains("\\u{"), "{c:?}");
        }
        assert_eq!(escape_controls("a\u{202e}b\nc"), "a\\u{202e}b\nc");
        assert_eq!(escape_display("né 東"), "né 東");
    }

    #[test]
    fn numbers_are_short_and_echoes_are_cut() {
        assert_eq!(number(5e-324), "5e-324");
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(-2.0), "-2");
        assert_eq!(number(f64::INFINITY), "inf");
        assert_eq!(number(123456.0), "123456");
        let long = "x".repeat(1000);
        assert_eq!(echo(&long).chars().count(), MAX_ECHO);
        assert_eq!(echo("short"), "short");
    }

    #[test]
    fn json_keeps_its_value() {
        assert_eq!(
            escape_json("{\"a\":\"x\u{202e}\u{85}\"}"),
            "{\"a\":\"x\\u202e\\u0085\"}"
        );
    }
}
