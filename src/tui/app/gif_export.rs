//! `X`: the drive or the search animation as a GIF (`tui::gif`), made in
//! a thread of its own while the loop goes on; its message comes back on
//! the loop's channel.

use std::time::Instant;

use evopath_engine::solver::RunConfig;

use super::super::component::{Queue, Request};
use super::super::events::LoopEvent;
use super::super::gif::{self, Motion};
use super::super::worker::Threading;
use super::App;

impl App {
    /// `X`: the drive if robots were started, else the search animation.
    pub(super) fn export_gif(&mut self, q: &mut Queue) {
        if self.wants.exporting_gif {
            q.push(Request::Say(
                "a GIF is being made: its message says when it is written".into(),
            ));
            return;
        }
        let map = self.document.map();
        if map.cells() > gif::MAX_CELLS {
            q.push(Request::Say(format!(
                "X makes GIFs of maps of at most {} cells; this one has {} (evopath animate makes larger ones)",
                gif::MAX_CELLS,
                map.cells()
            )));
            return;
        }
        let motion = if self.drive.robots().is_some() {
            Motion::Drive
        } else {
            Motion::Search
        };
        let path = gif::free_name(&self.options.export_dir, &map.file_stem(), motion);
        let request = gif::Request {
            map: map.clone(),
            seed: self.planning.seed(),
            motion,
            path: path.clone(),
            config: RunConfig {
                deadline: self.options.time_limit.map(|t| Instant::now() + t),
                ..self.options.limits.clone()
            },
        };
        match self.options.threading {
            Threading::Sync => q.push(Request::Say(gif::make(&request))),
            Threading::Threads => {
                let tx = self.tx.clone();
                let spawned = std::thread::Builder::new()
                    .name("gif".into())
                    .spawn(move || {
                        let _ = tx.send(LoopEvent::Exported(gif::make(&request)));
                    });
                q.push(Request::Say(match spawned {
                    Ok(_) => {
                        self.wants.exporting_gif = true;
                        format!("making {} ...", path.display())
                    }
                    Err(e) => format!("cannot export a GIF: {e}"),
                }));
            }
        }
    }

    /// A GIF export ended: its message.
    pub fn exported_gif(&mut self, message: String) {
        self.wants.exporting_gif = false;
        self.status.say(message);
    }
}
