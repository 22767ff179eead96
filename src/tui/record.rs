//! `--record FILE.cast`: what the TUI writes to its terminal, kept as an
//! asciicast v2 file (a JSON header with the terminal's size, then one
//! `[seconds, "o", text]` line for each frame written), which
//! `asciinema play`, the asciinema web player and GIF converters replay.
//!
//! The terminal's writer ([`Screen`]) writes to the terminal first and
//! then hands the frame's bytes to a thread that writes the file, so that
//! recording never slows or changes what the screen shows. The file is
//! written beside its path and put there whole when the TUI ends, by a
//! quit or a signal ([`evopath_engine::save::Saving`]).

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, Sender};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use evopath_engine::save::Saving;

/// What the terminal's writer sends the recording thread.
enum Chunk {
    /// Bytes written, at this time since the recording began.
    Output(Duration, Vec<u8>),
    /// The terminal took a new size.
    Resize(Duration, u16, u16),
}

/// A recording asked for, not yet started: its file is open beside its
/// path (so that a folder that cannot take it is refused before the TUI
/// opens).
pub struct Cast {
    path: PathBuf,
    file: Saving,
}

impl Cast {
    /// Refuse a path that cannot take the file.
    pub fn begin(path: &Path) -> io::Result<Cast> {
        Ok(Cast {
            path: path.to_path_buf(),
            file: Saving::begin(path)?,
        })
    }

    /// Start recording a terminal of `width` x `height`: the header is
    /// written now; the writer sends the thread everything after.
    pub fn start(self, (width, height): (u16, u16)) -> io::Result<Recording> {
        let began = Instant::now();
        let mut out = BufWriter::new(self.file);
        let timestamp = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let header = serde_json::json!({
            "version": 2,
            "width": width,
            "height": height,
            "timestamp": timestamp,
            "env": {"TERM": std::env::var("TERM").unwrap_or_default()},
        });
        writeln!(out, "{header}")?;
        let (tx, rx) = mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("record".into())
            .spawn(move || write_events(out, rx))?;
        Ok(Recording {
            path: self.path,
            tx,
            began,
            thread,
        })
    }
}

/// A recording in progress: hand [`Recording::writer`]'s sender to the
/// terminal's writer, and [`Recording::finish`] when the TUI has ended.
pub struct Recording {
    path: PathBuf,
    tx: Sender<Chunk>,
    began: Instant,
    thread: JoinHandle<io::Result<()>>,
}

impl Recording {
    fn tap(&self) -> Tap {
        Tap {
            tx: self.tx.clone(),
            began: self.began,
        }
    }

    /// What tells the recording of a new size of the terminal.
    pub fn resizes(&self) -> Resizes {
        Resizes(self.tap())
    }

    /// Wait for the file to be written whole and put at its path (the
    /// terminal's writer must have been dropped).
    pub fn finish(self) -> io::Result<PathBuf> {
        drop(self.tx);
        match self.thread.join() {
            Ok(r) => r.map(|()| self.path),
            Err(_) => Err(io::Error::other("the recording thread failed")),
        }
    }
}

/// The writer's end of a recording.
struct Tap {
    tx: Sender<Chunk>,
    began: Instant,
}

/// The recording thread: one event line per chunk, text kept whole across
/// chunks (a character split between two writes goes with the second).
fn write_events(mut out: BufWriter<Saving>, rx: Receiver<Chunk>) -> io::Result<()> {
    let mut carry: Vec<u8> = Vec::new();
    let mut last = Duration::ZERO;
    for chunk in rx {
        match chunk {
            Chunk::Output(t, bytes) => {
                last = t;
                carry.extend_from_slice(&bytes);
                let text = take_text(&mut carry);
                if !text.is_empty() {
                    event(&mut out, t, "o", &text)?;
                }
            }
            Chunk::Resize(t, w, h) => {
                last = t;
                event(&mut out, t, "r", &format!("{w}x{h}"))?;
            }
        }
    }
    if !carry.is_empty() {
        let text = String::from_utf8_lossy(&carry).into_owned();
        event(&mut out, last, "o", &text)?;
    }
    out.into_inner().map_err(|e| e.into_error())?.finish()
}

fn event(out: &mut impl Write, t: Duration, kind: &str, text: &str) -> io::Result<()> {
    let seconds = (t.as_secs_f64() * 1e6).round() / 1e6;
    let line = serde_json::to_string(&(seconds, kind, text)).map_err(io::Error::other)?;
    writeln!(out, "{line}")
}

/// The text at the front of `bytes` up to an unfinished character at its
/// end (left in `bytes`); bytes that are not UTF-8 become U+FFFD.
fn take_text(bytes: &mut Vec<u8>) -> String {
    let mut text = String::new();
    let mut rest: &[u8] = bytes;
    loop {
        match std::str::from_utf8(rest) {
            Ok(s) => {
                text.push_str(s);
                rest = &[];
                break;
            }
            Err(e) => {
                let (good, after) = rest.split_at(e.valid_up_to());
                text.push_str(std::str::from_utf8(good).unwrap_or_default());
                match e.error_len() {
                    Some(n) => {
                        text.push('\u{FFFD}');
                        rest = &after[n..];
                    }
                    None => {
                        rest = after;
                        break;
                    }
                }
            }
        }
    }
    let left = rest.to_vec();
    *bytes = left;
    text
}

/// The TUI's terminal writer: everything goes to the terminal, and, while
/// recording, each frame (the bytes up to a flush) to the recording.
pub struct Screen<W: Write> {
    out: W,
    tap: Option<Tap>,
    pending: Vec<u8>,
}

impl<W: Write> Screen<W> {
    pub fn new(out: W, recording: Option<&Recording>) -> Self {
        Screen {
            out,
            tap: recording.map(Recording::tap),
            pending: Vec::new(),
        }
    }
}

/// Tells a recording of each new size of the terminal.
pub struct Resizes(Tap);

impl Resizes {
    pub fn resized(&self, width: u16, height: u16) {
        let tap = &self.0;
        let _ = tap
            .tx
            .send(Chunk::Resize(tap.began.elapsed(), width, height));
    }
}

impl<W: Write> Write for Screen<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.out.write(buf)?;
        if self.tap.is_some() {
            self.pending.extend_from_slice(&buf[..n]);
        }
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()?;
        if let Some(tap) = &self.tap
            && !self.pending.is_empty()
        {
            let bytes = std::mem::take(&mut self.pending);
            // A recording thread that has failed leaves the screen alone.
            let _ = tap.tx.send(Chunk::Output(tap.began.elapsed(), bytes));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_character_split_between_writes_goes_with_the_second() {
        let mut b = "a\u{2800}".as_bytes().to_vec();
        let tail = b.split_off(2); // "a" and the first byte of the Braille
        let mut carry = b;
        assert_eq!(take_text(&mut carry), "a");
        assert_eq!(carry.len(), 1);
        carry.extend_from_slice(&tail);
        assert_eq!(take_text(&mut carry), "\u{2800}");
        assert!(carry.is_empty());
        let mut bad = vec![b'x', 0xff, b'y'];
        assert_eq!(take_text(&mut bad), "x\u{FFFD}y");
    }
}
