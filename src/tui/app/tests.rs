//! The key table and the app agree: each main-screen key is taken by the
//! part its line names.

use std::sync::mpsc::{self, Receiver};

use evopath_engine::map::{Map, Source};
use evopath_engine::solver::RunConfig;

use super::super::action::Action;
use super::super::animation::Animation;
use super::super::clock::Clock;
use super::super::component::Part;
use super::super::document::Document;
use super::super::drive::DriveControl;
use super::super::editor::Editor;
use super::super::events::LoopEvent;
use super::super::keys::{Binding, KEYS};
use super::super::planning::Planning;
use super::super::popups::Popups;
use super::super::viewport::Viewport;
use super::super::worker::Threading;
use super::{App, Options};

/// An app planning in the caller, and where its answers arrive.
fn app() -> (App, Receiver<LoopEvent>) {
    let options = Options {
        threading: Threading::Sync,
        limits: RunConfig {
            max_evaluations: Some(300),
            ..RunConfig::default()
        },
        offer_recovery: false,
        clock: Clock::Ticks,
        // Routing `X` makes a GIF: into a folder that is not there, so that
        // these tests write no file.
        export_dir: std::env::temp_dir().join(format!(
            "evopath-app-tests-{}-no-such-folder",
            std::process::id()
        )),
        ..Options::default()
    };
    let (tx, rx) = mpsc::channel();
    let app = App::new(
        Map::initial(),
        Source::Builtin("initial".into()),
        options,
        tx,
    );
    (app, rx)
}

/// Hand the app the answers that arrived, as the loop does.
fn settle(app: &mut App, rx: &Receiver<LoopEvent>) {
    while let Ok(LoopEvent::Answer(a)) = rx.try_recv() {
        app.answered(*a);
    }
}

#[test]
fn every_main_key_is_taken_by_the_part_whose_commands_list_it() {
    let parts: [(Part, Vec<&Binding>); 8] = [
        (Part::Shell, App::commands().collect()),
        (Part::Editor, Editor::commands().collect()),
        (Part::Viewport, Viewport::commands().collect()),
        (Part::Document, Document::commands().collect()),
        (Part::Planning, Planning::commands().collect()),
        (Part::Animation, Animation::commands().collect()),
        (Part::Drive, DriveControl::commands().collect()),
        (Part::Popups, Popups::openers().collect()),
    ];
    let listed: usize = parts.iter().map(|(_, c)| c.len()).sum();
    assert_eq!(listed, KEYS.len(), "every key is some part's command");
    for (part, commands) in parts {
        for b in commands {
            let (mut app, rx) = app();
            settle(&mut app, &rx);
            assert_eq!(app.route(b.action), Some(part), "{}", b.keys);
        }
    }
}

#[test]
fn while_the_animation_is_on_it_takes_the_drives_keys() {
    let (mut app, rx) = app();
    settle(&mut app, &rx);
    assert_eq!(app.route(Action::Animate), Some(Part::Animation));
    assert!(app.animation().is_on());
    for action in [Action::Faster, Action::Slower, Action::Step, Action::Play] {
        assert_eq!(app.route(action), Some(Part::Animation), "{action:?}");
    }
    assert!(app.drive().robots().is_none());
}
