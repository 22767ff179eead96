//! A report's animations (`report --animations`): the GIFs and the
//! README's section that links them.

use std::fmt::Write as _;

use super::{Report, ReportError, ReportSpec};
use crate::animation::{self, GifOptions};
use crate::map::Map;
use crate::solver::Algorithm;

/// An animation of a report, beside its figures.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportGif {
    pub name: String,
    pub bytes: Vec<u8>,
}

/// The drive GIF of a report: the initial environment, seed 1, the three
/// solvers side by side.
const DRIVE_GIF: &str = "drive-initial.gif";

/// The search GIF of a solver in a report.
fn search_gif_name(a: Algorithm) -> String {
    format!("search-{a}-initial.gif")
}

/// The names of the files [`animations`] makes, in its order.
pub fn animation_names() -> Vec<String> {
    std::iter::once(DRIVE_GIF.to_string())
        .chain(Algorithm::ALL.into_iter().map(search_gif_name))
        .collect()
}

/// The animations a report with `animations` links: the paper's initial
/// environment driven by the three solvers (seed 1), and each solver's
/// search on it (seed 1).
pub fn animations(spec: &ReportSpec) -> Result<Vec<ReportGif>, ReportError> {
    let map = Map::builtin("initial").ok_or(ReportError::Map("initial"))?;
    let config = spec.config.for_run(1, None);
    let drive = GifOptions {
        size: animation::default_size(3),
        fps: 4,
    };
    let mut out = vec![ReportGif {
        name: DRIVE_GIF.into(),
        bytes: animation::drive_gif(&map, &Algorithm::ALL, &config, &drive)?.bytes,
    }];
    let search = GifOptions {
        size: (640, 560),
        fps: 10,
    };
    for a in Algorithm::ALL {
        out.push(ReportGif {
            name: search_gif_name(a),
            bytes: animation::search_gif(&map, &[a], &config, &search)?.bytes,
        });
    }
    Ok(out)
}

impl Report {
    /// The links to the animations.
    pub(super) fn animations(&mut self) {
        let _ = writeln!(
            self.md,
            "## Animations\n\nThe drive on the initial environment (seed 1), one frame a tick: the thick line is the path travelled, the thin one the rest of the plan, the dashed one the plan before; the obstacle moves at tick 10.\n\n![The three solvers driving]({DRIVE_GIF})\n\nEach solver's search on it (seed 1): the candidates of an iteration faint, the best path so far bold, its objective against iterations below with the exact optimum dashed.\n"
        );
        for a in Algorithm::ALL {
            let _ = writeln!(
                self.md,
                "![{} searching]({})\n",
                a.label(),
                search_gif_name(a)
            );
        }
    }
}
