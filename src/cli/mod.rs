//! The command line: subcommands for scripts and reproducible numbers.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use evopath_engine::map::{Map, Mode, Smoothness};
use evopath_engine::solver::Ranking;

pub mod animate;
pub mod drive;
pub mod experiments;
pub mod import;
pub mod inspect;
pub mod movingai;
pub mod output;
pub mod plot;
pub mod progress;
pub mod report;
pub mod suite;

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
    /// Map to open: a TOML file or a built-in name (initial, modified, ztype, patrol, gates).
    #[arg(long, global = false, value_name = "MAP")]
    pub map: Option<String>,
    /// Draw paths with ASCII characters, for fonts without Braille.
    #[arg(long)]
    pub ascii: bool,
    /// With a Moving AI .map as --map: the problem (1-based) of the .scen
    /// file beside it that sets start and target [default: 1].
    #[arg(long, value_name = "N")]
    pub problem: Option<usize>,
    /// Record the interactive view to an asciicast v2 file (asciinema).
    #[arg(long, value_name = "FILE.cast")]
    pub record: Option<PathBuf>,
    /// Most seconds a command may plan for (0: no limit). A solver run cut
    /// by it keeps its best so far and says `time-limit` as its stop reason.
    #[arg(long, global = true, value_name = "SECONDS", default_value_t = DEFAULT_TIME_LIMIT)]
    pub time_limit: f64,
}

/// The default of `--time-limit`, in seconds.
pub const DEFAULT_TIME_LIMIT: f64 = 60.0;

/// The longest `--time-limit` (about 11.5 days).
const MAX_TIME_LIMIT: f64 = 1e6;

impl Cli {
    /// Check what clap cannot and fold the top-level `--map` into the
    /// subcommand's, so that `evopath --map ztype show` shows ztype.
    pub fn resolve(&mut self) -> Result<(), Failure> {
        let t = self.time_limit;
        if !(t.is_finite() && (0.0..=MAX_TIME_LIMIT).contains(&t)) {
            return Err(Failure::input(format!(
                "--time-limit must be a number of seconds in 0..={MAX_TIME_LIMIT} (0: no limit), got {}",
                evopath_engine::text::number(t)
            )));
        }
        if self.record.is_some() && !matches!(self.command, None | Some(Command::Tui(_))) {
            return Err(Failure::input(
                "--record applies only to the interactive view (evopath --record FILE.cast)",
            ));
        }
        if self.problem.is_some() && !matches!(self.command, None | Some(Command::Tui(_))) {
            return Err(Failure::input(
                "--problem before a subcommand applies only to the interactive view (evopath --map X.map --problem N)",
            ));
        }
        let Some(global) = self.map.clone() else {
            return Ok(());
        };
        let slot = match &mut self.command {
            None => return Ok(()),
            Some(Command::Eval(a)) => &mut a.map,
            Some(Command::Optimum(a)) => &mut a.map,
            Some(Command::Show(a)) => &mut a.map,
            Some(Command::Run(a)) => &mut a.map,
            Some(Command::Compare(a)) => &mut a.map,
            Some(Command::Scenario(a)) => &mut a.map,
            Some(Command::Drive(a)) => &mut a.map,
            Some(Command::Plot(a)) => &mut a.map,
            Some(Command::Animate(a)) => &mut a.map,
            Some(Command::Tui(a)) => &mut a.map,
            Some(Command::Report(_)) => {
                return Err(Failure::input(
                    "--map does not apply to report, which runs the paper's three maps",
                ));
            }
            Some(Command::Suite(_)) => {
                return Err(Failure::input(
                    "--map does not apply to suite, which generates its maps (or reads --movingai DIR)",
                ));
            }
            Some(Command::Import(_)) => {
                return Err(Failure::input(
                    "--map does not apply to import, which reads the .map file it is given",
                ));
            }
        };
        match &slot.map {
            Some(own) if *own != global => Err(Failure::input(format!(
                "--map is given twice ({global} before the subcommand, {own} after it): give it once"
            ))),
            _ => {
                slot.map = Some(global);
                Ok(())
            }
        }
    }

    /// When planning must stop, from now.
    pub fn limit(&self) -> Limit {
        Limit::seconds(self.time_limit)
    }
}

/// The command's time budget: `--time-limit` from the start of the command.
#[derive(Clone, Copy, Debug)]
pub struct Limit {
    pub seconds: f64,
    pub deadline: Option<std::time::Instant>,
}

impl Limit {
    pub fn seconds(seconds: f64) -> Limit {
        Limit {
            seconds,
            deadline: (seconds > 0.0)
                .then(|| std::time::Instant::now() + std::time::Duration::from_secs_f64(seconds)),
        }
    }

    /// The run configuration of a command: this deadline, and a step of
    /// `bar` after each run of a study.
    pub fn config(&self, bar: Option<&progress::StatusBar>) -> evopath_engine::solver::RunConfig {
        evopath_engine::solver::RunConfig {
            deadline: self.deadline,
            progress: bar.map(progress::StatusBar::hook),
            ..Default::default()
        }
    }

    /// What to tell the user when the limit cut something short.
    pub fn reached(&self, what: &str) -> String {
        format!(
            "{what} did not finish within the time limit of {} s (raise it with --time-limit)",
            self.seconds
        )
    }
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Evaluate one path: the objective and its terms (eq. 1-5).
    #[command(allow_negative_numbers = true)]
    Eval(inspect::EvalArgs),
    /// The exact optimum in cell mode (ground truth for the solvers).
    #[command(allow_negative_numbers = true)]
    Optimum(inspect::OptimumArgs),
    /// Print the map as a picture.
    Show(inspect::ShowArgs),
    /// Plan a path with one solver or all three.
    #[command(allow_negative_numbers = true)]
    Run(experiments::RunArgs),
    /// Every solver over many seeds against the exact optimum (Table 2).
    #[command(allow_negative_numbers = true)]
    Compare(experiments::CompareArgs),
    /// Replan through the map's events, warm-started (Table 1).
    #[command(allow_negative_numbers = true)]
    Scenario(experiments::ScenarioArgs),
    /// Drive a robot along each planner's plan while obstacles move,
    /// replanning from where it is (ticks; the dynamic environment).
    #[command(allow_negative_numbers = true)]
    Drive(drive::DriveArgs),
    /// Draw a map with its paths as an SVG figure.
    #[command(allow_negative_numbers = true)]
    Plot(plot::PlotArgs),
    /// A drive or a search as an animated GIF, for slides.
    #[command(allow_negative_numbers = true)]
    Animate(animate::AnimateArgs),
    /// The paper's experiments as a README with its figures (SVG, and GIF
    /// animations with --animations).
    Report(report::ReportArgs),
    /// Generated maps with their exact optima (or references), every solver
    /// over seeds; or the Moving AI benchmark's problems (--movingai DIR).
    #[command(allow_negative_numbers = true)]
    Suite(suite::SuiteArgs),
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
    /// With a Moving AI .map as --map: the problem (1-based) of the .scen
    /// file beside it that sets start and target [default: 1].
    #[arg(long, value_name = "N")]
    pub problem: Option<usize>,
    /// Record the session to an asciicast v2 file (asciinema).
    #[arg(long, value_name = "FILE.cast")]
    pub record: Option<PathBuf>,
}

/// The map argument shared by every subcommand.
#[derive(Args, Debug, Clone, Default)]
pub struct MapArg {
    /// A TOML map file, or a built-in map: initial, modified, ztype, patrol, gates
    /// [default: initial].
    #[arg(long, value_name = "MAP")]
    pub map: Option<String>,
}

impl MapArg {
    /// The map to load: the one given, or the built-in initial map.
    pub fn spec(&self) -> &str {
        self.map.as_deref().unwrap_or("initial")
    }
}

/// `--waypoints`: a count, or `auto`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Waypoints {
    Count(usize),
    Auto,
}

fn parse_waypoints(s: &str) -> Result<Waypoints, Failure> {
    let max = evopath_engine::map::MAX_WAYPOINTS;
    if s == "auto" {
        return Ok(Waypoints::Auto);
    }
    match s.parse::<usize>() {
        Ok(m) if (1..=max).contains(&m) => Ok(Waypoints::Count(m)),
        _ => Err(Failure::input(format!(
            "--waypoints must be a whole number in 1..={max} or auto, got {:?}",
            evopath_engine::text::echo(s)
        ))),
    }
}

/// Settings that override the map's own, shared by the planning commands.
#[derive(Args, Debug, Clone, Default)]
pub struct Overrides {
    /// Number of intermediate waypoints m (1..=2048), or `auto`: the
    /// turning points of the map's any-angle path plus a slack of 2.
    #[arg(long, value_name = "N|auto")]
    pub waypoints: Option<String>,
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
        let benchmark = std::path::Path::new(spec)
            .extension()
            .is_some_and(|x| x == "map");
        let hint = if benchmark {
            " (a Moving AI benchmark map? `evopath import` converts it into an evopath map)"
        } else if !spec.contains(['/', '.'])
            && e.file.as_deref() == Some(std::path::Path::new(spec))
        {
            " (built-in maps: initial, modified, ztype, patrol, gates)"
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
    match o.waypoints.as_deref().map(parse_waypoints).transpose()? {
        Some(Waypoints::Auto) => map.planner.waypoints_auto = true,
        Some(Waypoints::Count(m)) => {
            map.planner.waypoints = m;
            map.planner.waypoints_auto = false;
        }
        None => {}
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
    output::emit_json(&text)
}

/// Where a map came from, for output.
pub fn map_label(spec: &str) -> String {
    if Map::builtin(spec).is_some() {
        spec.to_string()
    } else {
        PathBuf::from(spec).display().to_string()
    }
}
