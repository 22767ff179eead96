//! The TOML map format (docs/model.md, map files): parsing with positions for
//! every error, validation, writing in the picture form, atomic saving.

use std::fmt;
use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::de::Deserializer;
use serde::{Deserialize, Serialize};
use toml::Spanned;

use super::{
    Cell, Change, DriveSettings, Event, MAX_SIDE, MAX_SPEED, MAX_TICKS, MAX_WAYPOINTS, MIN_SIDE,
    Map, Mode, Mover, Planner, Repeat, Replan, Weights,
};
use crate::solver::{GaSettings, PsSettings, PsoSettings, Ranking};

/// The largest weight a map may give. Paths have at most 17 segments of at
/// most 1449 cells each, so every objective stays below 1e29: finite, with
/// room to compare.
pub const MAX_WEIGHT: f64 = 1e12;

/// What is wrong with a map, without where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MapErrorKind {
    #[error("cannot {action}: {message}")]
    Io {
        action: &'static str,
        message: String,
    },
    #[error("{0}")]
    Syntax(String),
    #[error("width and height must be {MIN_SIDE}..={MAX_SIDE}, got {width} x {height}")]
    Size { width: usize, height: usize },
    #[error("cell {number} is off the map (cells are 1..={cells})")]
    CellOutOfRange { number: i64, cells: usize },
    #[error("start cell {0} is an obstacle")]
    StartOnObstacle(usize),
    #[error("target cell {0} is an obstacle")]
    TargetOnObstacle(usize),
    #[error("start and target are the same cell {0}")]
    StartIsTarget(usize),
    #[error(
        "both obstacle forms given: use either `obstacles` (with `start` and `target`) or `grid`"
    )]
    BothObstacleForms,
    #[error(
        "no obstacles given: add `obstacles = [...]` with `start` and `target`, or a `grid` picture"
    )]
    NoObstacleForm,
    #[error("`{0}` is missing (the `obstacles` form needs `start` and `target`)")]
    Missing(&'static str),
    #[error("`{0}` cannot be given with `grid`: mark it in the picture with S or T")]
    StartTargetWithGrid(&'static str),
    #[error("grid has {found} rows, expected height {expected}")]
    GridRows { found: usize, expected: usize },
    #[error("grid row {row} has {found} cells, expected width {expected} (ragged picture)")]
    RaggedGrid {
        row: usize,
        found: usize,
        expected: usize,
    },
    #[error("grid row {row}: unknown character {ch:?} (use . # S T)")]
    GridChar { row: usize, ch: char },
    #[error("grid must mark exactly one {ch}, found {count}")]
    GridMarker { ch: char, count: usize },
    #[error(
        "weight {name} must be a number in 0..=1e12 (a larger one could make the objective overflow), got {value:?}"
    )]
    Weight { name: &'static str, value: f64 },
    #[error("waypoints must be 1..={MAX_WAYPOINTS}, got {0}")]
    Waypoints(i64),
    #[error("event step must be 1 or more, and steps must not decrease: got {0}")]
    EventStep(i64),
    #[error("an event needs exactly one of `move`, `add`, `remove`")]
    EventChange,
    #[error("move lists differ in length: {from} from, {to} to")]
    MoveLengths { from: usize, to: usize },
    #[error("event cell {} {what}", cell.map_or("?".to_string(), |c| c.to_string()))]
    EventCell {
        cell: Option<usize>,
        what: &'static str,
    },
    #[error("planner setting: {0}")]
    Setting(String),
    #[error("[drive]: {0}")]
    Drive(String),
    #[error("[[movers]]: {0}")]
    Mover(String),
    #[error("event tick must be 1..={MAX_TICKS}, got {0}")]
    EventTick(i64),
    #[error(
        "unknown setting `{0}`: use an objective or planner key (alpha, waypoints, ...), ps.KEY, ga.KEY, pso.KEY, or a drive key (speed, replan, margin, max_ticks, event_ticks)"
    )]
    UnknownSetting(String),
}

/// A map error with the file and, where TOML gives one, line and column.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct MapError {
    pub file: Option<PathBuf>,
    /// 1-based line and column.
    pub position: Option<(usize, usize)>,
    pub kind: MapErrorKind,
}

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}:", file.display())?;
            if let Some((line, col)) = self.position {
                write!(f, "{line}:{col}:")?;
            }
            f.write_str(" ")?;
        } else if let Some((line, col)) = self.position {
            write!(f, "line {line}, column {col}: ")?;
        }
        write!(f, "{}", self.kind)
    }
}

impl MapError {
    pub(super) fn new(
        file: Option<&Path>,
        text: &str,
        span: Option<Range<usize>>,
        kind: MapErrorKind,
    ) -> Self {
        MapError {
            file: file.map(Path::to_path_buf),
            position: span.map(|s| line_col(text, s.start)),
            kind,
        }
    }
}

/// 1-based line and column (in characters) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = before[start..].chars().count() + 1;
    (line, col)
}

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
    waypoints: Option<Spanned<i64>>,
    mode: Option<Mode>,
    ranking: Option<Ranking>,
    ps: Option<Spanned<PsSettings>>,
    ga: Option<Spanned<GaSettings>>,
    pso: Option<Spanned<PsoSettings>>,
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

type Failure = (MapErrorKind, Option<Range<usize>>);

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

/// Parse and validate map text. On error, the kind and the byte span.
pub(super) fn parse(text: &str) -> Result<Map, Failure> {
    let raw: RawMap = toml::from_str(text)
        .map_err(|e| (MapErrorKind::Syntax(plain_message(e.message())), e.span()))?;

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

    let cell_of = |map: &Map, n: &Spanned<i64>| -> Result<Cell, Failure> {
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
            let v = *m.get_ref();
            if !(1..=MAX_WAYPOINTS as i64).contains(&v) {
                return Err((MapErrorKind::Waypoints(v), at(m)));
            }
            pl.waypoints = v as usize;
        }
        if let Some(mode) = p.mode {
            pl.mode = mode;
        }
        if let Some(r) = p.ranking {
            pl.ranking = r;
        }
        if let Some(s) = p.ps {
            s.get_ref()
                .validate()
                .map_err(|e| (MapErrorKind::Setting(format!("ps: {e}")), at(&s)))?;
            pl.ps = s.into_inner();
        }
        if let Some(s) = p.ga {
            s.get_ref()
                .validate()
                .map_err(|e| (MapErrorKind::Setting(format!("ga: {e}")), at(&s)))?;
            pl.ga = s.into_inner();
        }
        if let Some(s) = p.pso {
            s.get_ref()
                .validate()
                .map_err(|e| (MapErrorKind::Setting(format!("pso: {e}")), at(&s)))?;
            pl.pso = s.into_inner();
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
        let cells = |list: &[Spanned<i64>]| -> Result<Vec<Cell>, Failure> {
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
) -> Result<u32, Failure> {
    let x = *v.get_ref();
    if range.contains(&x) {
        Ok(x as u32)
    } else {
        Err((err(x), at(v)))
    }
}

/// The `[drive]` table, checked (docs/model.md, drives).
fn parse_drive(d: &Spanned<RawDrive>) -> Result<DriveSettings, Failure> {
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
fn parse_mover(map: &Map, m: &Spanned<RawMover>) -> Result<Mover, Failure> {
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
fn parse_grid(text: &str, grid: &Spanned<String>, map: &mut Map) -> Result<(), Failure> {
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

#[derive(Serialize)]
struct Tables<'a> {
    objective: &'a Weights,
    planner: &'a Planner,
    drive: DriveOut,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    events: Vec<EventOut>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    movers: Vec<MoverOut>,
}

#[derive(Serialize)]
struct DriveOut {
    speed: f64,
    replan: toml::Value,
    margin: f64,
    max_ticks: u32,
    event_ticks: u32,
}

#[derive(Serialize)]
struct MoverOut {
    cells: Vec<usize>,
    steps: Vec<[i32; 2]>,
    every: u32,
    first: u32,
    repeat: &'static str,
}

#[derive(Serialize)]
struct EventOut {
    step: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    tick: Option<u32>,
    #[serde(rename = "move", skip_serializing_if = "Option::is_none")]
    mv: Option<MoveOut>,
    #[serde(skip_serializing_if = "Option::is_none")]
    add: Option<Vec<usize>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    remove: Option<Vec<usize>>,
}

#[derive(Serialize)]
struct MoveOut {
    from: Vec<usize>,
    to: Vec<usize>,
}

/// The map as TOML, picture form, every setting written out.
pub(super) fn write(map: &Map) -> String {
    let quote = |s: &str| toml::Value::String(s.to_string()).to_string();
    let mut out = String::new();
    out.push_str(&format!("name = {}\n", quote(&map.name)));
    if !map.description.is_empty() {
        out.push_str(&format!("description = {}\n", quote(&map.description)));
    }
    out.push_str(&format!("width = {}\nheight = {}\n", map.width, map.height));
    out.push_str("grid = \"\"\"\n");
    out.push_str(&map.picture());
    out.push_str("\"\"\"\n\n");
    let numbers = |cells: &[Cell]| cells.iter().map(|c| map.number(*c)).collect::<Vec<_>>();
    let events = map
        .events
        .iter()
        .map(|e| {
            let mut out = EventOut {
                step: e.step,
                tick: e.tick,
                mv: None,
                add: None,
                remove: None,
            };
            match &e.change {
                Change::Move { from, to } => {
                    out.mv = Some(MoveOut {
                        from: numbers(from),
                        to: numbers(to),
                    })
                }
                Change::Add(c) => out.add = Some(numbers(c)),
                Change::Remove(c) => out.remove = Some(numbers(c)),
            }
            out
        })
        .collect();
    let d = &map.drive;
    let drive = DriveOut {
        speed: d.speed,
        replan: match d.replan {
            Replan::Ticks(n) => toml::Value::Integer(i64::from(n)),
            other => toml::Value::String(other.to_string()),
        },
        margin: d.margin,
        max_ticks: d.max_ticks,
        event_ticks: d.event_ticks,
    };
    // A mover whose block an edit has erased (a cell that is not an
    // obstacle) is gone from the map: it is not written, so that the file
    // loads.
    let movers = map
        .movers
        .iter()
        .filter(|m| m.cells.iter().all(|c| map.is_obstacle(*c)))
        .map(|m| MoverOut {
            cells: numbers(&m.cells),
            steps: m.steps.iter().map(|&(dx, dy)| [dx, dy]).collect(),
            every: m.every,
            first: m.first,
            repeat: m.repeat.name(),
        })
        .collect();
    let tables = Tables {
        objective: &map.objective,
        planner: &map.planner,
        drive,
        events,
        movers,
    };
    // Serializing plain structs of numbers, strings and lists cannot fail.
    out.push_str(&toml::to_string(&tables).unwrap_or_default());
    out
}

/// Write `contents` to `path` so that a reader sees the old file or the new
/// one, never a part: a temporary file with a random name, created
/// exclusively in the same folder (tempfile), flushed to disk, renamed over
/// the target, and the folder flushed.
///
/// A symbolic link is written through to its target. An existing file
/// keeps its permissions; a read-only one is refused. A path that names a
/// folder, or no file at all, is refused. On failure nothing at `path`
/// changes and no temporary file is left.
pub fn save_atomic(path: &Path, contents: &str) -> std::io::Result<()> {
    let target = resolve_links(path)?;
    let name = target.file_name().filter(|n| !n.is_empty());
    if name.is_none() || path.as_os_str().to_string_lossy().ends_with('/') {
        return Err(std::io::Error::other("the path names a folder, not a file"));
    }
    let existing = match std::fs::metadata(&target) {
        Ok(m) if m.is_dir() => {
            return Err(std::io::Error::other("the path names a folder, not a file"));
        }
        Ok(m) if m.permissions().readonly() => {
            return Err(std::io::Error::other(
                "the file is read-only; make it writable or save under another name",
            ));
        }
        Ok(m) => Some(m.permissions()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(e),
    };
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".evopath-").suffix(".tmp");
    // A new file gets the usual permissions (0666 less the umask), not the
    // private ones of a temporary file; an existing file's are copied below.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = existing.as_ref().map_or(0o666, |p| p.mode() & 0o7777);
        builder.permissions(std::fs::Permissions::from_mode(mode));
    }
    // The temporary file's own name means nothing to the user: say which
    // folder could not take a new file, and why.
    let mut tmp = builder.tempfile_in(&dir).map_err(|e| {
        let why = match e.kind() {
            std::io::ErrorKind::NotFound => "it does not exist".to_string(),
            std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
            _ => std::io::Error::from(e.kind()).to_string(),
        };
        std::io::Error::new(
            e.kind(),
            format!(
                "no new file can be made in the folder {}: {why}",
                dir.display()
            ),
        )
    })?;
    tmp.write_all(contents.as_bytes())?;
    if let Some(permissions) = existing {
        tmp.as_file().set_permissions(permissions)?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(&target).map_err(|e| e.error)?;
    // The rename is durable once the folder is flushed too (not every
    // platform can open a folder for that; the data is already on disk).
    if let Ok(d) = std::fs::File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Follow symbolic links from `path` to the file they name (which need not
/// exist yet); at most 40 links, as the kernel allows.
fn resolve_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)?;
                current = match current.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

/// The map as TOML written over `original`, the text of a map file: every
/// setting that `map` changes is written into it, and its comments, order
/// and layout stay where nothing changed. None when `original` does not
/// parse as a map or the merge would not read back as `map` (the caller
/// then writes the file anew).
pub(super) fn update(original: &str, map: &Map) -> Option<String> {
    let base = parse(original).ok()?;
    let mut doc: toml_edit::DocumentMut = original.parse().ok()?;
    let old: toml_edit::DocumentMut = write(&base).parse().ok()?;
    let new: toml_edit::DocumentMut = write(map).parse().ok()?;
    let list_form = doc.contains_key("obstacles");
    let moved =
        base.obstacles != map.obstacles || base.start != map.start || base.target != map.target;
    if list_form && moved {
        {
            let numbers: toml_edit::Array = map.obstacles().map(|c| map.number(c) as i64).collect();
            set_value(doc.as_table_mut(), "obstacles", numbers.into());
            set_value(
                doc.as_table_mut(),
                "start",
                (map.number(map.start) as i64).into(),
            );
            set_value(
                doc.as_table_mut(),
                "target",
                (map.number(map.target) as i64).into(),
            );
        }
    }
    merge(
        doc.as_table_mut(),
        old.as_table(),
        new.as_table(),
        list_form,
    );
    let text = doc.to_string();
    (parse(&text).ok()? == *map).then_some(text)
}

/// Write into `doc` each value of `new` that differs from `old`, and remove
/// what `old` has and `new` has not. Tables recurse; arrays of tables (the
/// events) are replaced whole when they differ.
fn merge(
    doc: &mut dyn toml_edit::TableLike,
    old: &dyn toml_edit::TableLike,
    new: &dyn toml_edit::TableLike,
    skip_grid: bool,
) {
    use toml_edit::Item;
    let same = |a: Option<&Item>, b: &Item| {
        a.is_some_and(|a| a.to_string().trim() == b.to_string().trim())
    };
    for (key, item) in new.iter() {
        if skip_grid && key == "grid" {
            continue;
        }
        match item {
            Item::Table(t) => {
                let empty = toml_edit::Table::new();
                let old_t = old.get(key).and_then(Item::as_table_like).unwrap_or(&empty);
                if doc.get(key).and_then(Item::as_table_like).is_none() {
                    let mut fresh = toml_edit::Table::new();
                    fresh.set_implicit(true);
                    doc.insert(key, Item::Table(fresh));
                }
                if let Some(d) = doc.get_mut(key).and_then(Item::as_table_like_mut) {
                    merge(d, old_t, t, false);
                }
            }
            Item::Value(v) => {
                if !same(old.get(key), item) {
                    set_value(doc, key, v.clone());
                }
            }
            Item::ArrayOfTables(_) => {
                if !same(old.get(key), item) {
                    match doc.get_mut(key) {
                        Some(d) => *d = item.clone(),
                        None => {
                            doc.insert(key, item.clone());
                        }
                    }
                }
            }
            Item::None => {}
        }
    }
    let gone: Vec<String> = old
        .iter()
        .filter(|(k, _)| new.get(k).is_none() && !(skip_grid && *k == "grid"))
        .map(|(k, _)| k.to_string())
        .collect();
    for k in gone {
        doc.remove(&k);
    }
}

/// Set `key` to `value`, keeping the comment and spacing around the value
/// that the file had there.
fn set_value(doc: &mut dyn toml_edit::TableLike, key: &str, mut value: toml_edit::Value) {
    let decor = doc
        .get(key)
        .and_then(toml_edit::Item::as_value)
        .map(|v| v.decor().clone());
    match decor {
        Some(d) => *value.decor_mut() = d,
        None => value.decor_mut().clear(),
    }
    // Replacing the item in place keeps the key, and with it the comments
    // and blank lines above it.
    match doc.get_mut(key) {
        Some(item) => *item = toml_edit::Item::Value(value),
        None => {
            doc.insert(key, toml_edit::Item::Value(value));
        }
    }
}

/// Where a setting lives in a map file: `alpha` (an `[objective]` key),
/// `waypoints` (a `[planner]` key), `ps.restarts` / `ga.population` /
/// `pso.swarm` (a solver's table), or a full path such as
/// `objective.gamma` or `planner.ga.bits`. The keys are looked up in `doc`,
/// the map written out with every setting, so they are the serde types' own;
/// an unknown last name is left for the map reader to refuse by name.
fn setting_path<'k>(
    doc: &toml_edit::DocumentMut,
    key: &'k str,
) -> Result<Vec<&'k str>, MapErrorKind> {
    use toml_edit::Item;
    let unknown = || MapErrorKind::UnknownSetting(key.to_string());
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(unknown());
    }
    let table = |path: &[&str]| {
        path.iter()
            .try_fold(doc.as_item(), |item, name| item.get(name))
            .is_some_and(Item::is_table_like)
    };
    let value_in = |t: &str, name: &str| {
        doc.get(t)
            .and_then(|t| t.get(name))
            .is_some_and(Item::is_value)
    };
    let path: Vec<&str> = match parts.as_slice() {
        [name] if value_in("objective", name) => vec!["objective", name],
        [name] if value_in("planner", name) => vec!["planner", name],
        [name] if value_in("drive", name) => vec!["drive", name],
        ["objective" | "planner" | "drive", _, ..] => parts,
        [first, _, ..] if table(&["planner", first]) => {
            std::iter::once("planner").chain(parts).collect()
        }
        _ => return Err(unknown()),
    };
    if !table(&path[..path.len() - 1]) {
        return Err(unknown());
    }
    Ok(path)
}

/// `map` with one setting changed, read and checked exactly as a map file's
/// (the same types, ranges and messages). `value` is a TOML value (`20`,
/// `0.5`, `true`, `"gray"`); a bare word is taken as a string.
pub(super) fn with_setting(map: &Map, key: &str, value: &str) -> Result<Map, MapErrorKind> {
    let value: toml_edit::Value = value
        .trim()
        .parse()
        .unwrap_or_else(|_| toml_edit::Value::from(value.trim()));
    let mut doc: toml_edit::DocumentMut = write(map)
        .parse()
        .map_err(|e: toml_edit::TomlError| MapErrorKind::Syntax(e.message().to_string()))?;
    let path = setting_path(&doc, key)?;
    let (last, tables) = path
        .split_last()
        .ok_or(MapErrorKind::UnknownSetting(key.into()))?;
    let table = tables
        .iter()
        .try_fold(doc.as_item_mut(), |item, name| item.get_mut(name))
        .and_then(toml_edit::Item::as_table_like_mut)
        .ok_or(MapErrorKind::UnknownSetting(key.into()))?;
    table.insert(last, toml_edit::Item::Value(value));
    parse(&doc.to_string()).map_err(|(kind, _)| kind)
}

/// The value of a setting as the map file writes it (None for a key that
/// names no setting).
pub(super) fn setting(map: &Map, key: &str) -> Option<String> {
    let doc: toml_edit::DocumentMut = write(map).parse().ok()?;
    let path = setting_path(&doc, key).ok()?;
    let item = path
        .iter()
        .try_fold(doc.as_item(), |item, name| item.get(name))?;
    Some(item.as_value()?.to_string().trim().to_string())
}
