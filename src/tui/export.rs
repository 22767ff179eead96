//! What the screen shows, as an SVG picture (plotters): every cell's
//! background, and its text in words placed at their columns, in the
//! colours of a dark terminal.

use plotters::prelude::*;
use plotters::style::Color as _;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use ratatui::buffer::Buffer;
use ratatui::style::{Color, Modifier};

/// Width and height of one terminal cell in the picture, in pixels.
const CELL: (u32, u32) = (9, 18);
/// The terminal's own background and text colours.
const BACKGROUND: (u8, u8, u8) = (24, 24, 24);
const FOREGROUND: (u8, u8, u8) = (215, 215, 215);

/// A terminal colour as RGB (the xterm palette for named and indexed
/// colours); None for the terminal's default.
fn rgb(c: Color) -> Option<(u8, u8, u8)> {
    Some(match c {
        Color::Reset => return None,
        Color::Black => (0, 0, 0),
        Color::Red => (205, 0, 0),
        Color::Green => (0, 205, 0),
        Color::Yellow => (205, 205, 0),
        Color::Blue => (0, 0, 238),
        Color::Magenta => (205, 0, 205),
        Color::Cyan => (0, 205, 205),
        Color::Gray => (229, 229, 229),
        Color::DarkGray => (127, 127, 127),
        Color::LightRed => (255, 0, 0),
        Color::LightGreen => (0, 255, 0),
        Color::LightYellow => (255, 255, 0),
        Color::LightBlue => (92, 92, 255),
        Color::LightMagenta => (255, 0, 255),
        Color::LightCyan => (0, 255, 255),
        Color::White => (255, 255, 255),
        Color::Rgb(r, g, b) => (r, g, b),
        Color::Indexed(i) => indexed(i),
    })
}

/// The xterm 256-colour palette.
fn indexed(i: u8) -> (u8, u8, u8) {
    const BASE: [Color; 16] = [
        Color::Black,
        Color::Red,
        Color::Green,
        Color::Yellow,
        Color::Blue,
        Color::Magenta,
        Color::Cyan,
        Color::Gray,
        Color::DarkGray,
        Color::LightRed,
        Color::LightGreen,
        Color::LightYellow,
        Color::LightBlue,
        Color::LightMagenta,
        Color::LightCyan,
        Color::White,
    ];
    match i {
        0..=15 => rgb(BASE[i as usize]).unwrap_or(FOREGROUND),
        16..=231 => {
            let k = i - 16;
            let level = |v: u8| if v == 0 { 0 } else { 55 + 40 * v };
            (level(k / 36), level((k / 6) % 6), level(k % 6))
        }
        _ => {
            let v = 8 + 10 * (i - 232);
            (v, v, v)
        }
    }
}

fn colour((r, g, b): (u8, u8, u8)) -> RGBColor {
    RGBColor(r, g, b)
}

/// One cell's colours after `REVERSED`.
fn colours(cell: &ratatui::buffer::Cell) -> ((u8, u8, u8), (u8, u8, u8)) {
    let fg = rgb(cell.fg).unwrap_or(FOREGROUND);
    let bg = rgb(cell.bg).unwrap_or(BACKGROUND);
    if cell.modifier.contains(Modifier::REVERSED) {
        (bg, fg)
    } else {
        (fg, bg)
    }
}

/// The picture being drawn.
type Picture<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The picture's pixel position of the buffer cell at column `x`, row `y`.
fn at(area: ratatui::layout::Rect, x: u16, y: u16) -> (i32, i32) {
    (
        i32::from(x - area.x) * CELL.0 as i32,
        i32::from(y - area.y) * CELL.1 as i32,
    )
}

/// The buffer as an SVG document, or the drawing error.
pub fn buffer_svg(buffer: &Buffer) -> Result<String, String> {
    evopath_engine::figure::register_fonts();
    let area = buffer.area;
    let (w, h) = (u32::from(area.width), u32::from(area.height));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w * CELL.0, h * CELL.1)).into_drawing_area();
        root.fill(&colour(BACKGROUND)).map_err(|e| e.to_string())?;
        for y in area.top()..area.bottom() {
            backgrounds(&root, buffer, y)?;
            words(&root, buffer, y)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// Row `y`'s backgrounds: runs of one colour as one rectangle.
fn backgrounds(root: &Picture, buffer: &Buffer, y: u16) -> Result<(), String> {
    let area = buffer.area;
    let mut x = area.left();
    while x < area.right() {
        let bg = colours(&buffer[(x, y)]).1;
        let start = x;
        while x < area.right() && colours(&buffer[(x, y)]).1 == bg {
            x += 1;
        }
        if bg != BACKGROUND {
            let (x0, y0) = at(area, start, y);
            let (x1, _) = at(area, x, y);
            root.draw(&Rectangle::new(
                [(x0, y0), (x1, y0 + CELL.1 as i32)],
                colour(bg).filled(),
            ))
            .map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

/// Row `y`'s text: words of one colour and weight, each at its column.
fn words(root: &Picture, buffer: &Buffer, y: u16) -> Result<(), String> {
    let area = buffer.area;
    let mut x = area.left();
    while x < area.right() {
        let cell = &buffer[(x, y)];
        if cell.symbol().trim().is_empty() {
            x += 1;
            continue;
        }
        let (fg, _) = colours(cell);
        let bold = cell.modifier.contains(Modifier::BOLD);
        let start = x;
        let mut word = String::new();
        // ASCII words in one element; any other glyph (box lines, Braille)
        // alone at its cell, since fonts differ in how wide they draw them.
        while x < area.right() {
            let c = &buffer[(x, y)];
            let ascii = c.symbol().is_ascii();
            if c.symbol().trim().is_empty()
                || colours(c).0 != fg
                || c.modifier.contains(Modifier::BOLD) != bold
                || (!word.is_empty() && (!ascii || !word.is_ascii()))
            {
                break;
            }
            word.push_str(c.symbol());
            x += 1;
        }
        let (x0, y0) = at(area, start, y);
        // A monospace glyph advances 0.6 em: one cell a glyph, so that a
        // word ends where its cells end.
        let style = ("monospace", f64::from(CELL.0) / 0.6)
            .into_font()
            .style(if bold {
                FontStyle::Bold
            } else {
                FontStyle::Normal
            })
            .color(&colour(fg))
            .pos(Pos::new(HPos::Left, VPos::Center));
        // What the screen shows is escaped already; anything unprintable
        // left is dropped, so the SVG stays well-formed XML.
        word.retain(|c| !evopath_engine::text::is_unprintable(c));
        root.draw(&Text::new(word, (x0, y0 + CELL.1 as i32 / 2), style))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The first `<stem>-screen-N.svg` (N = 1, 2, ...) in `dir` that does not
/// exist: an export never replaces a file.
pub fn free_name(dir: &std::path::Path, stem: &str) -> std::path::PathBuf {
    (1..)
        .map(|n| dir.join(format!("{stem}-screen-{n}.svg")))
        .find(|p| std::fs::symlink_metadata(p).is_err())
        .unwrap_or_else(|| dir.join(format!("{stem}-screen.svg")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::layout::Rect;
    use ratatui::style::Style;

    #[test]
    fn words_and_backgrounds_keep_their_place_and_colour() {
        let mut buf = Buffer::empty(Rect::new(0, 0, 20, 2));
        buf.set_string(1, 0, "PS path", Style::default().fg(Color::Cyan));
        buf.set_string(0, 1, "  ", Style::default().bg(Color::Blue));
        let svg = buffer_svg(&buf).unwrap();
        assert!(svg.contains(">\nPS\n</text>"), "{svg}");
        assert!(svg.contains(">\npath\n</text>"), "{svg}");
        assert!(svg.contains("fill=\"#00CDCD\""), "cyan text");
        assert!(svg.contains("width=\"18\" height=\"18\""), "two blue cells");
        assert!(svg.contains("x=\"36\""), "the second word at column 4");
        assert_eq!(indexed(196), (255, 0, 0));
        assert_eq!(indexed(244), (128, 128, 128));
    }
}
