//! Import of the Moving AI Lab grid benchmark (Sturtevant, "Benchmarks for
//! Grid-Based Pathfinding", 2012): `.map` files and `.scen` problems.
//!
//! `.` and `G` are free; `@`, `O`, `T` are obstacles. Swamp `S` and water `W`
//! are terrain that benchmark tools weigh differently; evopath has no terrain
//! costs, so the importer treats them as free (passable), as the benchmark's
//! own octile distances do.

use super::{Cell, LARGE_MAP_CELLS, MAX_SIDE, MAX_WAYPOINTS, MIN_SIDE, Map, Planner};

/// One line of a `.scen` file: the map it is for (as the file names it,
/// possibly with folders), that map's width and height, a start and a goal
/// in benchmark coordinates (x from the left, y from the top) and the
/// optimal 8-connected length.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchmarkProblem {
    /// The line (1-based) of the `.scen` file.
    pub line: usize,
    pub bucket: usize,
    /// The map-file field, e.g. `maps/dao/arena.map`.
    pub map_file: String,
    pub width: usize,
    pub height: usize,
    pub start: (usize, usize),
    pub goal: (usize, usize),
    pub optimal_length: f64,
}

/// A failed import: what and on which line (1-based) of the file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{message}", line.map_or(String::new(), |l| format!("line {l}: ")))]
pub struct ImportError {
    pub line: Option<usize>,
    pub message: String,
}

fn fail(line: Option<usize>, message: impl Into<String>) -> ImportError {
    ImportError {
        line,
        message: message.into(),
    }
}

/// Parse a `.map` file. Start and target are the first free cell from the
/// bottom-left and the last one from the top-right; the penalty is set above
/// any feasible path's cost (docs/model.md, rankings).
pub fn parse_map(text: &str, name: &str) -> Result<Map, ImportError> {
    let mut lines = text.lines().enumerate();
    let (width, height) = read_header(&mut lines)?;
    let mut map = Map::new(width, height).map_err(|e| fail(Some(2), e.to_string()))?;
    read_rows(lines, &mut map)?;
    let free: Vec<usize> = (0..map.cells()).filter(|&i| !map.obstacles[i]).collect();
    let (Some(&first), Some(&last)) = (free.first(), free.last()) else {
        return Err(fail(None, "the map has no free cell"));
    };
    if first == last {
        return Err(fail(None, "the map has only one free cell"));
    }
    map.start = map.cell_at(first);
    map.target = map.cell_at(last);
    map.name = name.to_string();
    map.description = format!("Imported from the Moving AI benchmark map {name}.");
    // m from the any-angle path on every benchmark map (three waypoints
    // rarely reach through a maze or a room's doors), and the settings of
    // large maps where the exact search cannot run.
    if map.cells() > LARGE_MAP_CELLS {
        map.planner = Planner::for_large_maps();
    }
    map.planner.waypoints_auto = true;
    map.objective.penalty = large_map_penalty(&map);
    Ok(map)
}

/// The header of a `.map` file: `type octile`, `height N`, `width N`,
/// `map`, in that order; the width and height.
fn read_header<'t>(
    lines: &mut impl Iterator<Item = (usize, &'t str)>,
) -> Result<(usize, usize), ImportError> {
    let mut header = |key: &str| -> Result<(usize, Vec<&'t str>), ImportError> {
        let Some((i, line)) = lines.next() else {
            return Err(fail(None, format!("missing header line `{key}`")));
        };
        let mut parts = line.split_whitespace();
        if parts.next() != Some(key) {
            return Err(fail(
                Some(i + 1),
                format!("expected `{key}`, found {line:?}"),
            ));
        }
        Ok((i + 1, parts.collect()))
    };
    let not_movingai = || {
        fail(
            Some(1),
            "not a Moving AI map: the first line must be `type octile`",
        )
    };
    let (line, kind) = header("type").map_err(|_| not_movingai())?;
    if kind != ["octile"] {
        return Err(match kind.as_slice() {
            [] => not_movingai(),
            _ => fail(
                Some(line),
                format!(
                    "map type {:?} is not supported: the first line must be `type octile`",
                    kind.join(" ")
                ),
            ),
        });
    }
    let mut side = |key: &str| -> Result<usize, ImportError> {
        let (line, values) = header(key)?;
        match values.as_slice() {
            [v] => v.parse().ok(),
            _ => None,
        }
        .ok_or_else(|| {
            fail(
                Some(line),
                format!(
                    "`{key}` needs exactly one whole number, got {:?}",
                    values.join(" ")
                ),
            )
        })
    };
    let height = side("height")?;
    let width = side("width")?;
    let (line, rest) = header("map")?;
    if !rest.is_empty() {
        return Err(fail(
            Some(line),
            format!("expected `map` alone, found {:?}", rest.join(" ")),
        ));
    }
    if !(MIN_SIDE..=MAX_SIDE).contains(&width) || !(MIN_SIDE..=MAX_SIDE).contains(&height) {
        return Err(fail(
            Some(2),
            format!("width and height must be {MIN_SIDE}..={MAX_SIDE}, got {width} x {height}"),
        ));
    }
    Ok((width, height))
}

/// The rows of a `.map` file, top row first, into `map`'s obstacles.
fn read_rows<'t>(
    lines: impl Iterator<Item = (usize, &'t str)>,
    map: &mut Map,
) -> Result<(), ImportError> {
    let (width, height) = (map.width(), map.height());
    let mut rows = 0;
    for (i, line) in lines {
        let line = line.trim_end_matches('\r');
        if line.is_empty() && rows == height {
            continue;
        }
        if rows == height {
            return Err(fail(Some(i + 1), format!("more than {height} rows")));
        }
        let chars: Vec<char> = line.chars().collect();
        if chars.len() != width {
            return Err(fail(
                Some(i + 1),
                format!("row has {} cells, expected width {width}", chars.len()),
            ));
        }
        let row = height - 1 - rows;
        for (col, ch) in chars.into_iter().enumerate() {
            match ch {
                '.' | 'G' | 'S' | 'W' => {}
                '@' | 'O' | 'T' => map.obstacles[row * width + col] = true,
                other => {
                    return Err(fail(
                        Some(i + 1),
                        format!("unknown terrain {other:?} at column {}", col + 1),
                    ));
                }
            }
        }
        rows += 1;
    }
    if rows != height {
        return Err(fail(
            None,
            format!("found {rows} rows, expected height {height}"),
        ));
    }
    Ok(())
}

/// A penalty above the cost of any feasible path on a large map:
/// 10 x (width + height) x (m + 1) (docs/model.md, rankings), with the
/// largest m for `waypoints = "auto"`, never below the paper's 1000.
pub fn large_map_penalty(map: &Map) -> f64 {
    let m = if map.planner.waypoints_auto {
        MAX_WAYPOINTS
    } else {
        map.planner.waypoints
    };
    let p = 10.0 * (map.width() + map.height()) as f64 * (m + 1) as f64;
    p.max(1000.0)
}

/// Parse a `.scen` file's problems. The first line must be `version 1`
/// (or `version 1.0`); every other non-blank line is a problem of nine
/// tab-separated fields: bucket, map file, map width, map height, start x,
/// start y, goal x, goal y, optimal length.
pub fn parse_scen(text: &str) -> Result<Vec<BenchmarkProblem>, ImportError> {
    let version_needed = "not a scenario file: the first line must be `version 1`";
    let mut lines = text.lines().enumerate();
    let first = lines.next().map_or("", |(_, l)| l);
    let version: Vec<&str> = first.split_whitespace().collect();
    match version.as_slice() {
        ["version", "1" | "1.0"] => {}
        ["version", v] => {
            return Err(fail(
                Some(1),
                format!(
                    "scenario version {v:?} is not supported: the first line must be `version 1`"
                ),
            ));
        }
        [] if text.trim().is_empty() => {
            return Err(fail(None, format!("the file is empty; {version_needed}")));
        }
        _ => return Err(fail(Some(1), version_needed)),
    }
    let mut out = Vec::new();
    for (i, line) in lines {
        let line = line.trim_end();
        if line.trim().is_empty() {
            continue;
        }
        let at = Some(i + 1);
        let f: Vec<&str> = line.split('\t').collect();
        if f.len() != 9 {
            return Err(fail(
                at,
                format!("expected 9 tab-separated fields, found {}", f.len()),
            ));
        }
        let num = |k: usize| -> Result<usize, ImportError> {
            f[k].trim().parse().map_err(|_| {
                fail(
                    at,
                    format!("field {} is not a whole number: {:?}", k + 1, f[k]),
                )
            })
        };
        let map_file = f[1].trim();
        if map_file.is_empty() {
            return Err(fail(at, "field 2 (the map file) is empty"));
        }
        let optimal_length: f64 = f[8]
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| {
                fail(
                    at,
                    format!("field 9 is not a non-negative number: {:?}", f[8]),
                )
            })?;
        out.push(BenchmarkProblem {
            line: i + 1,
            bucket: num(0)?,
            map_file: map_file.to_string(),
            width: num(2)?,
            height: num(3)?,
            start: (num(4)?, num(5)?),
            goal: (num(6)?, num(7)?),
            optimal_length,
        });
    }
    Ok(out)
}

/// The last component of a path written with `/` or `\`.
fn file_name(path: &str) -> &str {
    path.rsplit(['/', '\\']).next().unwrap_or(path)
}

/// Put a scenario problem's start and goal on the map (benchmark y counts
/// from the top). `map_file` is the imported `.map` file (a path or just its
/// name): the problem must name a file of the same name (folders aside) and
/// give the map's width and height.
pub fn apply_problem(
    map: &mut Map,
    map_file: &str,
    p: &BenchmarkProblem,
) -> Result<(), ImportError> {
    let at = Some(p.line);
    let (ours, theirs) = (file_name(map_file), file_name(&p.map_file));
    let (w, h) = (map.width(), map.height());
    if ours != theirs {
        return Err(fail(
            at,
            format!(
                "this problem is for {theirs} ({} x {}), not {ours} ({w} x {h})",
                p.width, p.height
            ),
        ));
    }
    if (p.width, p.height) != (w, h) {
        return Err(fail(
            at,
            format!(
                "this problem gives {ours} as {} x {}, but the map is {w} x {h}",
                p.width, p.height
            ),
        ));
    }
    let to_cell = |(x, y): (usize, usize), what: &str| -> Result<Cell, ImportError> {
        if x >= w || y >= h {
            return Err(fail(at, format!("{what} ({x}, {y}) is off the map")));
        }
        Ok(Cell::new(x, h - 1 - y))
    };
    let (s, t) = (to_cell(p.start, "start")?, to_cell(p.goal, "goal")?);
    for (c, what) in [(s, "start"), (t, "goal")] {
        if map.is_obstacle(c) {
            return Err(fail(
                at,
                format!("{what} cell {} is an obstacle", map.number(c)),
            ));
        }
    }
    if s == t {
        return Err(fail(at, "start and goal are the same cell"));
    }
    map.start = s;
    map.target = t;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "type octile\nheight 3\nwidth 4\nmap\n..@.\nT.S.\n.W.G\n";

    #[test]
    fn reads_terrain_with_row_zero_at_the_top() {
        let map = parse_map(SMALL, "small").unwrap();
        assert_eq!((map.width(), map.height()), (4, 3));
        // '@' at x=2 of the top row; 'T' (tree) at x=0 of the middle row.
        assert_eq!(map.obstacle_numbers(), vec![5, 11]);
        assert_eq!(map.number(map.start), 1);
        assert_eq!(map.number(map.target), 12);
        // m from the any-angle path; the penalty above any path of up to
        // the most waypoints.
        assert!(map.planner.waypoints_auto);
        assert_eq!(
            map.planner.ps,
            Planner::default().ps,
            "small: default settings"
        );
        assert_eq!(
            map.objective.penalty,
            10.0 * 7.0 * (MAX_WAYPOINTS + 1) as f64
        );
    }

    #[test]
    fn refuses_broken_files_with_the_line() {
        let cases = [
            ("hello\n", "line 1: not a Moving AI map"),
            (
                "type octile\nheight x\n",
                "line 2: `height` needs exactly one whole number, got \"x\"",
            ),
            (
                "type octile\nheight 3 7\nwidth 3\nmap\n",
                "line 2: `height` needs exactly one whole number, got \"3 7\"",
            ),
            (
                "type octile\nheight 3\nwidth\nmap\n",
                "line 3: `width` needs exactly one whole number, got \"\"",
            ),
            (
                "type hex\nheight 2\nwidth 2\nmap\n..\n..\n",
                "line 1: map type \"hex\" is not supported",
            ),
            ("type\nheight 2\n", "line 1: not a Moving AI map"),
            (
                "type octile\nheight 2\nwidth 2\nmap x\n..\n..\n",
                "line 4: expected `map` alone",
            ),
            (
                "type octile\nheight 2\nwidth 3\nmap\n...\n..\n",
                "line 6: row has 2 cells",
            ),
            (
                "type octile\nheight 2\nwidth 3\nmap\n...\n.?.\n",
                "line 6: unknown terrain '?'",
            ),
            ("type octile\nheight 2\nwidth 3\nmap\n...\n", "found 1 rows"),
            (
                "type octile\nheight 2\nwidth 2\nmap\n@@\n@.\n",
                "only one free cell",
            ),
            (
                "type octile\nheight 1\nwidth 3\nmap\n...\n",
                "must be 2..=1024",
            ),
        ];
        for (text, needle) in cases {
            let err = parse_map(text, "x").unwrap_err().to_string();
            assert!(err.contains(needle), "{err:?} lacks {needle:?}");
        }
    }

    #[test]
    fn scenario_problems_set_start_and_goal() {
        let scen = "version 1\n0\tmaps/x/small.map\t4\t3\t1\t1\t3\t0\t2.41421356\n";
        let problems = parse_scen(scen).unwrap();
        assert_eq!(problems.len(), 1);
        assert_eq!(problems[0].map_file, "maps/x/small.map");
        assert_eq!(
            (problems[0].width, problems[0].height, problems[0].line),
            (4, 3, 2)
        );
        let mut map = parse_map(SMALL, "small").unwrap();
        apply_problem(&mut map, "some/dir/small.map", &problems[0]).unwrap();
        assert_eq!(map.start, Cell::new(1, 1));
        assert_eq!(map.target, Cell::new(3, 2));
        let bad = BenchmarkProblem {
            start: (2, 0),
            goal: (0, 0),
            ..problems[0].clone()
        };
        assert_eq!(
            apply_problem(&mut map, "small.map", &bad)
                .unwrap_err()
                .to_string(),
            "line 2: start cell 11 is an obstacle"
        );
        assert!(parse_scen("v\n").is_err());
        assert!(
            parse_scen("version 1\n0\ta\t1\n")
                .unwrap_err()
                .to_string()
                .contains("line 2")
        );
    }

    #[test]
    fn a_problem_must_be_for_this_map() {
        let mut map = parse_map(SMALL, "small").unwrap();
        let before = map.clone();
        let line = |m: &str, w: usize, h: usize| {
            format!("version 1\n\n0\t{m}\t{w}\t{h}\t1\t1\t3\t0\t2.4\n")
        };
        let cases = [
            (
                line("Berlin_0_512.map", 512, 512),
                "line 3: this problem is for Berlin_0_512.map (512 x 512), not small.map (4 x 3)",
            ),
            (
                line("a\\other.map", 4, 3),
                "line 3: this problem is for other.map (4 x 3), not small.map (4 x 3)",
            ),
            (
                line("small.map", 3, 4),
                "line 3: this problem gives small.map as 3 x 4, but the map is 4 x 3",
            ),
        ];
        for (text, message) in cases {
            let p = parse_scen(&text).unwrap();
            let err = apply_problem(&mut map, "small.map", &p[0]).unwrap_err();
            assert_eq!(err.to_string(), message);
            assert_eq!(map, before, "nothing changes");
        }
    }

    #[test]
    fn scenario_lines_must_parse() {
        let ok = "0\tsmall.map\t4\t3\t1\t1\t3\t0\t2.4";
        let cases = [
            ("".to_string(), "the file is empty"),
            ("version 2\n".to_string(), "line 1: scenario version \"2\""),
            (
                format!("0\tsmall.map\n{ok}\n"),
                "line 1: not a scenario file",
            ),
            (format!("version 1.0\n{ok}\tx\n"), "line 2: expected 9"),
            (
                format!("version 1\n{ok}\n{}\n", ok.replacen('0', "b", 1)),
                "line 3: field 1 is not a whole number",
            ),
            (
                format!("version 1\n{}\n", ok.replace("\t4\t", "\t-4\t")),
                "line 2: field 3 is not a whole number",
            ),
            (
                format!("version 1\n{}\n", ok.replace("small.map", " ")),
                "line 2: field 2 (the map file) is empty",
            ),
            (
                format!("version 1\n{}\n", ok.replace("2.4", "NaN")),
                "line 2: field 9 is not a non-negative number",
            ),
            (
                format!("version 1\n{}\n", ok.replace("2.4", "-1")),
                "line 2: field 9 is not a non-negative number",
            ),
        ];
        for (text, needle) in cases {
            let err = parse_scen(&text).unwrap_err().to_string();
            assert!(err.contains(needle), "{err:?} lacks {needle:?}");
            assert!(!err.contains('\n'), "{err:?}");
        }
        let p = parse_scen(&format!("version 1.0\r\n{ok}\r\n\r\n")).unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].optimal_length, 2.4);
    }
}
