//! `X`: the drive (once robots were started) or else the search animation
//! as an animated GIF, made by the engine (`evopath animate`) from the
//! map on screen and the solvers' seed, so that it shows the same runs.
//! It is made off the loop (a thread, or in the loop in tests) and goes to
//! a new file in the export folder: `MAP-drive-N.gif` or
//! `MAP-search-N.gif`, never over a file.

use std::path::{Path, PathBuf};

use evopath_engine::animation::{self, GifOptions};
use evopath_engine::map::Map;
use evopath_engine::save::save_bytes;
use evopath_engine::solver::{Algorithm, RunConfig};

/// What `X` animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    Drive,
    Search,
}

impl Motion {
    fn word(self) -> &'static str {
        match self {
            Motion::Drive => "drive",
            Motion::Search => "search",
        }
    }
}

/// Maps of at most this many cells are animated (a frame draws every
/// cell; a GIF of a larger map would take minutes).
pub const MAX_CELLS: usize = 4096;

/// The first `<stem>-<drive|search>-N.gif` (N = 1, 2, ...) in `dir` that
/// does not exist.
pub fn free_name(dir: &Path, stem: &str, motion: Motion) -> PathBuf {
    let word = motion.word();
    (1..)
        .map(|n| dir.join(format!("{stem}-{word}-{n}.gif")))
        .find(|p| std::fs::symlink_metadata(p).is_err())
        .unwrap_or_else(|| dir.join(format!("{stem}-{word}.gif")))
}

/// What is asked of a GIF export.
pub struct Request {
    pub map: Map,
    pub seed: u64,
    pub motion: Motion,
    pub path: PathBuf,
    /// The runs' limits (the TUI's iteration limits and its time limit).
    pub config: RunConfig,
}

/// Make the GIF and write it; the status line's message either way.
pub fn make(r: &Request) -> String {
    let config = r.config.for_run(r.seed, None);
    let options = GifOptions {
        size: animation::default_size(Algorithm::ALL.len()),
        fps: match r.motion {
            Motion::Drive => 4,
            Motion::Search => 10,
        },
    };
    let made = match r.motion {
        Motion::Drive => animation::drive_gif(&r.map, &Algorithm::ALL, &config, &options),
        Motion::Search => animation::search_gif(&r.map, &Algorithm::ALL, &config, &options),
    };
    let written = made.map_err(|e| e.to_string()).and_then(|gif| {
        save_bytes(&r.path, &gif.bytes)
            .map(|()| gif.frames)
            .map_err(|e| e.to_string())
    });
    match written {
        Ok(frames) => format!(
            "wrote {} ({frames} frames of the {}, seed {})",
            r.path.display(),
            r.motion.word(),
            r.seed
        ),
        Err(e) => format!(
            "cannot export the {} to {}: {e}",
            r.motion.word(),
            r.path.display()
        ),
    }
}
