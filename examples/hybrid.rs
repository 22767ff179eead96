use evopath::experiment::exact_objective;
use evopath::map::Map;
use evopath::objective::{Evaluator, Ranking};
use evopath::solver::{Algorithm, NoObserver, PlanOptions, Problem, plan};
fn polish(ev: &mut Evaluator, z: &mut Vec<f64>, evals: &mut usize) {
    let n = z.len();
    let hi: Vec<f64> = ev.upper().to_vec();
    let mut c = ev.cost(z);
    loop {
        let mut improved = false;
        for i in 0..n {
            for j in i..n {
                let (xi, xj) = (z[i], z[j]);
                let (ni, nj) = (hi[i] as usize, hi[j] as usize);
                for a in 0..ni {
                    for b in 0..nj {
                        if i == j && a != b {
                            continue;
                        }
                        z[i] = a as f64 + 0.5;
                        z[j] = b as f64 + 0.5;
                        if z[i] == xi && z[j] == xj {
                            continue;
                        }
                        *evals += 1;
                        let t = ev.cost(z);
                        if t.better(&c, Ranking::Guided) {
                            c = t;
                            improved = true;
                            break;
                        }
                    }
                    if improved {
                        break;
                    }
                }
                if !improved {
                    z[i] = xi;
                    z[j] = xj;
                }
                if improved {
                    break;
                }
            }
            if improved {
                break;
            }
        }
        if !improved {
            break;
        }
    }
    let _ = c;
}
fn main() {
    for name in ["initial", "modified", "ztype"] {
        let mut map = Map::builtin(name).unwrap();
        map.planner.ps.restarts = 0;
        let opt = exact_objective(&map).unwrap();
        for a in Algorithm::ALL {
            let (mut s0, mut s1, mut ev_total) = (0, 0, 0);
            for seed in 1..=30 {
                let r = plan(
                    &map,
                    a,
                    &PlanOptions {
                        seed,
                        ..Default::default()
                    },
                    &mut NoObserver,
                );
                let mut ev = Evaluator::new(&map);
                let mut z: Vec<f64> = r.best.iter().map(|v| v.floor().min(9.0) + 0.5).collect();
                let mut e = 0;
                polish(&mut ev, &mut z, &mut e);
                ev_total += e;
                s0 += ((r.breakdown.objective - opt).abs() < 1e-9) as u32;
                s1 += ((ev.breakdown(&z).objective - opt).abs() < 1e-9) as u32;
            }
            println!(
                "{name} {a}: {s0} -> {s1} with pair polish, mean polish evals {}",
                ev_total / 30
            );
        }
    }
}
