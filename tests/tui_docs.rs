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
