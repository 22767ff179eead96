//! RGB frames to an animated GIF: one global palette (the figures' own
//! colours exactly, then a colour cube and greys), each frame only the
//! rectangle that changed since the one before, the last one held.

use std::borrow::Cow;

use rustc_hash::FxHashMap;

use super::AnimationError;
use crate::figure::{self, OBSTACLE};
use crate::solver::Algorithm;

/// The colours every figure draws with, so that they keep their exact
/// values in the GIF (the tests read obstacles and labels back from it).
fn exact_colours() -> Vec<(u8, u8, u8)> {
    let mut out = vec![
        (255, 255, 255),
        (0, 0, 0),
        (OBSTACLE.0, OBSTACLE.1, OBSTACLE.2),
        (215, 215, 215),
        (150, 150, 150),
    ];
    for a in Algorithm::ALL {
        let (r, g, b) = figure::solver_rgb(a);
        out.push((r, g, b));
        // The solver's colour over white at the alphas the frames use.
        for alpha in [0.15, 0.3, 0.5, 0.7] {
            let mix = |c: u8| (f64::from(c) * alpha + 255.0 * (1.0 - alpha)).round() as u8;
            out.push((mix(r), mix(g), mix(b)));
        }
    }
    out
}

/// 256 colours: the exact ones, a 6 x 6 x 6 cube, greys in between.
fn palette() -> Vec<(u8, u8, u8)> {
    let mut p = exact_colours();
    let levels = [0u8, 51, 102, 153, 204, 255];
    for r in levels {
        for g in levels {
            for b in levels {
                if !p.contains(&(r, g, b)) {
                    p.push((r, g, b));
                }
            }
        }
    }
    let mut v = 8u16;
    while p.len() < 256 {
        let c = (v.min(255) as u8, v.min(255) as u8, v.min(255) as u8);
        if !p.contains(&c) {
            p.push(c);
        }
        v += 6;
    }
    p.truncate(256);
    p
}

/// The nearest palette entry of each colour seen, remembered.
struct Quantizer {
    palette: Vec<(u8, u8, u8)>,
    seen: FxHashMap<u32, u8>,
}

impl Quantizer {
    fn new() -> Self {
        Quantizer {
            palette: palette(),
            seen: FxHashMap::default(),
        }
    }

    fn index(&mut self, r: u8, g: u8, b: u8) -> u8 {
        let key = (u32::from(r) << 16) | (u32::from(g) << 8) | u32::from(b);
        if let Some(&i) = self.seen.get(&key) {
            return i;
        }
        let d = |&(pr, pg, pb): &(u8, u8, u8)| {
            let dr = i32::from(pr) - i32::from(r);
            let dg = i32::from(pg) - i32::from(g);
            let db = i32::from(pb) - i32::from(b);
            3 * dr * dr + 4 * dg * dg + 2 * db * db
        };
        let i = (0..self.palette.len())
            .min_by_key(|&i| d(&self.palette[i]))
            .unwrap_or(0) as u8;
        self.seen.insert(key, i);
        i
    }

    /// An RGB buffer as palette indices.
    fn indices(&mut self, rgb: &[u8]) -> Vec<u8> {
        let mut out = Vec::with_capacity(rgb.len() / 3);
        let mut last: Option<([u8; 3], u8)> = None;
        for px in rgb.chunks_exact(3) {
            let c = [px[0], px[1], px[2]];
            let i = match last {
                Some((l, i)) if l == c => i,
                _ => self.index(c[0], c[1], c[2]),
            };
            last = Some((c, i));
            out.push(i);
        }
        out
    }

    fn flat(&self) -> Vec<u8> {
        self.palette
            .iter()
            .flat_map(|&(r, g, b)| [r, g, b])
            .collect()
    }
}

/// An animated GIF being written, frame by frame.
pub(super) struct GifWriter {
    encoder: gif::Encoder<Vec<u8>>,
    size: (u16, u16),
    quantizer: Quantizer,
    /// The canvas as the viewer shows it after the frames written so far.
    shown: Option<Vec<u8>>,
    /// The newest frame: written when the next comes (or at the end, held).
    pending: Option<Vec<u8>>,
    delay: u16,
    frames: usize,
}

fn encoding(e: gif::EncodingError) -> AnimationError {
    AnimationError::Encode(e.to_string())
}

impl GifWriter {
    /// A GIF of `size` pixels, each frame shown `delay` hundredths of a
    /// second, looping.
    pub(super) fn new(size: (u32, u32), delay: u16) -> Result<Self, AnimationError> {
        let (w, h) = (size.0 as u16, size.1 as u16);
        let quantizer = Quantizer::new();
        let mut encoder =
            gif::Encoder::new(Vec::new(), w, h, &quantizer.flat()).map_err(encoding)?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(encoding)?;
        Ok(GifWriter {
            encoder,
            size: (w, h),
            quantizer,
            shown: None,
            pending: None,
            delay,
            frames: 0,
        })
    }

    /// Add a frame: RGB, row by row, of the GIF's size.
    pub(super) fn push(&mut self, rgb: &[u8]) -> Result<(), AnimationError> {
        let indices = self.quantizer.indices(rgb);
        if let Some(previous) = self.pending.replace(indices) {
            self.write(previous, self.delay)?;
        }
        Ok(())
    }

    /// Write the last frame, held for at least `hold` hundredths of a
    /// second; the GIF's bytes and its number of frames.
    pub(super) fn finish(mut self, hold: u16) -> Result<(Vec<u8>, usize), AnimationError> {
        if let Some(last) = self.pending.take() {
            self.write(last, self.delay.max(hold))?;
        }
        let frames = self.frames;
        Ok((self.encoder.into_inner().map_err(encoding)?, frames))
    }

    /// Write `indices` as the part of it that differs from what is shown.
    fn write(&mut self, indices: Vec<u8>, delay: u16) -> Result<(), AnimationError> {
        let (w, h) = (usize::from(self.size.0), usize::from(self.size.1));
        let (left, top, right, bottom) = match &self.shown {
            None => (0, 0, w, h),
            Some(shown) => changed(shown, &indices, w, h).unwrap_or((0, 0, 1, 1)),
        };
        let mut part = Vec::with_capacity((right - left) * (bottom - top));
        for y in top..bottom {
            part.extend_from_slice(&indices[y * w + left..y * w + right]);
        }
        let frame = gif::Frame {
            delay,
            dispose: gif::DisposalMethod::Keep,
            left: left as u16,
            top: top as u16,
            width: (right - left) as u16,
            height: (bottom - top) as u16,
            buffer: Cow::Owned(part),
            ..gif::Frame::default()
        };
        self.encoder.write_frame(&frame).map_err(encoding)?;
        self.shown = Some(indices);
        self.frames += 1;
        Ok(())
    }
}

/// The smallest rectangle (left, top, right, bottom; right and bottom
/// excluded) outside which `a` and `b` agree; None if they are equal.
fn changed(a: &[u8], b: &[u8], w: usize, h: usize) -> Option<(usize, usize, usize, usize)> {
    let row_differs = |y: usize| a[y * w..(y + 1) * w] != b[y * w..(y + 1) * w];
    let top = (0..h).find(|&y| row_differs(y))?;
    let bottom = (0..h).rev().find(|&y| row_differs(y))? + 1;
    let column_differs = |x: usize| (top..bottom).any(|y| a[y * w + x] != b[y * w + x]);
    let left = (0..w).find(|&x| column_differs(x))?;
    let right = (0..w).rev().find(|&x| column_differs(x))? + 1;
    Some((left, top, right, bottom))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_figure_colours_are_in_the_palette_exactly() {
        let mut q = Quantizer::new();
        for (r, g, b) in exact_colours() {
            let i = q.index(r, g, b) as usize;
            assert_eq!(q.palette[i], (r, g, b));
        }
        assert_eq!(q.palette.len(), 256);
    }

    #[test]
    fn only_the_changed_rectangle_is_found() {
        let a = vec![0u8; 20];
        let mut b = a.clone();
        b[5 * 2 + 1] = 1; // (x 1, y 2) of a 5 x 4 picture
        b[5 * 3 + 3] = 1; // (x 3, y 3)
        assert_eq!(changed(&a, &b, 5, 4), Some((1, 2, 4, 4)));
        assert_eq!(changed(&a, &a, 5, 4), None);
    }
}
