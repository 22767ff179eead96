//! Reading the drive's tables of a map file: `[drive]` and `[[movers]]`
//! (docs/model.md, drives), checked in time proportional to the file: a
//! cell's owner is looked up in a table of the map's cells, not in the
//! movers before it. Also the spanned numbers `read.rs` shares.

use std::ops::Range;

use serde::Deserialize;
use serde::de::Deserializer;
use toml::Spanned;

use super::{MapErrorKind, Refusal};
use crate::map::{Cell, DriveSettings, MAX_SIDE, MAX_SPEED, MAX_TICKS, Map, Mover, Repeat, Replan};
use crate::text;

/// A number that TOML may write as an integer or a float.
#[derive(Clone, Copy, Debug)]
pub(super) struct Number(pub(super) f64);

impl<'de> Deserialize<'de> for Number {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        f64::deserialize(d).map(Number)
    }
}

pub(super) type SNum = Option<Spanned<Number>>;

/// Where a value is in the text.
pub(super) fn at<T>(s: &Spanned<T>) -> Option<Range<usize>> {
    Some(s.span())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDrive {
    speed: SNum,
    replan: Option<Spanned<toml::Value>>,
    margin: SNum,
    max_ticks: Option<Spanned<i64>>,
    event_ticks: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMover {
    cells: Spanned<Vec<Spanned<i64>>>,
    steps: Spanned<Vec<Spanned<Vec<i64>>>>,
    every: Option<Spanned<i64>>,
    first: Option<Spanned<i64>>,
    repeat: Option<Spanned<String>>,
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
pub(super) fn parse_drive(d: &Spanned<RawDrive>) -> Result<DriveSettings, Refusal> {
    let raw = d.get_ref();
    let mut out = DriveSettings::default();
    let bad = |msg: String| MapErrorKind::Drive(msg);
    if let Some(v) = &raw.speed {
        let x = v.get_ref().0;
        if !(x > 0.0 && x <= MAX_SPEED) {
            return Err((
                bad(format!(
                    "speed must be a number of cells per tick above 0 and at most {MAX_SPEED:e}, got {}",
                    text::number(x)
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
                    "margin must be a fraction >= 0 (0.05 is 5%), got {}",
                    text::number(x)
                )),
                at(v),
            ));
        }
        out.margin = x;
    }
    if let Some(v) = &raw.replan {
        let replan = match v.get_ref() {
            toml::Value::Integer(n) => Replan::every_ticks(*n),
            toml::Value::String(w) if w == "blocked" => Some(Replan::Blocked),
            toml::Value::String(w) if w == "every" => Some(Replan::Every),
            _ => None,
        };
        out.replan = replan.ok_or_else(|| {
            (
                bad(Replan::refusal(&super::solvers::shown(v.get_ref()))),
                at(v),
            )
        })?;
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

/// Every `[[movers]]` entry, checked against the map's obstacles and the
/// movers before it, in order (the first thing wrong is reported).
pub(super) fn parse_movers(map: &Map, raw: &[Spanned<RawMover>]) -> Result<Vec<Mover>, Refusal> {
    // The mover (1-based) that owns each cell of the map, 0 for none.
    let mut owner = vec![0u32; map.cells()];
    let mut movers = Vec::with_capacity(raw.len());
    for (i, m) in raw.iter().enumerate() {
        let index = u32::try_from(i + 1).unwrap_or(u32::MAX);
        movers.push(parse_mover(map, &mut owner, index, m)?);
    }
    Ok(movers)
}

/// The cells of one mover, each an obstacle owned by no other mover.
fn mover_cells(
    map: &Map,
    owner: &mut [u32],
    index: u32,
    list: &Spanned<Vec<Spanned<i64>>>,
) -> Result<Vec<Cell>, Refusal> {
    let bad = |msg: String| MapErrorKind::Mover(msg);
    if list.get_ref().is_empty() {
        return Err((
            bad("cells must list at least one obstacle cell".into()),
            at(list),
        ));
    }
    let mut cells = Vec::with_capacity(list.get_ref().len());
    for n in list.get_ref() {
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
        let slot = &mut owner[cell.row * map.width() + cell.col];
        match *slot {
            0 => *slot = index,
            o if o == index => return Err((bad(format!("cell {v} is listed twice")), at(n))),
            _ => {
                return Err((
                    bad(format!("cell {v} already belongs to an earlier mover")),
                    at(n),
                ));
            }
        }
        cells.push(cell);
    }
    Ok(cells)
}

/// The offsets of one mover, each at most [`MAX_SIDE`] cells each way.
fn mover_steps(list: &Spanned<Vec<Spanned<Vec<i64>>>>) -> Result<Vec<(i32, i32)>, Refusal> {
    let bad = |msg: String| MapErrorKind::Mover(msg);
    if list.get_ref().is_empty() {
        return Err((
            bad("steps must list at least one offset [dx, dy]".into()),
            at(list),
        ));
    }
    let limit = MAX_SIDE as u64;
    let mut steps = Vec::with_capacity(list.get_ref().len());
    for s in list.get_ref() {
        match s.get_ref().as_slice() {
            // `unsigned_abs`: i64::MIN has no i64 absolute value.
            [dx, dy] if dx.unsigned_abs() <= limit && dy.unsigned_abs() <= limit => {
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
    Ok(steps)
}

/// One `[[movers]]` entry (docs/model.md, drives).
fn parse_mover(
    map: &Map,
    owner: &mut [u32],
    index: u32,
    m: &Spanned<RawMover>,
) -> Result<Mover, Refusal> {
    let raw = m.get_ref();
    let bad = |msg: String| MapErrorKind::Mover(msg);
    let cells = mover_cells(map, owner, index, &raw.cells)?;
    let steps = mover_steps(&raw.steps)?;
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
                        "repeat must be \"once\", \"loop\" or \"bounce\", got \"{}\"",
                        text::echo(other)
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
