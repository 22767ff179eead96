//! Measure every solver on the built-in maps: `measure SEEDS [algo] [key=value ...]`
//! with keys like ps.restarts=20, ga.population=80, pso.swarm=60.
use evopath::experiment::compare;
use evopath::map::Map;
use evopath::solver::Algorithm;

fn set(map: &mut Map, kv: &str) {
    let (k, v) = kv.split_once('=').unwrap();
    let f: f64 = v.parse().unwrap_or(0.0);
    let (ps, ga, pso) = (
        &mut map.planner.ps,
        &mut map.planner.ga,
        &mut map.planner.pso,
    );
    match k {
        "ps.restarts" => ps.restarts = f as usize,
        "ps.complete" => ps.complete_poll = f != 0.0,
        "ps.alt" => {
            ps.restart_from = evopath::solver::pattern_search::RestartFrom::Alternate;
            ps.perturb = f as usize
        }
        "ps.mesh" => ps.initial_mesh = f,
        "ps.best" => {
            ps.restart_from = evopath::solver::pattern_search::RestartFrom::Best;
            ps.perturb = f as usize
        }
        "ga.population" => ga.population = f as usize,
        "ga.generations" => ga.generations = f as usize,
        "ga.stall" => ga.stall = f as usize,
        "ga.bits" => ga.bits = f as u32,
        "ga.mutation" => ga.mutation_rate = f,
        "ga.crossover" => ga.crossover_fraction = f,
        "ga.elite" => ga.elite_fraction = f,
        "ga.tournament" => {
            ga.selection = evopath::solver::Selection::Tournament;
            ga.tournament = f as usize
        }
        "ga.encoding" => {
            ga.encoding = match v {
                "gray" => evopath::solver::Encoding::Gray,
                "real" => evopath::solver::Encoding::Real,
                _ => evopath::solver::Encoding::Binary,
            }
        }
        "pso.swarm" => pso.swarm = f as usize,
        "pso.iterations" => pso.iterations = f as usize,
        "pso.stall" => pso.stall = f as usize,
        "pso.w" => pso.inertia = f,
        "pso.c1" => pso.c1 = f,
        "pso.c2" => pso.c2 = f,
        "pso.vclamp" => pso.velocity_clamp = f,
        _ => panic!("unknown {k}"),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(30);
    let algos: Vec<Algorithm> = match args.get(2).map(String::as_str) {
        Some("all") | None => Algorithm::ALL.to_vec(),
        Some(a) => vec![a.parse().unwrap()],
    };
    for name in ["initial", "modified", "ztype"] {
        let Some(mut map) = Map::builtin(name) else {
            continue;
        };
        for kv in args.iter().skip(3) {
            set(&mut map, kv);
        }
        let e = compare(&map, &algos, seeds);
        for s in &e.summaries {
            println!(
                "{name:8} {:4} success {:>2}/{} feasible {:>2} median {:.4} worst {:.4} time {:>7.1}us p10 {:>7.1} p90 {:>7.1} evals {:>6.0} iters {:>5.0}",
                s.algorithm.name(),
                s.successes.unwrap_or(0),
                s.runs,
                s.feasible,
                s.objective.median,
                s.objective.worst,
                s.time_median_us,
                s.time_p10_us,
                s.time_p90_us,
                s.evaluations_median,
                s.iterations_median
            );
        }
    }
}
