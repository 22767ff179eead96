//! Import of the Moving AI Lab grid benchmark (Sturtevant, "Benchmarks for
//! Grid-Based Pathfinding", 2012): `.map` files and `.scen` problems.
//!
//! `.` and `G` are free; `@`, `O`, `T` are obstacles. Swamp `S` and water `W`
//! are terrain that benchmark tools weigh differently; evopath has no terrain
//! costs, so the importer treats them as free (passable), as the benchmark's
//! own octile distances do.

use super::{Cell, MAX_SIDE, MIN_SIDE, Map};

/// One line of a `.scen` file: a start and a goal in benchmark coordinates
/// (x from the left, y from the top) and the optimal 8-connected length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Problem {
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
/// any feasible path's cost (MODEL.md section 8).
pub fn parse_map(text: &str, name: &str) -> Result<Map, ImportError> {
    let mut lines = text.lines().enumerate();
    let mut header = |key: &str| -> Result<Option<usize>, ImportError> {
        let (i, line) = lines
            .next()
            .ok_or_else(|| fail(None, format!("missing header line `{key}`")))?;
        let mut parts = line.split_whitespace();
        if parts.next() != Some(key) {
            return Err(fail(
                Some(i + 1),
                format!("expected `{key}`, found {line:?}"),
            ));
        }
        match parts.next() {
            None => Ok(None),
            Some(_) if key == "type" => Ok(None),
            Some(v) => v.parse().map(Some).map_err(|_| {
                fail(
                    Some(i + 1),
                    format!("`{key}` needs a whole number, got {v:?}"),
                )
            }),
        }
    };
    header("type").map_err(|_| {
        fail(
            Some(1),
            "not a Moving AI map: the first line must be `type octile`",
        )
    })?;
    let height = header("height")?.ok_or_else(|| fail(Some(2), "`height` needs a number"))?;
    let width = header("width")?.ok_or_else(|| fail(Some(3), "`width` needs a number"))?;
    header("map")?;
    if !(MIN_SIDE..=MAX_SIDE).contains(&width) || !(MIN_SIDE..=MAX_SIDE).contains(&height) {
        return Err(fail(
            Some(2),
            format!("width and height must be {MIN_SIDE}..={MAX_SIDE}, got {width} x {height}"),
        ));
    }
    let mut map = Map::new(width, height).map_err(|e| fail(Some(2), e.to_string()))?;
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
    map.objective.penalty = large_map_penalty(&map);
    Ok(map)
}

/// A penalty above the cost of any feasible path on a large map:
/// 10 x (width + height) x (m + 1) (MODEL.md section 8), never below the
/// paper's 1000.
pub fn large_map_penalty(map: &Map) -> f64 {
    let p = 10.0 * (map.width() + map.height()) as f64 * (map.planner.waypoints + 1) as f64;
    p.max(1000.0)
}

/// Parse a `.scen` file's problems.
pub fn parse_scen(text: &str) -> Result<Vec<Problem>, ImportError> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim_end_matches('\r');
        if i == 0 {
            if !line.starts_with("version") {
                return Err(fail(
                    Some(1),
                    "not a scenario file: the first line must be `version 1`",
                ));
            }
            continue;
        }
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split('\t').collect();
        if f.len() < 9 {
            return Err(fail(
                Some(i + 1),
                format!("expected 9 tab-separated fields, found {}", f.len()),
            ));
        }
        let num = |k: usize| -> Result<usize, ImportError> {
            f[k].trim().parse().map_err(|_| {
                fail(
                    Some(i + 1),
                    format!("field {} is not a whole number: {:?}", k + 1, f[k]),
                )
            })
        };
        let optimal_length: f64 = f[8]
            .trim()
            .parse()
            .map_err(|_| fail(Some(i + 1), format!("field 9 is not a number: {:?}", f[8])))?;
        out.push(Problem {
            start: (num(4)?, num(5)?),
            goal: (num(6)?, num(7)?),
            optimal_length,
        });
    }
    Ok(out)
}

/// Put a scenario problem's start and goal on the map (benchmark y counts
/// from the top).
pub fn apply_problem(map: &mut Map, p: &Problem) -> Result<(), ImportError> {
    let to_cell = |(x, y): (usize, usize), what: &str| -> Result<Cell, ImportError> {
        if x >= map.width() || y >= map.height() {
            return Err(fail(None, format!("{what} ({x}, {y}) is off the map")));
        }
        Ok(Cell::new(x, map.height() - 1 - y))
    };
    let (s, t) = (to_cell(p.start, "start")?, to_cell(p.goal, "goal")?);
    for (c, what) in [(s, "start"), (t, "goal")] {
        if map.is_obstacle(c) {
            return Err(fail(
                None,
                format!("{what} cell {} is an obstacle", map.number(c)),
            ));
        }
    }
    if s == t {
        return Err(fail(None, "start and goal are the same cell"));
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
        assert_eq!(map.objective.penalty, 1000.0);
    }

    #[test]
    fn refuses_broken_files_with_the_line() {
        let cases = [
            ("hello\n", "line 1: not a Moving AI map"),
            (
                "type octile\nheight x\n",
                "line 2: `height` needs a whole number",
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
        let scen = "version 1\n0\tsmall.map\t4\t3\t1\t1\t3\t0\t2.41421356\n";
        let problems = parse_scen(scen).unwrap();
        assert_eq!(problems.len(), 1);
        let mut map = parse_map(SMALL, "small").unwrap();
        apply_problem(&mut map, &problems[0]).unwrap();
        assert_eq!(map.start, Cell::new(1, 1));
        assert_eq!(map.target, Cell::new(3, 2));
        let bad = Problem {
            start: (2, 0),
            goal: (0, 0),
            optimal_length: 0.0,
        };
        assert!(
            apply_problem(&mut map, &bad)
                .unwrap_err()
                .to_string()
                .contains("is an obstacle")
        );
        assert!(parse_scen("v\n").is_err());
        assert!(
            parse_scen("version 1\n0\ta\t1\n")
                .unwrap_err()
                .to_string()
                .contains("line 2")
        );
    }
}
