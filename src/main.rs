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
        None => default_view(args.map.as_deref().unwrap_or("initial")),
    };
    if let Err(Failure { message, code }) = result {
        eprintln!("error: {message}");
        std::process::exit(code);
    }
}

/// Until the TUI lands: show the map and its exact optimum.
fn default_view(spec: &str) -> cli::CliResult {
    let map = cli::load_map(spec)?;
    print!("{}", map.picture());
    match evopath::optimum::exact(&map) {
        Ok(Some(opt)) => {
            println!("exact optimum with m = {}:", map.planner.waypoints);
            print!("{}", cli::inspect::describe(&map, &opt.breakdown));
        }
        Ok(None) => println!("no feasible path"),
        Err(e) => println!("{e}"),
    }
    Ok(())
}
