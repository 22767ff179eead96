//! Reading a map file: the TOML text into a checked [`Map`], or the first
//! thing wrong with it and where (a byte span of the text).

use std::ops::Range;

use serde::Deserialize;
use serde::de::Deserializer;
use toml::Spanned;

use super::solvers::{self, Table};
use super::{MAX_WEIGHT, MapErrorKind, Refusal};
use crate::map::{
    Cell, Change, DriveSettings, Event, MAX_SIDE, MAX_SPEED, MAX_TICKS, MAX_WAYPOINTS, MIN_SIDE,
    Map, Mode, Mover, Repeat, Replan,
};
use crate::solver::{GaSettings, PsSettings, PsoSettings, Ranking};

/// The largest map file that is read (64 MB): a larger file, or a device
/// that never ends, is refused before it is read.
pub const MAX_MAP_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// A number that TOML may write as an integer or a float.
#[derive(Clone, Copy, Debug)]
struct Number(f64);

impl<'de> Deserialize<'de> for Number {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        f64::deserialize(d).map(Number)
    }
}

type SNum = Option<Spanned<Number>>;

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
struct RawDrive {
    speed: SNum,
    replan: Option<Spanned<RawReplan>>,
    margin: SNum,
    max_ticks: Option<Spanned<i64>>,
    event_ticks: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawReplan {
    Ticks(i64),
    Word(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMover {
    cells: Spanned<Vec<Spanned<i64>>>,
    steps: Spanned<Vec<Spanned<Vec<i64>>>>,
    every: Option<Spanned<i64>>,
    first: Option<Spanned<i64>>,
    repeat: Option<Spanned<String>>,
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

fn at<T>(s: &Spanned<T>) -> Option<Range<usize>> {
    Some(s.span())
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
/// where that is not `[objective]` or `[planner]`: `drive.speed`).
fn wrong_type(text: &str, message: &str, span: Option<&Range<usize>>) -> Option<MapErrorKind> {
    let rest = message.trim().strip_prefix("invalid type: ")?;
    let (got, want) = rest.split_once(", expected ")?;
    let before = text.get(..span?.start)?;
    let line = before.rsplit('\n').next()?;
    let key = line.split_once('=')?.0.trim().trim_matches('"');
    if key.is_empty() || !key.chars().all(|c| c.is_alphanumeric() || c == '_') {
        return None;
    }
    let table = before
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim());
    let key = match table {
        Some(t) if t != "objective" && t != "planner" => format!("{t}.{key}"),
        _ => key.to_string(),
    };
    let expected = match want.trim() {
        "f64" | "f32" => "a number".to_string(),
        "u8" | "u16" | "u32" | "u64" | "usize" | "i8" | "i16" | "i32" | "i64" | "isize" => {
            "a whole number".to_string()
        }
        "a boolean" | "bool" => "true or false".to_string(),
        "a string" => "a word in quotes".to_string(),
        w => w.to_string(),
    };
    // `string "three"`, `integer `5``, `floating point `1.5``, `boolean `true``
    let got = match got.split_once(' ') {
        Some(("string", s)) => s.to_string(),
        Some((_, s)) if s.starts_with('`') => s.trim_matches('`').to_string(),
        Some(("floating", s)) => s.trim_start_matches("point ").trim_matches('`').to_string(),
        _ => got.to_string(),
    };
    Some(MapErrorKind::Value(Box::new(super::BadValue {
        key,
        expected,
        got: crate::text::one_line(&got),
    })))
}

/// Parse and validate map text. On error, the kind and the byte span.
pub(in crate::map) fn parse(text: &str) -> Result<Map, Refusal> {
    let raw: RawMap = toml::from_str(text).map_err(|e| {
        let kind = wrong_type(text, e.message(), e.span().as_ref())
            .unwrap_or_else(|| MapErrorKind::Syntax(plain_message(e.message())));
        (kind, e.span())
    })?;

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
    let mut map = Map::new(w as usize, h as usize).map_err(|k| (k, at(&raw.width)))?;
    map.name = raw.name.into_inner();
    map.description = raw.description.unwrap_or_default();

    let cell_of = |map: &Map, n: &Spanned<i64>| -> Result<Cell, Refusal> {
        let v = *n.get_ref();
        usize::try_from(v).ok().and_then(|u| map.cell(u)).ok_or((
            MapErrorKind::CellOutOfRange {
                number: v,
                cells: map.cells(),
            },
            at(n),
        ))
    };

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
                let c = cell_of(&map, n)?;
                map.obstacles[c.row * map.width + c.col] = true;
            }
            let (s, t) = (cell_of(&map, start)?, cell_of(&map, target)?);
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
            parse_grid(text, grid, &mut map)?;
        }
    }

    if let Some(o) = raw.objective {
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
    }

    if let Some(p) = raw.planner {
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
    }

    // Events: checked by applying them in order to a copy of the map.
    let mut sim = map.clone();
    let mut last_step = 1;
    for ev in &raw.events {
        let e = ev.get_ref();
        let step = *e.step.get_ref();
        if step < last_step || step > u32::MAX as i64 {
            return Err((MapErrorKind::EventStep(step), at(&e.step)));
        }
        last_step = step;
        let cells = |list: &[Spanned<i64>]| -> Result<Vec<Cell>, Refusal> {
            list.iter().map(|n| cell_of(&map, n)).collect()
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
        map.events.push(Event {
            step: step as u32,
            tick,
            change,
        });
    }
    if let Some(d) = &raw.drive {
        map.drive = parse_drive(d)?;
    }
    for m in &raw.movers {
        let mover = parse_mover(&map, m)?;
        map.movers.push(mover);
    }
    Ok(map)
}

/// An integer setting in `range`, or the error `what` at its position.
fn int_in(
    v: &Spanned<i64>,
    range: std::ops::RangeInclusive<i64>,
    err: impl Fn(i64) -> MapErrorKind,
) -> Result<u32, Refusal> {
    let x = *v.get_ref();
    if range.contains(&x) {
        Ok(x as u32)
    } else {
        Err((err(x), at(v)))
    }
}

/// The `[drive]` table, checked (docs/model.md, drives).
fn parse_drive(d: &Spanned<RawDrive>) -> Result<DriveSettings, Refusal> {
    let raw = d.get_ref();
    let mut out = DriveSettings::default();
    let bad = |msg: String| MapErrorKind::Drive(msg);
    if let Some(v) = &raw.speed {
        let x = v.get_ref().0;
        if !(x > 0.0 && x <= MAX_SPEED) {
            return Err((
                bad(format!(
                    "speed must be a number of cells per tick above 0 and at most {MAX_SPEED:e}, got {x}"
                )),
                at(v),
            ));
        }
        out.speed = x;
    }
    if let Some(v) = &raw.margin {
        let x = v.get_ref().0;
        if !(x.is_finite() && x >= 0.0) {
            return Err((
                bad(format!(
                    "margin must be a fraction >= 0 (0.05 is 5%), got {x}"
                )),
                at(v),
            ));
        }
        out.margin = x;
    }
    if let Some(v) = &raw.replan {
        let word = match v.get_ref() {
            RawReplan::Ticks(n) => n.to_string(),
            RawReplan::Word(w) => w.clone(),
        };
        let refused = || {
            (
                bad(format!(
                    "replan must be \"blocked\", \"every\" or a number of ticks 1..={MAX_TICKS}, got {word:?}"
                )),
                at(v),
            )
        };
        out.replan = match v.get_ref() {
            RawReplan::Ticks(n) if (1..=i64::from(MAX_TICKS)).contains(n) => {
                Replan::Ticks(*n as u32)
            }
            RawReplan::Ticks(_) => return Err(refused()),
            RawReplan::Word(w) if w == "blocked" => Replan::Blocked,
            RawReplan::Word(w) if w == "every" => Replan::Every,
            RawReplan::Word(_) => return Err(refused()),
        };
    }
    if let Some(v) = &raw.max_ticks {
        out.max_ticks = int_in(v, 1..=i64::from(MAX_TICKS), |x| {
            bad(format!("max_ticks must be 1..={MAX_TICKS}, got {x}"))
        })?;
    }
    if let Some(v) = &raw.event_ticks {
        out.event_ticks = int_in(v, 1..=i64::from(MAX_TICKS), |x| {
            bad(format!("event_ticks must be 1..={MAX_TICKS}, got {x}"))
        })?;
    }
    Ok(out)
}

/// One `[[movers]]` entry, checked against the map's obstacles and the
/// movers before it (docs/model.md, drives).
fn parse_mover(map: &Map, m: &Spanned<RawMover>) -> Result<Mover, Refusal> {
    let raw = m.get_ref();
    let bad = |msg: String| MapErrorKind::Mover(msg);
    if raw.cells.get_ref().is_empty() {
        return Err((
            bad("cells must list at least one obstacle cell".into()),
            at(&raw.cells),
        ));
    }
    let mut cells = Vec::new();
    for n in raw.cells.get_ref() {
        let v = *n.get_ref();
        let cell = usize::try_from(v).ok().and_then(|u| map.cell(u)).ok_or((
            MapErrorKind::CellOutOfRange {
                number: v,
                cells: map.cells(),
            },
            at(n),
        ))?;
        if !map.is_obstacle(cell) {
            return Err((
                bad(format!("cell {v} is not an obstacle of the map")),
                at(n),
            ));
        }
        if cells.contains(&cell) {
            return Err((bad(format!("cell {v} is listed twice")), at(n)));
        }
        if map.movers.iter().any(|o| o.cells.contains(&cell)) {
            return Err((
                bad(format!("cell {v} already belongs to an earlier mover")),
                at(n),
            ));
        }
        cells.push(cell);
    }
    if raw.steps.get_ref().is_empty() {
        return Err((
            bad("steps must list at least one offset [dx, dy]".into()),
            at(&raw.steps),
        ));
    }
    let limit = MAX_SIDE as i64;
    let mut steps = Vec::new();
    for s in raw.steps.get_ref() {
        match s.get_ref().as_slice() {
            [dx, dy] if dx.abs() <= limit && dy.abs() <= limit => {
                steps.push((*dx as i32, *dy as i32))
            }
            [_, _] => {
                return Err((
                    bad(format!("an offset must be at most {limit} cells each way")),
                    at(s),
                ));
            }
            other => {
                return Err((
                    bad(format!(
                        "an offset is a pair [dx, dy] of whole cells, got {} numbers",
                        other.len()
                    )),
                    at(s),
                ));
            }
        }
    }
    let every = match &raw.every {
        Some(v) => int_in(v, 1..=i64::from(MAX_TICKS), |x| {
            bad(format!("every must be 1..={MAX_TICKS} ticks, got {x}"))
        })?,
        None => 1,
    };
    let first = match &raw.first {
        Some(v) => int_in(v, 1..=i64::from(MAX_TICKS), |x| {
            bad(format!("first must be a tick 1..={MAX_TICKS}, got {x}"))
        })?,
        None => 1,
    };
    let repeat = match &raw.repeat {
        None => Repeat::Once,
        Some(r) => match r.get_ref().as_str() {
            "once" => Repeat::Once,
            "loop" => Repeat::Loop,
            "bounce" => Repeat::Bounce,
            other => {
                return Err((
                    bad(format!(
                        "repeat must be \"once\", \"loop\" or \"bounce\", got {other:?}"
                    )),
                    at(r),
                ));
            }
        },
    };
    Ok(Mover {
        cells,
        steps,
        every,
        first,
        repeat,
    })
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
