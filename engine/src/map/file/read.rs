//! Reading a map file: the TOML text into a checked [`Map`], or the first
//! thing wrong with it and where (a byte span of the text).

use std::ops::Range;

use serde::Deserialize;
use toml::Spanned;

use super::movers::{RawDrive, RawMover, SNum, at, parse_drive, parse_movers};
use super::solvers::{self, Table};
use super::{MAX_WEIGHT, MapErrorKind, Refusal};
use crate::map::{Cell, Change, Event, MAX_SIDE, MAX_TICKS, MAX_WAYPOINTS, MIN_SIDE, Map, Mode};
use crate::solver::{GaSettings, PsSettings, PsoSettings, Ranking};

/// The largest map file read (64 MiB): a bigger file, or a device that
/// never ends (`/dev/zero`), is refused before it fills the memory.
pub const MAX_MAP_FILE_BYTES: u64 = 64 * 1024 * 1024;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    name: Spanned<String>,
    #[serde(default)]
    description: Option<String>,
    width: Spanned<i64>,
    height: Spanned<i64>,
    obstacles: Option<Spanned<Vec<Spanned<i64>>>>,
    start: Option<Spanned<i64>>,
    target: Option<Spanned<i64>>,
    grid: Option<Spanned<String>>,
    objective: Option<RawWeights>,
    planner: Option<RawPlanner>,
    #[serde(default)]
    events: Vec<Spanned<RawEvent>>,
    drive: Option<Spanned<RawDrive>>,
    #[serde(default)]
    movers: Vec<Spanned<RawMover>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWeights {
    alpha: SNum,
    beta: SNum,
    gamma: SNum,
    c: SNum,
    k: SNum,
    penalty: SNum,
    smoothness: Option<crate::map::Smoothness>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlanner {
    waypoints: Option<Spanned<toml::Value>>,
    mode: Option<Mode>,
    ranking: Option<Ranking>,
    ps: Option<Spanned<Table>>,
    ga: Option<Spanned<Table>>,
    pso: Option<Spanned<Table>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEvent {
    step: Spanned<i64>,
    tick: Option<Spanned<i64>>,
    #[serde(rename = "move")]
    mv: Option<Spanned<RawMove>>,
    add: Option<Vec<Spanned<i64>>>,
    remove: Option<Vec<Spanned<i64>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMove {
    from: Vec<Spanned<i64>>,
    to: Vec<Spanned<i64>>,
}

/// The TOML reader's message in the user's terms: a date-time where a map
/// wants a table or a number is reported as what it is, not by the name of
/// the reader's internal field.
fn plain_message(message: &str) -> String {
    let m = message.trim();
    if m.contains("$__toml_private_datetime") {
        return "a date-time is not allowed here: give a table, a number or a string as the key expects"
            .to_string();
    }
    // A name quoted from the file ("unknown field `...`") may hold control
    // characters through TOML escapes: write them as escapes, so that the
    // message stays one line and nothing reaches a terminal raw.
    crate::text::one_line(m)
}

/// The reader's "invalid type: string \"three\", expected f64" at a key
/// as a plain sentence naming the key: `alpha must be a number, got
/// "three"` (the key found before the value in `text`, with its table
/// where that is not `[objective]` or `[planner]`: `drive.speed`). Where
/// no key can be named, the same words without it.
fn wrong_type(text: &str, message: &str, span: Option<&Range<usize>>) -> Option<MapErrorKind> {
    let rest = message.trim().strip_prefix("invalid type: ")?;
    let (got, want) = rest.split_once(", expected ")?;
    let (expected, mut got) = type_words(got, want);
    // A date-time reads as a table with a private key: say what it is.
    if got == "a table"
        && span
            .and_then(|s| text.get(s.clone()))
            .is_some_and(|v| v.starts_with(|c: char| c.is_ascii_digit()))
    {
        got = "a date-time".to_string();
    }
    let key = span.and_then(|s| key_at(text, s.start));
    // `replan` takes a word or a number: its own message says which.
    match key.as_deref() {
        Some("drive.replan") => {
            return Some(MapErrorKind::Drive(crate::map::Replan::refusal(&got)));
        }
        Some("waypoints") => return Some(MapErrorKind::Waypoints(got)),
        _ => {}
    }
    let expected = if want.trim() == "any valid TOML value" {
        "a whole number from -9223372036854775808 to 9223372036854775807".to_string()
    } else {
        expected
    };
    let Some(key) = key else {
        return Some(MapErrorKind::Syntax(format!(
            "{expected} is expected here, got {got}"
        )));
    };
    Some(MapErrorKind::Value(Box::new(super::BadValue {
        key,
        expected,
        got,
    })))
}

/// What the reader expected and what it got, in the user's words: `a
/// number`, `a table`, the value itself (shortened and escaped).
fn type_words(got: &str, want: &str) -> (String, String) {
    let expected = match want.trim() {
        "f64" | "f32" => "a number",
        "u8" | "u16" | "u32" | "u64" | "usize" | "i8" | "i16" | "i32" | "i64" | "isize" => {
            "a whole number"
        }
        "a boolean" | "bool" => "true or false",
        "a string" => "a word in quotes",
        "a sequence" => "a list",
        w if w.starts_with("struct ") || w == "a map" => "a table",
        w => w,
    };
    // `string "three"`, `integer `5``, `floating point `1.5``, `boolean
    // `true``, `map`, `sequence`
    let got = match got.split_once(' ') {
        Some(("string", s)) => crate::text::echo(s),
        Some(("floating", s)) => {
            let s = s.trim_start_matches("point ").trim_matches('`');
            s.parse::<f64>()
                .map_or_else(|_| crate::text::echo(s), crate::text::number)
        }
        // `integer `99999999999999999999` as i128`: the number only.
        Some((_, s)) if s.starts_with('`') => {
            crate::text::echo(s.split('`').nth(1).unwrap_or_default())
        }
        _ => match got.trim() {
            "map" => "a table".to_string(),
            "sequence" => "a list".to_string(),
            other => crate::text::echo(other),
        },
    };
    (expected.to_string(), got)
}

/// The key whose value starts at byte `start`: `alpha` (for `alpha = ...`
/// or a table `[objective.alpha]`), `drive.speed` outside `[objective]`
/// and `[planner]`.
fn key_at(text: &str, start: usize) -> Option<String> {
    let before = text.get(..start)?;
    let line = before.rsplit('\n').next()?;
    let header = |l: &str| {
        l.trim()
            .trim_matches(|c| c == '[' || c == ']')
            .trim()
            .to_string()
    };
    let plain = |k: &str| !k.is_empty() && k.chars().all(|c| c.is_alphanumeric() || c == '_');
    let Some((key, _)) = line.split_once('=') else {
        // A table where a value belongs: `[objective.alpha]`.
        let rest = text.get(start..)?.lines().next()?;
        let path = header(rest);
        let key = path
            .strip_prefix("objective.")
            .or_else(|| path.strip_prefix("planner."))
            .unwrap_or(&path);
        return key
            .split('.')
            .all(plain)
            .then(|| key.to_string())
            .filter(|_| rest.trim_start().starts_with('['));
    };
    let key = key.trim().trim_matches('"');
    if !plain(key) {
        return None;
    }
    let table = before
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(header);
    Some(match table {
        Some(t) if t != "objective" && t != "planner" => format!("{t}.{key}"),
        _ => key.to_string(),
    })
}

/// Parse and validate map text. On error, the kind and the byte span.
pub(in crate::map) fn parse(text: &str) -> Result<Map, Refusal> {
    let raw: RawMap = toml::from_str(text).map_err(|e| {
        let kind = wrong_type(text, e.message(), e.span().as_ref())
            .unwrap_or_else(|| MapErrorKind::Syntax(plain_message(e.message())));
        (kind, e.span())
    })?;
    let (w, h) = checked_size(&raw)?;
    let mut map = Map::new(w, h).map_err(|k| (k, at(&raw.width)))?;
    map.name = raw.name.clone().into_inner();
    map.description = raw.description.clone().unwrap_or_default();
    read_obstacles(text, &raw, &mut map)?;
    if let Some(o) = &raw.objective {
        read_weights(o, &mut map)?;
    }
    if let Some(p) = &raw.planner {
        read_planner(p, &mut map)?;
    }
    map.events = read_events(&raw.events, &map)?;
    if let Some(d) = &raw.drive {
        map.drive = parse_drive(d)?;
    }
    map.movers = parse_movers(&map, &raw.movers)?;
    Ok(map)
}

/// The width and height, each within the map's limits.
fn checked_size(raw: &RawMap) -> Result<(usize, usize), Refusal> {
    let (w, h) = (*raw.width.get_ref(), *raw.height.get_ref());
    let side_ok = |v: i64| (MIN_SIDE as i64..=MAX_SIDE as i64).contains(&v);
    if !side_ok(w) || !side_ok(h) {
        let span = if side_ok(w) {
            at(&raw.height)
        } else {
            at(&raw.width)
        };
        let clamp = |v: i64| v.max(0) as usize;
        return Err((
            MapErrorKind::Size {
                width: clamp(w),
                height: clamp(h),
            },
            span,
        ));
    }
    Ok((w as usize, h as usize))
}

/// The cell of the number `n` on `map`, or the refusal that names it.
fn cell_of(map: &Map, n: &Spanned<i64>) -> Result<Cell, Refusal> {
    let v = *n.get_ref();
    usize::try_from(v).ok().and_then(|u| map.cell(u)).ok_or((
        MapErrorKind::CellOutOfRange {
            number: v,
            cells: map.cells(),
        },
        at(n),
    ))
}

/// The obstacles, start and target: a list with `start` and `target`, or
/// the picture of `grid`.
fn read_obstacles(text: &str, raw: &RawMap, map: &mut Map) -> Result<(), Refusal> {
    match (&raw.obstacles, &raw.grid) {
        (Some(_), Some(g)) => return Err((MapErrorKind::BothObstacleForms, at(g))),
        (None, None) => return Err((MapErrorKind::NoObstacleForm, None)),
        (Some(list), None) => {
            let start = raw
                .start
                .as_ref()
                .ok_or((MapErrorKind::Missing("start"), None))?;
            let target = raw
                .target
                .as_ref()
                .ok_or((MapErrorKind::Missing("target"), None))?;
            for n in list.get_ref() {
                let c = cell_of(map, n)?;
                map.obstacles[c.row * map.width + c.col] = true;
            }
            let (s, t) = (cell_of(map, start)?, cell_of(map, target)?);
            if map.is_obstacle(s) {
                return Err((MapErrorKind::StartOnObstacle(map.number(s)), at(start)));
            }
            if map.is_obstacle(t) {
                return Err((MapErrorKind::TargetOnObstacle(map.number(t)), at(target)));
            }
            if s == t {
                return Err((MapErrorKind::StartIsTarget(map.number(s)), at(target)));
            }
            map.start = s;
            map.target = t;
        }
        (None, Some(grid)) => {
            if let Some(s) = &raw.start {
                return Err((MapErrorKind::StartTargetWithGrid("start"), at(s)));
            }
            if let Some(t) = &raw.target {
                return Err((MapErrorKind::StartTargetWithGrid("target"), at(t)));
            }
            parse_grid(text, grid, map)?;
        }
    }

    Ok(())
}

/// The `[objective]` table over the defaults.
fn read_weights(o: &RawWeights, map: &mut Map) -> Result<(), Refusal> {
    let w = &mut map.objective;
    let fields: [(&'static str, &SNum, &mut f64); 6] = [
        ("alpha", &o.alpha, &mut w.alpha),
        ("beta", &o.beta, &mut w.beta),
        ("gamma", &o.gamma, &mut w.gamma),
        ("c", &o.c, &mut w.c),
        ("k", &o.k, &mut w.k),
        ("penalty", &o.penalty, &mut w.penalty),
    ];
    for (name, raw_value, slot) in fields {
        if let Some(v) = raw_value {
            let value = v.get_ref().0;
            if !(0.0..=MAX_WEIGHT).contains(&value) {
                return Err((MapErrorKind::Weight { name, value }, at(v)));
            }
            *slot = value;
        }
    }
    if let Some(s) = o.smoothness {
        w.smoothness = s;
    }
    Ok(())
}

/// The `[planner]` table and its solver tables over the defaults.
fn read_planner(p: &RawPlanner, map: &mut Map) -> Result<(), Refusal> {
    let pl = &mut map.planner;
    if let Some(m) = &p.waypoints {
        match m.get_ref() {
            toml::Value::Integer(v) if (1..=MAX_WAYPOINTS as i64).contains(v) => {
                pl.waypoints = *v as usize;
                pl.waypoints_auto = false;
            }
            toml::Value::String(s) if s == "auto" => pl.waypoints_auto = true,
            other => {
                return Err((MapErrorKind::Waypoints(solvers::shown(other)), at(m)));
            }
        }
    }
    if let Some(mode) = p.mode {
        pl.mode = mode;
    }
    if let Some(r) = p.ranking {
        pl.ranking = r;
    }
    if let Some(t) = &p.ps {
        pl.ps = solvers::read("ps", t, &pl.ps, PsSettings::validate)?;
    }
    if let Some(t) = &p.ga {
        pl.ga = solvers::read("ga", t, &pl.ga, GaSettings::validate)?;
    }
    if let Some(t) = &p.pso {
        pl.pso = solvers::read("pso", t, &pl.pso, PsoSettings::validate)?;
    }
    Ok(())
}

/// The events, checked by applying them in order to a copy of the map.
fn read_events(events: &[Spanned<RawEvent>], map: &Map) -> Result<Vec<Event>, Refusal> {
    let mut sim = map.clone();
    let mut out = Vec::with_capacity(events.len());
    let mut last_step = 1;
    for ev in events {
        let e = ev.get_ref();
        let step = *e.step.get_ref();
        if step < last_step || step > u32::MAX as i64 {
            return Err((MapErrorKind::EventStep(step), at(&e.step)));
        }
        last_step = step;
        let cells = |list: &[Spanned<i64>]| -> Result<Vec<Cell>, Refusal> {
            list.iter().map(|n| cell_of(map, n)).collect()
        };
        let change = match (&e.mv, &e.add, &e.remove) {
            (Some(m), None, None) => Change::Move {
                from: cells(&m.get_ref().from)?,
                to: cells(&m.get_ref().to)?,
            },
            (None, Some(a), None) => Change::Add(cells(a)?),
            (None, None, Some(r)) => Change::Remove(cells(r)?),
            _ => return Err((MapErrorKind::EventChange, at(ev))),
        };
        sim.apply(&change).map_err(|k| (k, at(ev)))?;
        let tick = match &e.tick {
            Some(t) => {
                let v = *t.get_ref();
                if !(1..=i64::from(MAX_TICKS)).contains(&v) {
                    return Err((MapErrorKind::EventTick(v), at(t)));
                }
                Some(v as u32)
            }
            None => None,
        };
        out.push(Event {
            step: step as u32,
            tick,
            change,
        });
    }
    Ok(out)
}

/// Read the picture: top row first, `.` `#` `S` `T`, spaces optional.
fn parse_grid(text: &str, grid: &Spanned<String>, map: &mut Map) -> Result<(), Refusal> {
    let rows: Vec<Vec<char>> = grid
        .get_ref()
        .lines()
        .map(|l| l.chars().filter(|c| !c.is_whitespace()).collect::<Vec<_>>())
        .filter(|r| !r.is_empty())
        .collect();
    let row_span = |i: usize| grid_row_span(text, grid.span(), i).or(Some(grid.span()));
    if rows.len() != map.height {
        return Err((
            MapErrorKind::GridRows {
                found: rows.len(),
                expected: map.height,
            },
            Some(grid.span()),
        ));
    }
    let (mut starts, mut targets) = (Vec::new(), Vec::new());
    for (i, r) in rows.iter().enumerate() {
        if r.len() != map.width {
            return Err((
                MapErrorKind::RaggedGrid {
                    row: i + 1,
                    found: r.len(),
                    expected: map.width,
                },
                row_span(i),
            ));
        }
        let row = map.height - 1 - i;
        for (col, ch) in r.iter().enumerate() {
            let cell = Cell::new(col, row);
            match ch {
                '.' => {}
                '#' => map.obstacles[row * map.width + col] = true,
                'S' => starts.push(cell),
                'T' => targets.push(cell),
                other => {
                    return Err((
                        MapErrorKind::GridChar {
                            row: i + 1,
                            ch: *other,
                        },
                        row_span(i),
                    ));
                }
            }
        }
    }
    for (ch, found) in [('S', &starts), ('T', &targets)] {
        if found.len() != 1 {
            return Err((
                MapErrorKind::GridMarker {
                    ch,
                    count: found.len(),
                },
                Some(grid.span()),
            ));
        }
    }
    map.start = starts[0];
    map.target = targets[0];
    Ok(())
}

/// The byte span of the i-th non-empty picture row inside the grid value.
fn grid_row_span(text: &str, span: Range<usize>, i: usize) -> Option<Range<usize>> {
    let raw = text.get(span.clone())?;
    let mut offset = span.start;
    let mut seen = 0;
    for line in raw.split_inclusive('\n') {
        let content = line.trim().trim_matches(|c| c == '"' || c == '\'').trim();
        if !content.is_empty() {
            if seen == i {
                let lead = line.len() - line.trim_start().len();
                return Some(offset + lead..offset + line.len());
            }
            seen += 1;
        }
        offset += line.len();
    }
    None
}
