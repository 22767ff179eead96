//! Text that came from a user's file, made safe to print: control
//! characters written as visible escapes (`\u{1b}`), so that nothing from a
//! file reaches a terminal raw.

/// `text` with every control character except newline and tab escaped.
pub fn escape_controls(text: &str) -> String {
    escape(text, |c| c == '\n' || c == '\t')
}

/// `text` as one line: every control character escaped, newlines too.
pub fn one_line(text: &str) -> String {
    escape(text.trim_end(), |_| false)
}

fn escape(text: &str, keep: impl Fn(char) -> bool) -> String {
    if !text.chars().any(|c| c.is_control() && !keep(c)) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if c.is_control() && !keep(c) {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    out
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
}
