//! Figures: every SVG written parses as XML and holds what it must (one
//! polyline per solver path with the path's points, the obstacles, the axis
//! labels, the caption's numbers), a small figure's text is stable, and
//! `evopath plot` refuses what it should.

mod common;

use common::{assert_refused, evopath, scratch, stdout};

use evopath_engine::figure::{self, Drawn, PathFigure};
use evopath_engine::map::Map;
use evopath_engine::optimum;
use evopath_engine::solver::Algorithm;

fn hex((r, g, b): (u8, u8, u8)) -> String {
    format!("#{r:02X}{g:02X}{b:02X}")
}

/// The polylines of a document with their stroke and point count.
fn polylines(doc: &roxmltree::Document<'_>) -> Vec<(String, usize)> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            let points = n
                .attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .count();
            (n.attribute("stroke").unwrap_or("").to_string(), points)
        })
        .collect()
}

fn texts(doc: &roxmltree::Document<'_>) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

#[test]
fn a_plot_draws_each_solver_path_the_obstacles_and_the_axes() {
    let dir = scratch("plot");
    let out = dir.join("z.svg");
    let o = evopath(&[
        "plot",
        "--map",
        "ztype",
        "--numbers",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the SVG is XML");
    assert!(doc.root_element().has_tag_name("svg"));
    let map = Map::builtin("ztype").unwrap();
    let m = map.planner.waypoints;
    let lines = polylines(&doc);
    for a in Algorithm::ALL {
        let stroke = hex(figure::solver_rgb(a));
        let paths = lines
            .iter()
            .filter(|(s, n)| *s == stroke && *n == m + 2)
            .count();
        assert_eq!(paths, 1, "{a}: one polyline through S, {m} waypoints and T");
    }
    let obstacles = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("#6E6E6E"))
        .count();
    assert_eq!(obstacles, map.obstacles().count());
    let words = texts(&doc);
    for label in [
        "column (x)",
        "row (y)",
        "S",
        "T",
        "100",
        "Z-type environment (seed 1)",
    ] {
        assert!(words.iter().any(|t| t == label), "{label} in {words:?}");
    }
    // The caption gives each solver's objective as `run` reports it.
    let run = evopath(&["run", "--map", "ztype", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&run)).unwrap();
    for r in v["results"].as_array().unwrap() {
        let objective = format!("objective {:.4}", r["objective"].as_f64().unwrap());
        assert!(words.iter().any(|t| t.contains(&objective)), "{objective}");
    }
    assert!(
        words
            .iter()
            .any(|t| t.starts_with("- - exact optimum: objective 21.9305"))
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_plot_in_continuous_mode_has_no_optimum_and_an_infeasible_path_says_so() {
    let dir = scratch("plot-cont");
    let out = dir.join("c.svg");
    let o = evopath(&[
        "plot",
        "--map",
        "initial",
        "--algo",
        "pso",
        "--mode",
        "continuous",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert!(!texts(&doc).iter().any(|t| t.contains("exact optimum")));
    let pso = hex(figure::solver_rgb(Algorithm::Pso));
    let m = Map::builtin("initial").unwrap().planner.waypoints;
    let paths = polylines(&doc)
        .into_iter()
        .filter(|(s, n)| *s == pso && *n == m + 2)
        .count();
    assert_eq!(paths, 1, "the continuous path through its {m} waypoints");
    // A map with a wall across it has no feasible path.
    let wall = common::write(
        &dir,
        "wall.toml",
        "name = \"wall\"\nwidth = 4\nheight = 3\ngrid = \"\"\"\n. . . T\n# # # #\nS . . .\n\"\"\"\n",
    );
    let out = dir.join("w.svg");
    let o = evopath(&[
        "plot",
        "--map",
        &wall,
        "--algo",
        "ga",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let doc_text = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&doc_text).unwrap();
    let words = texts(&doc);
    assert!(words.iter().any(|t| t.contains("infeasible")), "{words:?}");
    assert!(
        words.iter().any(|t| t.contains("no feasible path found")),
        "{words:?}"
    );
    // No caption line runs past the picture: from its x, an average
    // sans-serif character (digits, lower case) is about 0.55 of the font
    // size.
    let width: f64 = doc
        .root_element()
        .attribute("width")
        .and_then(|w| w.parse().ok())
        .unwrap();
    for n in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let attr = |a: &str| n.attribute(a).and_then(|v| v.parse::<f64>().ok());
        let (Some(x), Some(size), Some(t)) = (attr("x"), attr("font-size"), n.text()) else {
            continue;
        };
        if n.attribute("text-anchor") != Some("start") {
            continue;
        }
        let t = t.trim();
        assert!(
            x + 0.55 * size * t.chars().count() as f64 <= width,
            "{t:?} at x = {x} runs past {width} px"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plot_never_replaces_a_file_unasked() {
    let dir = scratch("plot-force");
    let out = dir.join("mine.svg");
    std::fs::write(&out, "mine").unwrap();
    let path = out.to_str().unwrap();
    assert_refused(
        &evopath(&["plot", "--map", "initial", "--out", path]),
        "mine.svg exists: pass --force",
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "mine");
    let o = evopath(&[
        "plot", "--map", "initial", "--algo", "ps", "--out", path, "--force",
    ]);
    assert!(o.status.success());
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("<svg"));
    assert_refused(
        &evopath(&[
            "plot",
            "--map",
            "nowhere.toml",
            "--out",
            dir.join("x.svg").to_str().unwrap(),
        ]),
        "nowhere.toml",
    );
    assert!(!dir.join("x.svg").exists());
    assert_refused(
        &evopath(&["plot", "--map", "initial", "--out", dir.to_str().unwrap()]),
        "is a folder: give --out a file name",
    );
    let missing = dir.join("no-such-folder").join("x.svg");
    assert_refused(
        &evopath(&[
            "plot",
            "--map",
            "initial",
            "--algo",
            "ps",
            "--out",
            missing.to_str().unwrap(),
        ]),
        "no new file can be made in the folder",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_small_figure_is_stable() {
    let map = Map::from_toml(
        "name = \"small\"\nwidth = 4\nheight = 3\ngrid = \"\"\"\n. . . T\n. # . .\nS . . .\n\"\"\"\n[planner]\nwaypoints = 1\n",
        None,
    )
    .unwrap();
    let opt = optimum::exact(&map).unwrap().unwrap();
    let fig = PathFigure {
        map: &map,
        title: "small".into(),
        paths: vec![Drawn {
            algorithm: Algorithm::Ps,
            breakdown: &opt.breakdown,
        }],
        optimum: Some(&opt.breakdown),
        numbers: true,
        trails: Vec::new(),
    };
    let svg = figure::path_svg(&fig).unwrap();
    assert_eq!(
        svg,
        figure::path_svg(&fig).unwrap(),
        "the same figure twice"
    );
    insta::assert_snapshot!(svg);
}

fn report(seeds: u64) -> Vec<evopath_engine::report::ReportFile> {
    let spec = evopath_engine::report::ReportSpec {
        seeds,
        command: "evopath report --out DIR".into(),
        version: "test".into(),
        machine: "a test".into(),
        config: Default::default(),
        animations: false,
    };
    evopath_engine::report::build(&spec).unwrap()
}

#[test]
fn a_report_links_every_figure_and_each_figure_holds_its_curves() {
    let files = report(2);
    assert_eq!(files[0].name, "README.md");
    let readme = &files[0].contents;
    let svgs: Vec<&evopath_engine::report::ReportFile> = files[1..].iter().collect();
    assert_eq!(
        svgs.len(),
        3 * 4 + 3 + 3 + 3 + 3,
        "paths, dynamic, drives, convergence, success"
    );
    for f in &svgs {
        assert!(f.name.ends_with(".svg"), "{}", f.name);
        assert!(
            readme.contains(&format!("]({})", f.name)),
            "{} is linked",
            f.name
        );
        roxmltree::Document::parse(&f.contents).unwrap_or_else(|e| panic!("{}: {e}", f.name));
    }
    // Every link leads to a file of the report.
    for link in readme.split("](").skip(1) {
        let name = link.split(')').next().unwrap();
        assert!(svgs.iter().any(|f| f.name == name), "{name}");
    }
    for needle in [
        "| Genetic Algorithm | 15.7511 | 16.5503 |",
        "| 17.8051 | 18.4410 | 0.9310 | 1.1180 |",
        "Exact optimum of the reconstructed Z-type map: 21.9305",
        "Made by `evopath report --out DIR` (evopath test) on a test",
    ] {
        assert!(readme.contains(needle), "{needle} in\n{readme}");
    }
    let get = |name: &str| {
        let f = svgs.iter().find(|f| f.name == name).unwrap();
        roxmltree::Document::parse(&f.contents).unwrap()
    };
    let m = Map::builtin("ztype").unwrap().planner.waypoints;
    let doc = get("paths-ztype-all.svg");
    for a in Algorithm::ALL {
        let stroke = hex(figure::solver_rgb(a));
        let n = polylines(&doc)
            .iter()
            .filter(|(s, k)| *s == stroke && *k == m + 2)
            .count();
        assert_eq!(n, 1, "{a}");
    }
    let doc = get("convergence-ztype.svg");
    for a in Algorithm::ALL {
        let stroke = hex(figure::solver_rgb(a));
        let medians = polylines(&doc)
            .iter()
            .filter(|(s, k)| *s == stroke && *k > 40)
            .count();
        assert_eq!(medians, 1, "{a}: one median curve");
    }
    let words = texts(&doc);
    for label in [
        "evaluations (log scale)",
        "best objective so far",
        "exact optimum 21.9305",
    ] {
        assert!(words.iter().any(|t| t == label), "{label} in {words:?}");
    }
    // A drive: the path travelled (a point a tick) and its new plan marked.
    let doc = get("drive-ga.svg");
    let stroke = hex(figure::solver_rgb(Algorithm::Ga));
    assert!(
        polylines(&doc).iter().any(|(s, k)| *s == stroke && *k > 20),
        "the path travelled"
    );
    // The caption, wrapped to the picture's width, read as one text.
    let words = texts(&doc);
    let caption = words.join(" ");
    assert!(
        caption.contains("arrived at tick 29; 1 new plan (tick 10)"),
        "{words:?}"
    );
    assert!(
        texts(&get("dynamic-ps.svg"))
            .iter()
            .any(|t| t == "after the move: Pattern Search")
    );
}

#[test]
fn a_report_draws_the_same_figures_every_time() {
    let (a, b) = (report(1), report(1));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b).skip(1) {
        assert_eq!(x, y, "{}", x.name);
    }
}

#[test]
fn the_report_command_writes_a_folder_and_keeps_an_old_one() {
    let dir = scratch("report");
    let out = dir.join("rep");
    let path = out.to_str().unwrap();
    let o = evopath(&["report", "--out", path, "--seeds", "1"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(readme.starts_with("# The paper's experiments"));
    assert!(out.join("convergence-initial.svg").is_file());
    std::fs::write(out.join("README.md"), "mine").unwrap();
    assert_refused(
        &evopath(&["report", "--out", path, "--seeds", "1"]),
        "README.md exists: pass --force",
    );
    assert_eq!(
        std::fs::read_to_string(out.join("README.md")).unwrap(),
        "mine"
    );
    assert_refused(
        &evopath(&["report", "--out", path, "--seeds", "0"]),
        "--seeds must be in 1..=",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The README's figure is what `plot` draws today: regenerate it with
/// `target/release/evopath plot --map initial --numbers --out
/// assets/initial-paths.svg --force` when the solvers or the drawing change.
#[test]
fn the_readme_figure_is_not_stale() {
    let committed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/initial-paths.svg"
    ))
    .expect("assets/initial-paths.svg is committed");
    let dir = scratch("readme-figure");
    let out = dir.join("initial-paths.svg");
    let o = evopath(&[
        "plot",
        "--map",
        "initial",
        "--numbers",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let fresh = std::fs::read_to_string(&out).unwrap();
    assert!(
        fresh == committed,
        "assets/initial-paths.svg is stale: regenerate it with `target/release/evopath plot --map initial --numbers --out assets/initial-paths.svg --force`"
    );
    assert!(
        include_str!("../README.md").contains("](assets/initial-paths.svg)"),
        "the README shows the figure"
    );
}

/// `report --animations`: the README links the drive and each solver's
/// search, and `report::animations` makes exactly those files, as GIFs.
#[test]
fn a_report_with_animations_links_its_gifs() {
    let spec = evopath_engine::report::ReportSpec {
        seeds: 1,
        command: "evopath report --out DIR --animations".into(),
        version: "test".into(),
        machine: "a test".into(),
        config: Default::default(),
        animations: true,
    };
    let files = evopath_engine::report::build(&spec).unwrap();
    let readme = &files[0].contents;
    let gifs = evopath_engine::report::animations(&spec).unwrap();
    let names: Vec<&str> = gifs.iter().map(|g| g.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "drive-initial.gif",
            "search-ps-initial.gif",
            "search-ga-initial.gif",
            "search-pso-initial.gif"
        ]
    );
    for g in &gifs {
        assert!(
            readme.contains(&format!("]({})", g.name)),
            "{} linked",
            g.name
        );
        let mut d = gif::DecodeOptions::new()
            .read_info(&g.bytes[..])
            .unwrap_or_else(|e| panic!("{}: {e}", g.name));
        let mut frames = 0;
        while d.read_next_frame().unwrap().is_some() {
            frames += 1;
        }
        assert!(frames > 1, "{}: {frames} frames", g.name);
    }
    let plain = report(1);
    assert!(
        !plain[0].contents.contains(".gif"),
        "no GIF without animations"
    );
}
