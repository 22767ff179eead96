//! Every colour and glyph of the TUI, in one place.
//!
//! Without colour (NO_COLOR) each element still reads: solvers by glyph,
//! obstacles by a shade character, the cursor by reversed video.

use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;

use evopath_engine::solver::Algorithm;

/// Colours on or off, Braille or ASCII lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Theme {
    pub color: bool,
    pub ascii: bool,
}

impl Theme {
    pub fn new(color: bool, ascii: bool) -> Self {
        Theme { color, ascii }
    }

    fn fg(&self, c: Color) -> Style {
        if self.color {
            Style::default().fg(c)
        } else {
            Style::default()
        }
    }

    /// Each solver's own colour.
    pub fn solver_color(&self, a: Algorithm) -> Color {
        if !self.color {
            return Color::Reset;
        }
        match a {
            Algorithm::Ps => Color::Cyan,
            Algorithm::Ga => Color::Yellow,
            Algorithm::Pso => Color::LightMagenta,
        }
    }

    pub fn solver(&self, a: Algorithm) -> Style {
        self.fg(self.solver_color(a))
    }

    /// A solver's path in ASCII mode: not its waypoint glyph, so that the
    /// waypoints stand out of the line.
    pub fn line_glyph(&self, a: Algorithm) -> char {
        match a {
            Algorithm::Ps => '*',
            Algorithm::Ga => '=',
            Algorithm::Pso => '~',
        }
    }

    /// Each solver's own glyph, for waypoints (and the chart's curves).
    pub fn glyph(&self, a: Algorithm) -> char {
        match a {
            Algorithm::Ps => 'o',
            Algorithm::Ga => 'x',
            Algorithm::Pso => '+',
        }
    }

    /// The canvas marker that draws a solver's path.
    pub fn marker(&self, a: Algorithm) -> Marker {
        if self.ascii {
            Marker::Custom(self.line_glyph(a))
        } else {
            Marker::Braille
        }
    }

    /// The character of an animated candidate.
    pub fn candidate(&self) -> char {
        if self.ascii { '.' } else { '•' }
    }

    /// The character that fills an obstacle cell.
    pub fn obstacle_fill(&self) -> char {
        if self.ascii {
            '#'
        } else if self.color {
            ' '
        } else {
            '▒'
        }
    }

    pub fn obstacle(&self) -> Style {
        if self.color {
            Style::default().bg(Color::DarkGray).fg(Color::Gray)
        } else {
            Style::default()
        }
    }

    /// Obstacles in half blocks (a character of 1 x 2 cells).
    pub fn obstacle_block(&self) -> Style {
        self.fg(Color::DarkGray)
    }

    /// Obstacles in Braille dots (a character of 2 x 4 cells or more).
    pub fn obstacle_dots(&self) -> Style {
        self.fg(Color::Gray)
    }

    /// The window's outline on the minimap.
    pub fn window_outline(&self) -> Style {
        self.fg(Color::LightYellow).add_modifier(Modifier::BOLD)
    }

    /// A block being dragged, where it would land.
    pub fn ghost(&self) -> Style {
        if self.color {
            Style::default().bg(Color::Blue).fg(Color::White)
        } else {
            Style::default().add_modifier(Modifier::REVERSED)
        }
    }

    pub fn ghost_fill(&self) -> char {
        if self.ascii { '%' } else { '░' }
    }

    pub fn free(&self) -> Style {
        self.fg(Color::DarkGray)
    }

    pub fn free_fill(&self) -> char {
        if self.ascii { '.' } else { '·' }
    }

    pub fn start(&self) -> Style {
        self.fg(Color::LightGreen).add_modifier(Modifier::BOLD)
    }

    pub fn target(&self) -> Style {
        self.fg(Color::LightRed).add_modifier(Modifier::BOLD)
    }

    pub fn cursor(&self) -> Style {
        Style::default().add_modifier(Modifier::REVERSED)
    }

    pub fn number(&self) -> Style {
        self.fg(Color::DarkGray)
    }

    pub fn border(&self) -> Style {
        self.fg(Color::Gray)
    }

    pub fn title(&self) -> Style {
        self.fg(Color::White).add_modifier(Modifier::BOLD)
    }

    pub fn title_bar(&self) -> Style {
        if self.color {
            Style::default().bg(Color::Blue).fg(Color::White)
        } else {
            Style::default().add_modifier(Modifier::REVERSED)
        }
    }

    pub fn status(&self) -> Style {
        self.fg(Color::LightYellow).add_modifier(Modifier::BOLD)
    }

    pub fn key(&self) -> Style {
        self.fg(Color::LightCyan).add_modifier(Modifier::BOLD)
    }

    pub fn key_text(&self) -> Style {
        self.fg(Color::Gray)
    }

    pub fn header(&self) -> Style {
        self.fg(Color::White)
            .add_modifier(Modifier::BOLD | Modifier::UNDERLINED)
    }

    /// The best objective and the fastest time.
    pub fn best(&self) -> Style {
        self.fg(Color::LightGreen).add_modifier(Modifier::BOLD)
    }

    pub fn infeasible(&self) -> Style {
        self.fg(Color::LightRed)
    }

    /// The colour of an infeasible path's dashes.
    pub fn infeasible_color(&self) -> Color {
        if self.color {
            Color::LightRed
        } else {
            Color::Reset
        }
    }

    /// How an infeasible path looks in the legend: dashes.
    pub fn infeasible_sample(&self) -> &'static str {
        if self.ascii { "! !" } else { "⠒ ⠒" }
    }

    /// The marker of an infeasible path's dashes in ASCII mode.
    pub fn infeasible_marker(&self) -> Marker {
        if self.ascii {
            Marker::Custom('!')
        } else {
            Marker::Braille
        }
    }

    pub fn planning(&self) -> Style {
        self.fg(Color::LightYellow).add_modifier(Modifier::ITALIC)
    }

    pub fn optimum(&self) -> Style {
        self.fg(Color::Gray)
    }

    pub fn optimum_color(&self) -> Color {
        if self.color {
            Color::Gray
        } else {
            Color::Reset
        }
    }

    pub fn selected(&self) -> Style {
        if self.color {
            Style::default().bg(Color::Blue).fg(Color::White)
        } else {
            Style::default().add_modifier(Modifier::REVERSED)
        }
    }

    /// The old value in a field about to be typed over: it stands out of
    /// the chosen row, as a selection does.
    pub fn old_value(&self) -> Style {
        if self.color {
            Style::default().bg(Color::Cyan).fg(Color::Black)
        } else {
            Style::default().add_modifier(Modifier::UNDERLINED)
        }
    }

    pub fn dialog(&self) -> Style {
        self.fg(Color::White)
    }

    pub fn warning(&self) -> Style {
        self.fg(Color::LightRed).add_modifier(Modifier::BOLD)
    }

    /// "planning" mark: an ellipsis, or three dots in ASCII mode.
    pub fn ellipsis(&self) -> &'static str {
        if self.ascii { "..." } else { "…" }
    }

    pub fn best_mark(&self) -> &'static str {
        "*"
    }

    /// A drive's robot.
    pub fn robot(&self) -> char {
        '@'
    }

    pub fn robot_style(&self, a: Algorithm) -> Style {
        if self.color {
            Style::default()
                .fg(Color::Black)
                .bg(self.solver_color(a))
                .add_modifier(Modifier::BOLD)
        } else {
            Style::default().add_modifier(Modifier::BOLD | Modifier::REVERSED)
        }
    }

    /// The path a robot has travelled: dots, so that it reads without
    /// colour too.
    pub fn trail_marker(&self) -> Marker {
        if self.ascii {
            Marker::Custom(':')
        } else {
            Marker::Dot
        }
    }

    pub fn trail_color(&self) -> Color {
        if self.color {
            Color::White
        } else {
            Color::Reset
        }
    }

    pub fn trail_sample(&self) -> &'static str {
        if self.ascii { "::" } else { "••" }
    }

    /// The plan before the current one, dimmed.
    pub fn previous_marker(&self) -> Marker {
        if self.ascii {
            Marker::Custom(',')
        } else {
            Marker::Braille
        }
    }

    pub fn previous_color(&self) -> Color {
        if self.color {
            Color::DarkGray
        } else {
            Color::Reset
        }
    }

    pub fn previous_sample(&self) -> &'static str {
        if self.ascii { ",," } else { "⠒⠒" }
    }

    /// An obstacle that moves on its own during a drive.
    pub fn mover(&self) -> Style {
        if self.color {
            Style::default().bg(Color::Gray).fg(Color::Black)
        } else {
            Style::default()
        }
    }

    pub fn mover_fill(&self) -> char {
        if self.ascii {
            '='
        } else if self.color {
            ' '
        } else {
            '▓'
        }
    }
}
