use evopath::map::Map;
use evopath::objective::Evaluator;
use std::time::Instant;
fn main() {
    let map = Map::builtin("initial").unwrap();
    let t = Instant::now();
    let mut ev = Evaluator::new(&map);
    println!("new: {:?}", t.elapsed());
    let t = Instant::now();
    let mut n = 0;
    for a in 0..100 {
        for b in 0..100 {
            ev.cell_segment(a, b);
            n += 1;
        }
    }
    println!("cold all pairs: {:?} ({} pairs)", t.elapsed(), n);
    let t = Instant::now();
    let mut s = 0.0;
    for i in 0..100000u64 {
        let z = [
            (i % 10) as f64 + 0.5,
            ((i / 10) % 10) as f64 + 0.5,
            ((i / 100) % 10) as f64 + 0.5,
            ((i / 7) % 10) as f64 + 0.5,
            ((i / 3) % 10) as f64 + 0.5,
            ((i / 1000) % 10) as f64 + 0.5,
        ];
        s += ev.cost(&z).objective;
    }
    println!("warm 100k costs: {:?} {s}", t.elapsed());
}
