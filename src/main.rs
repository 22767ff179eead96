//! The `evopath` binary: the TUI (default) and the command line.

mod cli;

use clap::Parser;

use cli::{Cli, Command, Failure};

fn main() {
    let args = Cli::parse();
    let result = match &args.command {
        Some(Command::Eval(a)) => cli::inspect::eval(a),
        Some(Command::Optimum(a)) => cli::inspect::optimum(a),
        Some(Command::Show(a)) => cli::inspect::show(a),
        Some(Command::Run(a)) => cli::experiments::run(a),
        Some(Command::Compare(a)) => cli::experiments::compare(a),
        Some(Command::Scenario(a)) => cli::experiments::scenario(a),
        Some(Command::Import(a)) => cli::import::import(a),
        Some(Command::Tui(a)) => open(&a.map.map, a.ascii || args.ascii),
        None => open(args.map.as_deref().unwrap_or("initial"), args.ascii),
    };
    if let Err(Failure { message, code }) = result {
        eprintln!("error: {message}");
        std::process::exit(code);
    }
}

/// The interactive view on a terminal; the printed map and its optimum
/// when stdout is not a terminal or the TUI is not built in.
fn open(spec: &str, ascii: bool) -> cli::CliResult {
    let map = cli::load_map(spec)?;
    #[cfg(feature = "tui")]
    {
        use std::io::IsTerminal;
        if std::io::stdout().is_terminal() {
            let source = match evopath::map::Map::builtin(spec) {
                Some(_) => evopath::map::Source::Builtin(spec.to_string()),
                None => evopath::map::Source::File(spec.into()),
            };
            let options = evopath::tui::Options {
                ascii,
                color: std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()),
                ..Default::default()
            };
            return evopath::tui::run(map, source, options).map_err(|e| Failure {
                message: format!("terminal: {e}"),
                code: 1,
            });
        }
    }
    let _ = ascii;
    print_view(&map)
}

/// The map and its exact optimum, as text.
fn print_view(map: &evopath::map::Map) -> cli::CliResult {
    print!("{}", map.picture());
    match evopath::optimum::exact(map) {
        Ok(Some(opt)) => {
            println!("exact optimum with m = {}:", map.planner.waypoints);
            print!("{}", cli::inspect::describe(map, &opt.breakdown));
        }
        Ok(None) => println!("no feasible path"),
        Err(e) => println!("{e}"),
    }
    Ok(())
}
