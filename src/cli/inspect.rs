//! `eval`, `optimum` and `show`: look at one map and one path.

use clap::Args;

use evopath_engine::geometry::Point;
use evopath_engine::map::{MAX_WAYPOINTS, Map, Mode};
use evopath_engine::objective::{Breakdown, Evaluator, Segments};
use evopath_engine::optimum;

use super::output::{escape_display, out, outln};
use super::{CliResult, Failure, Limit, MapArg, ModeArg, SmoothnessArg, load_map, print_json};

#[derive(Args, Debug)]
pub struct EvalArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// The m waypoints as "x,y x,y ...": start and target come from the map.
    #[arg(long, allow_hyphen_values = true)]
    pub points: String,
    /// Decode the points snapped to cell centres or as given (default: the map's mode).
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Smoothness term (default: the map's).
    #[arg(long, value_enum)]
    pub smoothness: Option<SmoothnessArg>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct OptimumArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// Number of intermediate waypoints m (default: the map's).
    #[arg(long)]
    pub waypoints: Option<usize>,
    /// Smoothness term (default: the map's); turn works on maps up to 256 cells.
    #[arg(long, value_enum)]
    pub smoothness: Option<SmoothnessArg>,
    /// Mode (default: the map's); the exact optimum is defined in cell
    /// mode only, and continuous mode is refused with a message saying so.
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct ShowArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// Show the paper's cell numbers on free cells.
    #[arg(long)]
    pub numbers: bool,
}

/// Parse "x,y x,y ..." into points, checking each is a finite point on the map.
pub fn parse_points(text: &str, map: &Map) -> Result<Vec<Point>, Failure> {
    let mut out = Vec::new();
    for (i, item) in text.split_whitespace().enumerate() {
        let bad = || {
            Failure::input(format!(
                "--points: item {} {item:?} is not \"x,y\" with two numbers",
                i + 1
            ))
        };
        let (x, y) = item.split_once(',').ok_or_else(bad)?;
        let x: f64 = x.trim().parse().map_err(|_| bad())?;
        let y: f64 = y.trim().parse().map_err(|_| bad())?;
        if !x.is_finite() || !y.is_finite() {
            return Err(Failure::input(format!(
                "--points: item {} {item:?} is not a finite point",
                i + 1
            )));
        }
        let (w, h) = (map.width() as f64, map.height() as f64);
        if !(0.0..=w).contains(&x) || !(0.0..=h).contains(&y) {
            return Err(Failure::input(format!(
                "--points: item {} ({x},{y}) is off the map, which spans 0..{w} x 0..{h}",
                i + 1
            )));
        }
        out.push(Point::new(x, y));
    }
    if out.is_empty() || out.len() > MAX_WAYPOINTS {
        return Err(Failure::input(format!(
            "--points: give 1..={MAX_WAYPOINTS} waypoints, got {}",
            out.len()
        )));
    }
    Ok(out)
}

pub fn eval(args: &EvalArgs) -> CliResult {
    let mut map = load_map(args.map.spec())?;
    if let Some(m) = args.mode {
        map.planner.mode = m.into();
    }
    if let Some(s) = args.smoothness {
        map.objective.smoothness = s.into();
    }
    let points = parse_points(&args.points, &map)?;
    map.planner.waypoints = points.len();
    let z: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
    let b = Evaluator::new(&map).breakdown(&z);
    if args.json {
        print_json(&b)
    } else {
        out!("{}", describe(&map, &b));
        Ok(())
    }
}

pub fn optimum(args: &OptimumArgs, limit: &Limit) -> CliResult {
    let mut map = load_map(args.map.spec())?;
    if let Some(m) = args.waypoints {
        if !(1..=MAX_WAYPOINTS).contains(&m) {
            return Err(Failure::input(format!(
                "--waypoints must be 1..={MAX_WAYPOINTS}, got {m}"
            )));
        }
        map.planner.waypoints = m;
    }
    if let Some(s) = args.smoothness {
        map.objective.smoothness = s.into();
    }
    if let Some(m) = args.mode {
        map.planner.mode = m.into();
    }
    optimum::defined_for(&map).map_err(|e| Failure::input(e.to_string()))?;
    let progress = super::progress::StatusBar::start("exact optimum", None);
    let found = optimum::exact_with(&map, Segments::of(&map), &limit.config(None)).map_err(
        |e| match e {
            optimum::OptimumError::TimeLimit => Failure {
                message: limit.reached("the exact optimum"),
                code: 1,
            },
            e => Failure::input(e.to_string()),
        },
    )?;
    drop(progress);
    match (found, args.json) {
        (Some(opt), true) => print_json(&opt.breakdown),
        (Some(opt), false) => {
            outln!(
                "exact optimum of {} with m = {} waypoints:",
                escape_display(&map.name),
                map.planner.waypoints
            );
            out!("{}", describe(&map, &opt.breakdown));
            Ok(())
        }
        (None, true) => print_json(&serde_json::json!({
            "feasible": false,
            "message": format!("no feasible path from start to target with {} waypoints", map.planner.waypoints),
        })),
        (None, false) => {
            outln!(
                "no feasible path from start to target with {} waypoints",
                map.planner.waypoints
            );
            Ok(())
        }
    }
}

pub fn show(args: &ShowArgs) -> CliResult {
    let map = load_map(args.map.spec())?;
    outln!(
        "{} ({} x {}), start {}, target {}",
        escape_display(&map.name),
        map.width(),
        map.height(),
        map.number(map.start),
        map.number(map.target)
    );
    if args.numbers {
        out!("{}", map.numbered_picture());
    } else {
        out!("{}", map.picture());
    }
    if !map.description.is_empty() {
        outln!("{}", escape_display(&map.description));
    }
    if !map.events.is_empty() || !map.movers.is_empty() {
        for line in evopath_engine::drive::describe(&map) {
            outln!("{line}");
        }
    }
    Ok(())
}

/// A readable block of a path's breakdown.
pub fn describe(map: &Map, b: &Breakdown) -> String {
    let pts: Vec<String> = b
        .points
        .iter()
        .map(|p| format!("({},{})", fmt_num(p.x), fmt_num(p.y)))
        .collect();
    let mut out = String::new();
    out.push_str(&format!("  objective   {:.6}\n", b.objective));
    out.push_str(&format!("  length      {:.6}\n", b.length));
    out.push_str(&format!(
        "  smoothness  {:.6} ({})\n",
        b.smoothness, map.objective.smoothness
    ));
    out.push_str(&format!("  safety      {:.6}\n", b.safety));
    let clearance = if b.clearance.is_finite() {
        format!("{:.6}", b.clearance)
    } else {
        "none (no obstacles)".into()
    };
    out.push_str(&format!("  clearance   {clearance}\n"));
    out.push_str(&format!(
        "  feasible    {}\n",
        if b.feasible {
            "yes"
        } else {
            "no (penalty added)"
        }
    ));
    out.push_str(&format!("  points      {}\n", pts.join(" ")));
    if let (Some(cells), Mode::Cell) = (&b.cells, map.planner.mode) {
        let cells: Vec<String> = cells.iter().map(|c| c.to_string()).collect();
        out.push_str(&format!("  cells       {}\n", cells.join(" ")));
    }
    out
}

fn fmt_num(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}
