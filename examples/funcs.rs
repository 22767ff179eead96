use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use evopath::objective::{Cost, Ranking};
use evopath::solver::{Algorithm, Budget, Encoding, GaSettings, Genetic, NoObserver, Outcome, PatternSearch, Problem, PsSettings, PsoSettings, Solver, Swarm, drive};
include!("/tmp/fns.rs");
fn main() {
    for (name, f, b) in [("sphere", sphere as fn(&[f64]) -> f64, 5.0), ("rosen", rosenbrock, 5.0), ("rastr", rastrigin, 5.12)] {
        for dim in 2..=6 {
            for a in Algorithm::ALL {
                let v: Vec<String> = (1..=10).map(|s| { let mut p = function(f, dim, b); format!("{:.1e}", solve(a, &mut p, s).cost.objective) }).collect();
                println!("{name} {dim} {a}: {}", v.join(" "));
            }
        }
    }
}
