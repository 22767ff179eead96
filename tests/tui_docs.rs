//! The README's key and mouse map is generated from the key table:
//! `assets/tui-keys.md` must match it (regenerate with
//! `UPDATE_DOCS=1 cargo test --test tui_docs`), and so must the README
//! section between `<!-- tui-keys -->` and `<!-- /tui-keys -->`.

use evopath::tui::keys;

#[test]
fn the_key_map_in_the_docs_matches_the_key_table() {
    let want = keys::markdown();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/tui-keys.md");
    let have = std::fs::read_to_string(path).unwrap_or_default();
    if have != want && std::env::var_os("UPDATE_DOCS").is_some() {
        if let Err(e) = std::fs::write(path, &want) {
            panic!("cannot write {path}: {e}");
        }
        return;
    }
    assert_eq!(have, want, "run UPDATE_DOCS=1 cargo test --test tui_docs");
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .unwrap_or_default();
    let (Some(a), Some(b)) = (
        readme.find("<!-- tui-keys -->"),
        readme.find("<!-- /tui-keys -->"),
    ) else {
        panic!("README.md lacks the <!-- tui-keys --> ... <!-- /tui-keys --> section");
    };
    let section = readme[a + "<!-- tui-keys -->".len()..b].trim();
    assert_eq!(
        section,
        want.trim(),
        "README key map differs from the key table"
    );
}

/// The README's first frame: the text block after "`cargo run --release`
/// opens the TUI below".
fn readme_frame(readme: &str) -> Vec<String> {
    let at = readme
        .find("opens the TUI below")
        .expect("the README introduces its first frame");
    let rest = &readme[at..];
    let open = rest.find("```text\n").expect("a text block") + "```text\n".len();
    let close = rest[open..].find("```").expect("the block ends") + open;
    rest[open..close].lines().map(str::to_string).collect()
}

/// `rows` with the time column of the results table masked (the times are
/// measured, the rest is determined by the seed).
fn without_times(rows: &[String]) -> Vec<String> {
    let mut rows: Vec<Vec<char>> = rows.iter().map(|r| r.chars().collect()).collect();
    let header = rows
        .iter()
        .position(|r| r.iter().collect::<String>().contains("time ms"));
    if let Some(h) = header {
        let text: String = rows[h].iter().collect();
        let col = text[..text.find("time ms").unwrap_or(0)].chars().count();
        for row in rows.iter_mut().skip(h + 1).take(3) {
            for c in row.iter_mut().skip(col).take(9) {
                *c = '#';
            }
        }
    }
    rows.into_iter().map(|r| r.into_iter().collect()).collect()
}

#[test]
fn the_readme_frame_is_todays() {
    use evopath::tui::Options;
    use evopath::tui::clock::Clock;
    use evopath::tui::worker::Threading;
    use evopath_engine::map::{Map, Source};
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;

    // `cargo run --release` as it starts: the initial map, seed 1, the
    // solvers' own budgets, colours on (obstacles are coloured blanks).
    let options = Options {
        threading: Threading::Sync,
        offer_recovery: false,
        clock: Clock::Ticks,
        ..Options::default()
    };
    let (mut app, mut script) =
        evopath::tui::scripted(Map::initial(), Source::Builtin("initial".into()), options);
    let mut terminal = match Terminal::new(TestBackend::new(120, 40)) {
        Ok(t) => t,
        Err(e) => match e {},
    };
    if let Err(e) = evopath::tui::run_loop(&mut terminal, &mut app, &mut script) {
        match e {}
    }
    let buf = terminal.backend().buffer();
    let drawn: Vec<String> = (0..40)
        .map(|y| {
            let row: String = (0..120).map(|x| buf[(x, y)].symbol().to_string()).collect();
            row.trim_end().to_string()
        })
        .collect();
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .unwrap_or_default();
    let shown: Vec<String> = readme_frame(&readme)
        .iter()
        .map(|l| l.trim_end().to_string())
        .collect();
    assert_eq!(
        without_times(&shown),
        without_times(&drawn),
        "the README's first frame is not today's: capture it again (README, Two commands)"
    );
}
