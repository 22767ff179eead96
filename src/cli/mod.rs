//! The command line: subcommands for scripts and reproducible numbers.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use evopath::map::{Map, Mode, Smoothness};
use evopath::objective::Ranking;

pub mod experiments;
pub mod import;
pub mod inspect;

/// Mobile robot path planning with pattern search, a genetic algorithm and
/// particle swarm optimization (Fetanat, Haghzad, Bagheri Shouraki).
///
/// With no subcommand, opens the interactive view on the built-in initial
/// environment (or on --map).
#[derive(Parser, Debug)]
#[command(name = "evopath", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Map to open: a TOML file or a built-in name (initial, modified, ztype).
    #[arg(long, global = false)]
    pub map: Option<String>,
    /// Draw paths with ASCII characters, for fonts without Braille.
    #[arg(long)]
    pub ascii: bool,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Evaluate one path: the objective and its terms (eq. 1-5).
    Eval(inspect::EvalArgs),
    /// The exact optimum in cell mode (ground truth for the solvers).
    Optimum(inspect::OptimumArgs),
    /// Print the map as a picture.
    Show(inspect::ShowArgs),
    /// Plan a path with one solver or all three.
    Run(experiments::RunArgs),
    /// Every solver over many seeds against the exact optimum (Table 2).
    Compare(experiments::CompareArgs),
    /// Replan through the map's events, warm-started (Table 1).
    Scenario(experiments::ScenarioArgs),
    /// Convert a Moving AI benchmark map (.map, optionally a .scen problem) to TOML.
    Import(import::ImportArgs),
    /// Open the interactive view (the default with no subcommand).
    Tui(TuiArgs),
}

/// Arguments of `evopath tui`.
#[derive(Args, Debug, Clone)]
pub struct TuiArgs {
    #[command(flatten)]
    pub map: MapArg,
    /// Draw paths with ASCII characters, for fonts without Braille.
    #[arg(long)]
    pub ascii: bool,
}

/// The map argument shared by every subcommand.
#[derive(Args, Debug, Clone)]
pub struct MapArg {
    /// A TOML map file, or a built-in map: initial, modified, ztype.
    #[arg(long, default_value = "initial")]
    pub map: String,
}

/// Settings that override the map's own, shared by the planning commands.
#[derive(Args, Debug, Clone, Default)]
pub struct Overrides {
    /// Number of intermediate waypoints m (1..=16).
    #[arg(long)]
    pub waypoints: Option<usize>,
    /// How waypoints decode: snapped to cell centres, or continuous.
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Smoothness term: heading (eq. 5, the paper) or turn.
    #[arg(long, value_enum)]
    pub smoothness: Option<SmoothnessArg>,
    /// Rank candidates by the plain objective, as the paper prints it.
    #[arg(long)]
    pub literal: bool,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeArg {
    Cell,
    Continuous,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SmoothnessArg {
    Heading,
    Turn,
}

impl From<ModeArg> for Mode {
    fn from(m: ModeArg) -> Mode {
        match m {
            ModeArg::Cell => Mode::Cell,
            ModeArg::Continuous => Mode::Continuous,
        }
    }
}

impl From<SmoothnessArg> for Smoothness {
    fn from(s: SmoothnessArg) -> Smoothness {
        match s {
            SmoothnessArg::Heading => Smoothness::Heading,
            SmoothnessArg::Turn => Smoothness::Turn,
        }
    }
}

/// A failed command: one line for the user and the exit code.
#[derive(Debug)]
pub struct Failure {
    pub message: String,
    pub code: i32,
}

impl Failure {
    /// Bad input (a broken map, an impossible setting): exit code 2.
    pub fn input(message: impl Into<String>) -> Self {
        Failure {
            message: message.into(),
            code: 2,
        }
    }
}

pub type CliResult = Result<(), Failure>;

/// Load `--map` (a built-in name or a file).
pub fn load_map(spec: &str) -> Result<Map, Failure> {
    Map::load_or_builtin(spec).map_err(|e| {
        let hint = if !spec.contains(['/', '.'])
            && e.file.as_deref() == Some(std::path::Path::new(spec))
        {
            " (built-in maps: initial, modified, ztype)"
        } else {
            ""
        };
        Failure::input(format!("{e}{hint}"))
    })
}

/// Load `--map` and apply the overrides, checking them.
pub fn load_map_with(spec: &str, o: &Overrides) -> Result<Map, Failure> {
    let mut map = load_map(spec)?;
    apply_overrides(&mut map, o)?;
    Ok(map)
}

pub fn apply_overrides(map: &mut Map, o: &Overrides) -> CliResult {
    if let Some(m) = o.waypoints {
        if !(1..=evopath::map::MAX_WAYPOINTS).contains(&m) {
            return Err(Failure::input(format!(
                "--waypoints must be 1..={}, got {m}",
                evopath::map::MAX_WAYPOINTS
            )));
        }
        map.planner.waypoints = m;
    }
    if let Some(mode) = o.mode {
        map.planner.mode = mode.into();
    }
    if let Some(s) = o.smoothness {
        map.objective.smoothness = s.into();
    }
    if o.literal {
        map.planner.ranking = Ranking::Literal;
    }
    Ok(())
}

/// Print a value as one line of JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> CliResult {
    let text = serde_json::to_string(value)
        .map_err(|e| Failure::input(format!("cannot write JSON: {e}")))?;
    println!("{text}");
    Ok(())
}

/// Where a map came from, for output.
pub fn map_label(spec: &str) -> String {
    if Map::builtin(spec).is_some() {
        spec.to_string()
    } else {
        PathBuf::from(spec).display().to_string()
    }
}
