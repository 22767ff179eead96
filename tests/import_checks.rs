//! `evopath import` checks a `.scen` file against its `.map`: the binary
//! refuses a problem for another map, a header it does not know and a
//! scenario line that does not parse, with exit 2 and one line on stderr.

mod common;

use common::{assert_refused, evopath, scratch, stderr, write};

use evopath_engine::map::Map;

const RANDOM: &str = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n";

/// A scenario line: bucket 0, the map field, its size, start, goal, length.
fn problem(map: &str, w: usize, h: usize, start: (usize, usize), goal: (usize, usize)) -> String {
    format!(
        "0\t{map}\t{w}\t{h}\t{}\t{}\t{}\t{}\t3.8\n",
        start.0, start.1, goal.0, goal.1
    )
}

#[test]
fn a_problem_for_another_map_is_refused() {
    let dir = scratch("other-map");
    let map = write(&dir, "random.map", RANDOM);
    let berlin = format!(
        "version 1\n{}{}{}{}",
        problem("Berlin_0_512.map", 512, 512, (10, 10), (20, 20)),
        problem("Berlin_0_512.map", 512, 512, (1, 1), (2, 2)),
        problem("Berlin_0_512.map", 512, 512, (3, 3), (4, 4)),
        problem("maps/street/Berlin_0_512.map", 512, 512, (0, 2), (3, 0)),
    );
    let scen = write(&dir, "Berlin_0_512.map.scen", &berlin);
    let out = dir.join("never.toml");
    assert_refused(
        &evopath(&["import", &map, "--scen", &scen, "--problem", "4"]),
        &format!(
            "{scen}:5: this problem is for Berlin_0_512.map (512 x 512), not random.map (4 x 3)"
        ),
    );
    assert_refused(
        &evopath(&[
            "import",
            &map,
            "--scen",
            &scen,
            "--out",
            out.to_str().unwrap(),
        ]),
        &format!("{scen}:2: this problem is for Berlin_0_512.map (512 x 512)"),
    );
    assert!(!out.exists(), "nothing is written");

    // The right name with another size.
    let sized = write(
        &dir,
        "sized.scen",
        &format!(
            "version 1\n{}",
            problem("random.map", 512, 512, (0, 2), (3, 0))
        ),
    );
    assert_refused(
        &evopath(&["import", &map, "--scen", &sized]),
        &format!("{sized}:2: this problem gives random.map as 512 x 512, but the map is 4 x 3"),
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_matching_problem_is_used_and_only_the_used_one_is_checked() {
    let dir = scratch("matching");
    let map = write(&dir, "random.map", RANDOM);
    let text = format!(
        "version 1.0\n{}{}",
        problem("maps/random/random.map", 4, 3, (0, 2), (3, 0)),
        problem("other.map", 4, 3, (0, 0), (3, 2)),
    );
    let scen = write(&dir, "random.map.scen", &text);
    for args in [
        vec!["import", map.as_str(), "--scen", scen.as_str()],
        vec![
            "import",
            map.as_str(),
            "--scen",
            scen.as_str(),
            "--problem",
            "1",
        ],
    ] {
        let o = evopath(&args);
        assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr(&o));
        let m = Map::from_toml(&String::from_utf8_lossy(&o.stdout), None).unwrap();
        // Benchmark (0, 2) is the bottom-left cell, (3, 0) the top-right.
        assert_eq!((m.number(m.start), m.number(m.target)), (1, 12));
        assert_eq!(m.obstacle_numbers(), vec![6, 7]);
    }
    assert_refused(
        &evopath(&["import", &map, "--scen", &scen, "--problem", "2"]),
        &format!("{scen}:3: this problem is for other.map (4 x 3), not random.map (4 x 3)"),
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn map_headers_it_does_not_know_are_refused() {
    let dir = scratch("headers");
    let cases = [
        (
            "type hex\nheight 3\nwidth 4\nmap\n....\n....\n....\n",
            "hex.map:1: map type \"hex\" is not supported: the first line must be `type octile`",
        ),
        (
            "type octile\nheight 3 7\nwidth 4\nmap\n....\n....\n....\n",
            "hex.map:2: `height` needs exactly one whole number, got \"3 7\"",
        ),
        (
            "type octile\nheight 3\nwidth 4x\nmap\n....\n....\n....\n",
            "hex.map:3: `width` needs exactly one whole number, got \"4x\"",
        ),
        (
            "type octile\nheight 3\nwidth\nmap\n....\n....\n....\n",
            "hex.map:3: `width` needs exactly one whole number, got \"\"",
        ),
        (
            "octile\nheight 3\nwidth 4\nmap\n....\n....\n....\n",
            "hex.map:1: not a Moving AI map: the first line must be `type octile`",
        ),
    ];
    for (text, needle) in cases {
        let map = write(&dir, "hex.map", text);
        assert_refused(&evopath(&["import", &map]), needle);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scenario_files_that_do_not_parse_are_refused() {
    let dir = scratch("scen");
    let map = write(&dir, "random.map", RANDOM);
    let good = problem("random.map", 4, 3, (0, 2), (3, 0));
    let cases = [
        (
            good.clone(),
            "s.scen:1: not a scenario file: the first line must be `version 1`",
        ),
        (
            format!("version 2\n{good}"),
            "s.scen:1: scenario version \"2\" is not supported",
        ),
        (String::new(), "s.scen: the file is empty"),
        (
            format!("version 1\n{}", good.replace("\t4\t", "\tfour\t")),
            "s.scen:2: field 3 is not a whole number: \"four\"",
        ),
        (
            format!("version 1\n{good}{}", good.replace("3.8", "long")),
            "s.scen:3: field 9 is not a non-negative number: \"long\"",
        ),
        (
            format!("version 1\n{}", good.replacen('\t', " ", 2)),
            "s.scen:2: expected 9 tab-separated fields, found 7",
        ),
        (
            format!("version 1\n{}", problem("random.map", 4, 3, (0, 9), (3, 0))),
            "s.scen:2: start (0, 9) is off the map",
        ),
    ];
    for (text, needle) in cases {
        let scen = write(&dir, "s.scen", &text);
        assert_refused(&evopath(&["import", &map, "--scen", &scen]), needle);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
