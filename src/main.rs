fn main() {
    for name in ["initial", "modified", "ztype"] {
        let map = evopath::map::Map::builtin(name).unwrap();
        let o = evopath::optimum::exact(&map).unwrap().unwrap();
        println!("{name}: {:?} {:?}", o.breakdown.objective, o.breakdown.cells);
    }
}
