//! `suite --movingai DIR`: the Moving AI benchmark's problems, every solver
//! over seeds and both references on each (`evopath_engine::suite::movingai`),
//! optionally a sample of them or one shard of the run; and `suite --merge`,
//! which joins the shards' JSON into the report of the whole run.
//!
//! The maps are read as `import` reads them (`benchmark::read_map`,
//! `benchmark::read_scen`, `benchmark::apply`), so a runner's map is an imported
//! map with every default the importer gives it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use evopath_engine::map::movingai::BenchmarkProblem;
use evopath_engine::suite::movingai::{
    self as bench, BenchmarkError, BenchmarkMap, BenchmarkReport, BenchmarkRun, MethodSummary,
    Shard,
};

use super::experiments::Planners;
use super::output::{note, out, outln};
use super::progress::StatusBar;
use super::suite::SuiteArgs;
use super::{CliResult, Failure, Limit, print_json};
use evopath::benchmark;

/// `suite --movingai DIR`.
pub fn run(dir: &Path, args: &SuiteArgs, limit: &Limit) -> CliResult {
    if args.sample == Some(0) {
        return Err(Failure::input(
            "--sample must be at least 1 (problems a map); leave it out for every problem",
        ));
    }
    let shard = args
        .shard
        .as_deref()
        .map(str::parse::<Shard>)
        .transpose()
        .map_err(|e| Failure::input(format!("--shard: {e}")))?;
    let mut maps = read_folder(dir)?;
    for m in &mut maps {
        args.solvers.apply(&mut m.map)?;
    }
    let planners = Planners::of(&args.algo);
    let mut settings: Vec<String> = Vec::new();
    if args.solvers.plain {
        settings.push("--plain".into());
    }
    settings.extend(args.solvers.set.iter().map(|s| format!("--set {s}")));
    let selected = bench::select(&maps, args.sample).len();
    let mine = (0..selected)
        .filter(|&n| shard.is_none_or(|s| s.holds(n)))
        .count();
    let progress = StatusBar::start("benchmark", Some(mine as u64));
    let spec = BenchmarkRun {
        algorithms: &planners.algorithms,
        seeds: args.seeds,
        sample: args.sample,
        shard,
        settings,
        config: limit.config(Some(&progress)),
    };
    let report = bench::run(&maps, &spec).map_err(|e| match e {
        BenchmarkError::OutOfTime(t) => Failure {
            message: format!("{}: {t}", limit.reached("the benchmark")),
            code: 1,
        },
        e @ BenchmarkError::Problem { .. } => Failure::input(e.to_string()),
    })?;
    drop(progress);
    show(&report, args)
}

/// `suite --merge FILES...`.
pub fn merge(args: &SuiteArgs) -> CliResult {
    let mut parts = Vec::with_capacity(args.merge.len());
    for path in &args.merge {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::input(format!("{}: cannot read: {e}", path.display())))?;
        let not_ours = |why: String| {
            Failure::input(format!(
                "{}: not the --json output of `evopath suite --movingai`: {why}",
                path.display()
            ))
        };
        let report: BenchmarkReport =
            serde_json::from_str(&text).map_err(|e| not_ours(e.to_string()))?;
        if report.benchmark != "movingai" {
            return Err(not_ours(format!("its benchmark is {:?}", report.benchmark)));
        }
        parts.push((path.display().to_string(), report));
    }
    let merged = bench::merge(parts).map_err(Failure::input)?;
    show(&merged, args)
}

/// The file name of a scenario's map field (`maps/dao/arena.map` ->
/// `arena.map`).
fn file_name(path: &str) -> &str {
    path.rsplit(['/', '\\']).next().unwrap_or(path)
}

/// The scenario files of a folder, each with its problems, under the map
/// file name their first problem names.
type Named = BTreeMap<String, Vec<(PathBuf, Vec<BenchmarkProblem>)>>;

/// The maps of `dir` that a `.scen` file of `dir` names, each with the
/// problems of every such file (files by name), every problem checked
/// against its map as `import` checks it. Maps that no scenario names are
/// skipped with a note.
fn read_folder(dir: &Path) -> Result<Vec<BenchmarkMap>, Failure> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| Failure::input(format!("{}: cannot read the folder: {e}", dir.display())))?;
    let mut map_files: BTreeMap<String, PathBuf> = BTreeMap::new();
    let mut scen_files: Vec<PathBuf> = Vec::new();
    for entry in entries.flatten() {
        let path = entry.path();
        if !path.is_file() {
            continue;
        }
        let name = entry.file_name().to_string_lossy().into_owned();
        match path.extension().and_then(|e| e.to_str()) {
            Some("map") => {
                map_files.insert(name, path);
            }
            Some("scen") => scen_files.push(path),
            _ => {}
        }
    }
    scen_files.sort();
    let named = pair(dir, &map_files, &scen_files)?;
    let mut maps = Vec::with_capacity(named.len());
    for (name, scens) in named {
        let path = &map_files[&name];
        let map = benchmark::read_map(path).map_err(Failure::input)?;
        let mut check = map.clone();
        let mut problems = Vec::new();
        for (scen, ps) in scens {
            for p in &ps {
                benchmark::apply(&mut check, path, &scen, p).map_err(Failure::input)?;
            }
            problems.extend(ps);
        }
        maps.push(BenchmarkMap {
            file: name,
            map,
            problems,
        });
    }
    let skipped: Vec<&str> = map_files
        .keys()
        .filter(|k| !maps.iter().any(|m| m.file == **k))
        .map(String::as_str)
        .collect();
    // Said only once every problem is known to be good: a refusal is one
    // line.
    if !skipped.is_empty() {
        note(&format!(
            "skipped {}: no .scen file in {} names it",
            skipped.join(", "),
            dir.display()
        ));
    }
    Ok(maps)
}

/// Each scenario file with the map its first problem names, which must be
/// a `.map` file of `dir`.
fn pair(
    dir: &Path,
    map_files: &BTreeMap<String, PathBuf>,
    scen_files: &[PathBuf],
) -> Result<Named, Failure> {
    let mut named = Named::new();
    for scen in scen_files {
        let problems = benchmark::read_scen(scen).map_err(Failure::input)?;
        let Some(first) = problems.first() else {
            return Err(Failure::input(format!(
                "{}: the scenario file has no problems",
                scen.display()
            )));
        };
        let name = file_name(&first.map_file).to_string();
        if !map_files.contains_key(&name) {
            return Err(Failure::input(format!(
                "{}:{}: its problems are for {name}, which is not in {}",
                scen.display(),
                first.line,
                dir.display()
            )));
        }
        named
            .entry(name)
            .or_default()
            .push((scen.clone(), problems));
    }
    if named.is_empty() {
        return Err(Failure::input(format!(
            "{}: no .map file with a .scen file for it (the folder has {} .map and {} .scen files; a .scen file's problems name their map)",
            dir.display(),
            map_files.len(),
            scen_files.len()
        )));
    }
    Ok(named)
}

/// The report as `--json`, `--markdown` or plain text asks.
fn show(report: &BenchmarkReport, args: &SuiteArgs) -> CliResult {
    if args.json {
        return print_json(report);
    }
    if args.markdown {
        out!("{}", report.markdown());
        return Ok(());
    }
    let r = &report.run;
    outln!(
        "Moving AI benchmark: {} maps, {} problems{}{}, {} with a path; solvers over seeds 1..={}, references once a problem",
        r.maps.len(),
        report.problems,
        r.sample.map_or(String::new(), |s| format!(" ({s} a map)")),
        report
            .shard
            .map_or(String::new(), |s| format!(", shard {s}")),
        report.solvable,
        r.seeds
    );
    outln!(
        "len: path length / the scenario's optimal length; gap: objective over the better reference's; ms: a solver's whole run, a reference's search"
    );
    table("all maps", &report.summaries)?;
    for m in &report.maps {
        let title = format!(
            "{} ({} x {}, {} problem{}, {} with a path)",
            m.map,
            m.width,
            m.height,
            m.problems,
            bench::plural(m.problems),
            m.solvable
        );
        table(&title, &m.summaries)?;
    }
    Ok(())
}

fn table(title: &str, rows: &[MethodSummary]) -> CliResult {
    let or_na = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("n/a".to_string(), f);
    outln!("\n{title}");
    outln!(
        "{:<8} {:>6} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "planner",
        "runs",
        "feasible",
        "len med",
        "len worst",
        "gap med",
        "gap worst",
        "ms med",
        "ms worst"
    );
    for s in rows {
        let pct = |g: f64| format!("{:+.2}%", 100.0 * g);
        outln!(
            "{:<8} {:>6} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
            s.method.name(),
            s.runs,
            or_na(s.feasible_share, &|v| format!("{:.1}%", 100.0 * v)),
            or_na(s.length_ratio_median, &|v| format!("{v:.4}")),
            or_na(s.length_ratio_worst, &|v| format!("{v:.4}")),
            or_na(s.gap_to_reference_median, &pct),
            or_na(s.gap_to_reference_worst, &pct),
            or_na(s.time_median_ms, &|v| format!("{v:.2}")),
            or_na(s.time_worst_ms, &|v| format!("{v:.2}"))
        );
    }
    Ok(())
}
