//! `animate`: drives and searches as GIFs, read back with the `gif` crate;
//! its refusals; the README's GIF against what the program makes today.
//! The GIFs here are small, so that the tests stay quick.

mod common;

use std::path::Path;

use common::{assert_refused, evopath, scratch, stderr};
use evopath_engine::animation::{self, GifOptions, Grid};
use evopath_engine::drive::{Drive, Method};
use evopath_engine::map::{Cell, Map};
use evopath_engine::solver::{Algorithm, RunConfig};

/// A decoded GIF: its size, each frame's delay (hundredths of a second)
/// and each frame's RGBA pixels as a viewer shows them (each frame is the
/// part that changed, drawn over the one before).
struct Decoded {
    size: (u16, u16),
    delays: Vec<u16>,
    shown: Vec<Vec<u8>>,
}

fn decode(bytes: &[u8]) -> Decoded {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut d = options.read_info(bytes).expect("a GIF");
    let size = (d.width(), d.height());
    let (w, _) = (usize::from(size.0), usize::from(size.1));
    let mut delays = Vec::new();
    let mut shown: Vec<Vec<u8>> = Vec::new();
    while let Some(f) = d.read_next_frame().expect("a frame") {
        let mut canvas = match shown.last() {
            Some(c) => c.clone(),
            None => {
                assert_eq!((f.left, f.top, f.width, f.height), (0, 0, size.0, size.1));
                vec![0; w * usize::from(size.1) * 4]
            }
        };
        let (fw, left, top) = (
            usize::from(f.width),
            usize::from(f.left),
            usize::from(f.top),
        );
        for (y, row) in f.buffer.chunks_exact(fw * 4).enumerate() {
            let at = ((top + y) * w + left) * 4;
            canvas[at..at + fw * 4].copy_from_slice(row);
        }
        shown.push(canvas);
        delays.push(f.delay);
    }
    Decoded {
        size,
        delays,
        shown,
    }
}

/// The RGB of frame `k` at a pixel.
fn pixel(d: &Decoded, k: usize, (x, y): (i32, i32)) -> (u8, u8, u8) {
    let i = (y as usize * d.size.0 as usize + x as usize) * 4;
    let f = &d.shown[k];
    (f[i], f[i + 1], f[i + 2])
}

/// The pixels inside a cell of the grid, less its edges.
fn cell_pixels(g: &Grid, c: Cell) -> Vec<(i32, i32)> {
    let (x0, y1) = g.pixel(evopath_engine::geometry::Point::new(
        c.col as f64,
        c.row as f64,
    ));
    let (x1, y0) = g.pixel(evopath_engine::geometry::Point::new(
        c.col as f64 + 1.0,
        c.row as f64 + 1.0,
    ));
    let mut out = Vec::new();
    for y in y0 + 2..y1 - 1 {
        for x in x0 + 2..x1 - 1 {
            out.push((x, y));
        }
    }
    out
}

#[test]
fn a_30_tick_drive_has_a_frame_a_tick_its_size_and_delay_and_holds_the_last() {
    let map = Map::builtin("initial").unwrap();
    let mut drive = Drive::new(&map, Method::Solver(Algorithm::Ps), RunConfig::default()).unwrap();
    drive.run();
    assert_eq!(
        drive.report().ticks,
        30,
        "the initial map's PS drive, seed 1"
    );
    let dir = scratch("animate-drive");
    let out = dir.join("drive.gif");
    let o = evopath(&[
        "animate",
        "--map",
        "initial",
        "--algo",
        "ps",
        "--drive",
        "--out",
        out.to_str().unwrap(),
        "--size",
        "320x240",
        "--fps",
        "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("30 frames, 320x240"), "{}", stderr(&o));
    let d = decode(&std::fs::read(&out).unwrap());
    assert_eq!(d.size, (320, 240));
    assert_eq!(d.delays.len(), 30, "one frame a tick");
    assert!(d.delays[..29].iter().all(|&t| t == 20), "{:?}", d.delays);
    assert_eq!(d.delays[29], 100, "the last frame held a second");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Frame `k` of `d` shows `world`'s obstacles at their cells, S and T in
/// black in theirs, and black in no other cell.
fn check_frame(d: &Decoded, k: usize, g: &Grid, map: &Map, world: &Map) -> usize {
    // Black text, anti-aliased: dark pixels (no colour of a path or an
    // obstacle is this dark).
    let black = |c: Cell| {
        (cell_pixels(g, c).into_iter())
            .filter(|&p| {
                let (r, g, b) = pixel(d, k, p);
                r.max(g).max(b) < 70
            })
            .count()
    };
    // An obstacle fills its cell in its grey (a plan may cross it: the
    // plan before, or one that waits because it is blocked).
    let grey = |c: Cell| {
        let all = cell_pixels(g, c);
        let n = all
            .iter()
            .filter(|&&p| pixel(d, k, p) == (110, 110, 110))
            .count();
        n * 2 > all.len()
    };
    let mut obstacles = 0;
    for i in 0..map.cells() {
        let c = map.cell_at(i);
        assert_eq!(
            grey(c),
            world.is_obstacle(c),
            "frame {k}: obstacle at {c:?}?"
        );
        obstacles += usize::from(world.is_obstacle(c));
        if c == map.start || c == map.target {
            assert!(black(c) > 10, "frame {k}: the label in {c:?}");
        } else {
            assert_eq!(black(c), 0, "frame {k}: black in {c:?}");
        }
    }
    obstacles
}

#[test]
fn the_first_drive_frame_shows_start_target_and_the_obstacles_of_tick_0() {
    // The patrol map's block moves a cell a tick.
    let map = Map::builtin("patrol").unwrap();
    let config = RunConfig::default().for_run(3, None);
    let options = GifOptions {
        size: (420, 360),
        fps: 4,
    };
    let gif = animation::drive_gif(&map, &[Algorithm::Ga], &config, &options).unwrap();
    let d = decode(&gif.bytes);
    assert_eq!(d.delays.len(), gif.frames);
    let mut drive = Drive::new(&map, Method::Solver(Algorithm::Ga), config).unwrap();
    drive.step().expect("tick 0");
    assert!(check_frame(&d, 0, &gif.grids[0], &map, drive.world()) > 0);
    // Later frames follow the moving block.
    let before: Vec<Cell> = drive.world().obstacles().collect();
    for _ in 1..=5 {
        drive.step().expect("ticks 1 to 5");
    }
    assert_ne!(
        before,
        drive.world().obstacles().collect::<Vec<_>>(),
        "the block moved"
    );
    check_frame(&d, 5, &gif.grids[0], &map, drive.world());
}

#[test]
fn a_search_gif_has_at_most_its_frames_and_three_panels_for_all() {
    let map = Map::builtin("initial").unwrap();
    let options = GifOptions {
        size: (600, 300),
        fps: 10,
    };
    let gif =
        animation::search_gif(&map, &Algorithm::ALL, &RunConfig::default(), &options).unwrap();
    let d = decode(&gif.bytes);
    assert_eq!(d.size, (600, 300));
    assert_eq!(d.delays.len(), animation::SEARCH_FRAMES);
    assert_eq!(gif.grids.len(), 3);
    assert!(gif.grids[0].right < gif.grids[1].left, "side by side");
    assert_eq!(*d.delays.last().unwrap(), 100);
}

fn animate_in(dir: &Path, args: &[&str]) -> std::process::Output {
    let out = dir.join("a.gif");
    let mut all = vec![
        "animate",
        "--map",
        "initial",
        "--out",
        out.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    evopath(&all)
}

#[test]
fn bad_input_is_one_line_and_writes_nothing() {
    let dir = scratch("animate-refusals");
    let out = dir.join("a.gif");
    for (args, needle) in [
        (
            &["--drive", "--algo", "astar"][..],
            "--algo must be ps, ga, pso or all",
        ),
        (&["--drive", "--search"], "not both"),
        (&[], "give --drive or --search"),
        (&["--drive", "--size", "800"], "--size must be WIDTHxHEIGHT"),
        (&["--drive", "--size", "10x10"], "from 200x150 to 4000x4000"),
        (
            &["--drive", "--fps", "0"],
            "--fps must be a whole number in 1..=50",
        ),
    ] {
        assert_refused(&animate_in(&dir, args), needle);
        assert!(!out.exists(), "{args:?}");
    }
    let nowhere = dir.join("missing").join("a.gif");
    assert_refused(
        &evopath(&["animate", "--drive", "--out", nowhere.to_str().unwrap()]),
        "cannot write: no new file can be made in the folder",
    );
    std::fs::write(&out, "mine").unwrap();
    assert_refused(
        &animate_in(&dir, &["--drive"]),
        "exists: pass --force to replace it",
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "mine");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
    assert_eq!(left.len(), 1, "no temporary file left: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The command that makes the README's GIF.
const README_GIF: [&str; 10] = [
    "animate",
    "--map",
    "initial",
    "--algo",
    "all",
    "--drive",
    "--size",
    "960x400",
    "--out",
    "assets/drive-initial.gif",
];

/// The README's GIF is what `animate` makes today: regenerate it with
/// `target/release/evopath animate --map initial --algo all --drive --size
/// 960x400 --out assets/drive-initial.gif --force` when the solvers, the
/// drives or the drawing change.
#[test]
fn the_readme_gif_is_not_stale() {
    let committed = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/drive-initial.gif"
    ))
    .expect("assets/drive-initial.gif is committed");
    let dir = scratch("readme-gif");
    let out = dir.join("drive-initial.gif");
    let mut args = README_GIF.to_vec();
    args[9] = out.to_str().unwrap();
    let o = evopath(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read(&out).unwrap() == committed,
        "assets/drive-initial.gif is stale: regenerate it with `target/release/evopath {} --force`",
        README_GIF.join(" ")
    );
    assert!(
        include_str!("../README.md").contains("](assets/drive-initial.gif)"),
        "the README shows the GIF"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
