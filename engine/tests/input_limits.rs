//! Map files that are large or strange (issue 22): loading in time
//! proportional to the file, movers' offsets at the edge of i64, the
//! size cap, and one range for `replan`.

use std::time::Instant;

use evopath_engine::map::{MAX_MAP_FILE_BYTES, MAX_REPLAN, Map, Replan, read_map_text};

/// A 400 x 400 map with `n` single-cell movers, one on each of its first
/// obstacle cells.
fn many_movers(n: usize) -> String {
    let cells: Vec<String> = (2..n + 2).map(|c| c.to_string()).collect();
    let mut text = format!(
        "name = \"movers\"\nwidth = 400\nheight = 400\nobstacles = [{}]\nstart = 1\ntarget = 160000\n",
        cells.join(",")
    );
    for c in &cells {
        text.push_str(&format!("\n[[movers]]\ncells = [{c}]\nsteps = [[0, 1]]\n"));
    }
    text
}

#[test]
fn a_hundred_thousand_movers_load_in_under_two_seconds() {
    let text = many_movers(100_000);
    // The better of two loads, so that a busy machine does not decide; a
    // quadratic check of the movers took 25 to 37 s.
    let took = (0..2)
        .map(|_| {
            let clock = Instant::now();
            let map = Map::from_toml(&text, None).unwrap();
            assert_eq!(map.movers.len(), 100_000);
            clock.elapsed()
        })
        .min()
        .unwrap();
    // The test build is lightly optimised; a release build takes well
    // under a second (README, What evopath promises).
    assert!(took.as_secs_f64() < 2.0, "{took:?}");
}

#[test]
fn a_cell_in_two_movers_is_still_refused_with_its_position() {
    let mut text = many_movers(3);
    text.push_str("\n[[movers]]\ncells = [3]\nsteps = [[1, 0]]\n");
    let e = Map::from_toml(&text, None).unwrap_err().to_string();
    assert!(
        e.contains("cell 3 already belongs to an earlier mover"),
        "{e}"
    );
    assert!(e.starts_with("line 21, column 10: "), "{e}");
    let twice = "name = \"t\"\nwidth = 4\nheight = 4\nobstacles = [6, 7]\nstart = 1\ntarget = 16\n[[movers]]\ncells = [6, 7, 6]\nsteps = [[1, 0]]\n";
    let e = Map::from_toml(twice, None).unwrap_err().to_string();
    assert!(e.contains("cell 6 is listed twice"), "{e}");
}

#[test]
fn the_most_negative_offset_is_refused_like_any_offset_beyond_the_limit() {
    let base = "name = \"o\"\nwidth = 4\nheight = 4\nobstacles = [6]\nstart = 1\ntarget = 16\n[[movers]]\ncells = [6]\n";
    for steps in [
        "[[-9223372036854775808, 0]]",
        "[[0, -9223372036854775808]]",
        "[[9223372036854775807, 0]]",
        "[[-1025, 0]]",
    ] {
        let text = format!("{base}steps = {steps}\n");
        let e = Map::from_toml(&text, None).unwrap_err().to_string();
        assert!(
            e.contains("an offset must be at most 1024 cells each way"),
            "{steps}: {e}"
        );
    }
    let text = format!("{base}steps = [[-1024, 1024]]\n");
    let map = Map::from_toml(&text, None).unwrap();
    assert_eq!(map.movers[0].steps, vec![(-1024, 1024)]);
}

#[test]
fn map_files_over_the_cap_are_refused_before_they_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(MAX_MAP_FILE_BYTES + 1)
        .unwrap();
    let e = read_map_text(&big).unwrap_err().to_string();
    assert!(e.contains("larger than 64 MB"), "{e}");
    let e = Map::load(&big).unwrap_err().to_string();
    assert!(e.contains("cannot read: larger than 64 MB"), "{e}");
    assert_eq!(e.lines().count(), 1);
    // A device that never ends is refused before it is read.
    let e = read_map_text(std::path::Path::new("/dev/zero")).unwrap_err();
    assert!(
        e.to_string()
            .contains("a character device, not a regular file"),
        "{e}"
    );
}

#[test]
fn replan_takes_one_range_in_the_file_in_set_and_from_a_word() {
    let base = Map::builtin("patrol").unwrap();
    let top = MAX_REPLAN.to_string();
    let over = (u64::from(MAX_REPLAN) + 1).to_string();
    assert_eq!(top.parse::<Replan>(), Ok(Replan::Ticks(MAX_REPLAN)));
    assert_eq!(
        base.with_setting("replan", &top).unwrap().drive.replan,
        Replan::Ticks(MAX_REPLAN)
    );
    for bad in [over.as_str(), "0", "4294967295", "-1"] {
        let word = bad.parse::<Replan>().unwrap_err();
        let set = base.with_setting("replan", bad).unwrap_err().to_string();
        assert!(word.contains("1..=1000000"), "{word}");
        assert!(set.ends_with(&word), "{set} / {word}");
    }
}
