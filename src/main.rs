//! The `evopath` binary: the TUI (default) and the command line.

mod cli;

use clap::Parser;

use cli::output::{out, outln};
use cli::{Cli, Command, Failure, Limit};

fn main() {
    let mut args = Cli::try_parse().unwrap_or_else(|e| parse_failure(&e));
    let result = args.resolve().and_then(|()| dispatch(&args));
    if let Err(Failure { message, code }) = result {
        if !message.is_empty() {
            cli::output::note(&format!("error: {message}"));
        }
        std::process::exit(code);
    }
}

/// clap's answer when it does not run a command: help and the version on
/// stdout (status 0, or 1 with one line on stderr when stdout cannot take
/// them: a full disk), a usage error on stderr (status 2).
fn parse_failure(e: &clap::Error) -> ! {
    use std::io::Write;
    let printed = e.print().and_then(|()| std::io::stdout().flush());
    let code = e.exit_code();
    match printed {
        Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => {
            std::process::exit(cli::output::BROKEN_PIPE)
        }
        Err(err) => {
            cli::output::note(&format!("error: cannot write the output: {err}"));
            std::process::exit(if code == 0 { 1 } else { code })
        }
        Ok(()) => std::process::exit(code),
    }
}

fn dispatch(args: &Cli) -> cli::CliResult {
    let limit = args.limit();
    match &args.command {
        Some(Command::Eval(a)) => cli::inspect::eval(a),
        Some(Command::Optimum(a)) => cli::inspect::optimum(a, &limit),
        Some(Command::Show(a)) => cli::inspect::show(a),
        Some(Command::Run(a)) => cli::experiments::run(a, &limit),
        Some(Command::Compare(a)) => cli::experiments::compare(a, &limit),
        Some(Command::Scenario(a)) => cli::experiments::scenario(a, &limit),
        Some(Command::Drive(a)) => cli::drive::drive(a, &limit),
        Some(Command::Plot(a)) => cli::plot::plot(a, &limit),
        Some(Command::Animate(a)) => cli::animate::animate(a, &limit),
        Some(Command::Report(a)) => cli::report::report(a, &limit),
        Some(Command::Suite(a)) => cli::suite::suite(a, &limit),
        Some(Command::Import(a)) => cli::import::import(a),
        Some(Command::Tui(a)) => {
            let view = View {
                problem: a.problem.or(args.problem),
                ascii: a.ascii || args.ascii,
                record: a.record.as_deref().or(args.record.as_deref()),
            };
            open(a.map.spec(), &view, &limit)
        }
        None => {
            let spec = args.map.as_deref().unwrap_or("initial");
            let view = View {
                problem: args.problem,
                ascii: args.ascii,
                record: args.record.as_deref(),
            };
            open(spec, &view, &limit)
        }
    }
}

/// How the interactive view opens.
struct View<'a> {
    problem: Option<usize>,
    ascii: bool,
    /// The asciicast file to record to.
    record: Option<&'a std::path::Path>,
}

/// The recording asked for, begun (its file made beside its path), or why
/// it cannot be.
#[cfg(feature = "tui")]
fn begin_recording(
    path: Option<&std::path::Path>,
) -> Result<Option<evopath::tui::record::Cast>, Failure> {
    let Some(path) = path else { return Ok(None) };
    if std::fs::symlink_metadata(path).is_ok() {
        return Err(Failure::input(format!(
            "{} exists: choose another --record file",
            path.display()
        )));
    }
    evopath::tui::record::Cast::begin(path)
        .map(Some)
        .map_err(|e| Failure::input(format!("{}: cannot record: {e}", path.display())))
}

/// The interactive view on a terminal; the printed map and its optimum
/// when stdout is not a terminal or the TUI is not built in. A Moving AI
/// `.map` opens with `problem` of the scenarios beside it.
fn open(spec: &str, view: &View<'_>, limit: &Limit) -> cli::CliResult {
    let (problem, ascii) = (view.problem, view.ascii);
    let source = match evopath_engine::map::Map::builtin(spec) {
        Some(_) => evopath_engine::map::Source::Builtin(spec.to_string()),
        None => evopath_engine::map::Source::File(spec.into()),
    };
    let map = if problem.is_some() || evopath::benchmark::is_benchmark_source(&source) {
        evopath::benchmark::load(&source, problem).map_err(Failure::input)?
    } else {
        cli::load_map(spec)?
    };
    #[cfg(feature = "tui")]
    {
        use std::io::IsTerminal;
        if std::io::stdout().is_terminal() {
            let cast = begin_recording(view.record)?;
            let options = evopath::tui::Options {
                ascii,
                color: std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()),
                time_limit: (limit.seconds > 0.0)
                    .then(|| std::time::Duration::from_secs_f64(limit.seconds)),
                ..Default::default()
            };
            let (exit, recorded) = match evopath::tui::run(map, source, options, cast) {
                Ok(ended) => ended,
                Err(e) => {
                    return Err(Failure {
                        message: format!("terminal: {e}"),
                        code: 1,
                    });
                }
            };
            match recorded {
                Some(Ok(path)) => cli::output::note(&format!("recorded {}", path.display())),
                Some(Err(e)) => {
                    cli::output::note(&format!("error: the recording was not saved: {e}"))
                }
                None => {}
            }
            return match exit {
                evopath::tui::Exit::Quit => Ok(()),
                evopath::tui::Exit::Signal { signal, recovery } => {
                    match recovery {
                        Some(Ok(path)) => cli::output::note(&format!(
                            "unsaved edits written to {} (offered the next time this map is opened)",
                            path.display()
                        )),
                        Some(Err(e)) => {
                            cli::output::note(&format!("error: unsaved edits were lost: {e}"))
                        }
                        None => {}
                    }
                    Err(Failure {
                        message: String::new(),
                        code: 128 + signal,
                    })
                }
            };
        }
    }
    if view.record.is_some() {
        return Err(Failure::input(
            "--record needs a terminal: standard output is not one",
        ));
    }
    let _ = (ascii, source);
    print_view(&map, limit)
}

/// The map and its exact optimum, as text.
fn print_view(map: &evopath_engine::map::Map, limit: &Limit) -> cli::CliResult {
    out!("{}", map.picture());
    match evopath_engine::optimum::exact_with(
        map,
        evopath_engine::objective::Segments::of(map),
        &limit.config(None),
    ) {
        Ok(Some(opt)) => {
            outln!("exact optimum with m = {}:", map.planner.waypoints);
            out!("{}", cli::inspect::describe(map, &opt.breakdown));
        }
        Ok(None) => outln!("no feasible path"),
        Err(evopath_engine::optimum::OptimumError::TimeLimit) => {
            return Err(Failure {
                message: limit.reached("the exact optimum"),
                code: 1,
            });
        }
        Err(e) => outln!("{e}"),
    }
    Ok(())
}
