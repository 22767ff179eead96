//! Writing a map file: the picture form with every setting written out.

use serde::Serialize;

use crate::map::{Cell, Change, Map, Planner, Replan, Weights};

#[derive(Serialize)]
struct Tables<'a> {
    objective: &'a Weights,
    planner: PlannerOut<'a>,
    drive: DriveOut,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    events: Vec<EventOut>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    movers: Vec<MoverOut>,
}

/// The planner as the file has it: `waypoints` a number or "auto".
#[derive(Serialize)]
struct PlannerOut<'a> {
    waypoints: toml::Value,
    mode: crate::map::Mode,
    ranking: crate::solver::Ranking,
    ps: &'a crate::solver::PsSettings,
    ga: &'a crate::solver::GaSettings,
    pso: &'a crate::solver::PsoSettings,
}

impl<'a> PlannerOut<'a> {
    fn of(p: &'a Planner) -> Self {
        PlannerOut {
            waypoints: if p.waypoints_auto {
                toml::Value::String("auto".into())
            } else {
                toml::Value::Integer(p.waypoints as i64)
            },
            mode: p.mode,
            ranking: p.ranking,
            ps: &p.ps,
            ga: &p.ga,
            pso: &p.pso,
        }
    }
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
pub(in crate::map) fn write(map: &Map) -> String {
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
        planner: PlannerOut::of(&map.planner),
        drive,
        events,
        movers,
    };
    // Serializing plain structs of numbers, strings and lists cannot fail.
    out.push_str(&toml::to_string(&tables).unwrap_or_default());
    out
}
