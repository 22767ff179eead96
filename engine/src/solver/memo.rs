//! The costs of cell tuples already evaluated, for problems whose cost is
//! constant on unit cells (cell mode): a vector in a tuple of cells seen
//! before is answered from memory.

use rustc_hash::FxHashMap;

use super::Cost;
use super::bounds::floor;

/// Costs by cell tuple: the tuple packed into one integer in mixed radix,
/// or, where the tuples do not fit in 128 bits (many waypoints on a large
/// map), kept whole.
pub(crate) struct CellMemo {
    seen: FxHashMap<u128, Cost>,
    /// Whole tuples, when they do not pack (`packed` is false).
    wide: FxHashMap<Box<[u32]>, Cost>,
    /// Every tuple packs into 128 bits.
    packed: bool,
    /// Per coordinate: the first cell, the last cell and the number of cells.
    axes: Vec<(f64, f64, u128)>,
    /// Every key fits in 64 bits.
    narrow: bool,
    /// Every axis starts at 0 (its first cell is [0, 1)).
    zero_based: bool,
}

impl CellMemo {
    /// A memo for the box [lower, upper] (None if an axis has no cell or
    /// more than 1e9).
    pub(crate) fn new(lower: &[f64], upper: &[f64]) -> Option<CellMemo> {
        let mut axes = Vec::with_capacity(lower.len());
        let mut product: Option<u128> = Some(1);
        for (l, h) in lower.iter().zip(upper) {
            let (first, last) = (floor(*l), floor((h - 1.0).max(*l)));
            let cells = last - first + 1.0;
            if !(1.0..=1e9).contains(&cells) {
                return None;
            }
            product = product.and_then(|p| p.checked_mul(cells as u128));
            axes.push((first, last, cells as u128));
        }
        let mut seen = FxHashMap::default();
        seen.reserve(4096);
        Some(CellMemo {
            seen,
            wide: FxHashMap::default(),
            packed: product.is_some(),
            narrow: product.is_some_and(|p| p <= u64::MAX as u128),
            zero_based: axes.iter().all(|a| a.0 == 0.0),
            axes,
        })
    }

    /// The tuple of cells of `z` (NaN and points outside the box count as
    /// the nearest cell of the box).
    pub(crate) fn key(&self, z: &[f64]) -> Key {
        if !self.packed {
            let cells = z
                .iter()
                .zip(&self.axes)
                .map(|(x, &(first, last, _))| {
                    let v = if x.is_nan() { first } else { floor(*x) };
                    (v.clamp(first, last) - first) as u32
                })
                .collect();
            return Key::Whole(cells);
        }
        Key::Packed(self.packed_key(z))
    }

    /// The tuple packed into one integer in mixed radix.
    fn packed_key(&self, z: &[f64]) -> u128 {
        let cell = |x: &f64, first: f64, last: f64| {
            let v = if x.is_nan() { first } else { floor(*x) };
            (v.clamp(first, last) - first) as u64
        };
        if self.narrow && self.zero_based {
            // Every axis starts at cell 0: `as u64` truncates (floor for
            // x >= 0) and saturates negatives and NaN to 0, as above.
            let mut key: u64 = 0;
            for (x, &(_, _, cells)) in z.iter().zip(&self.axes) {
                let cells = cells as u64;
                key = key * cells + (*x as u64).min(cells - 1);
            }
            key as u128
        } else if self.narrow {
            // The same number in 64-bit arithmetic (cheaper).
            let mut key: u64 = 0;
            for (x, &(first, last, cells)) in z.iter().zip(&self.axes) {
                key = key * cells as u64 + cell(x, first, last);
            }
            key as u128
        } else {
            let mut key: u128 = 0;
            for (x, &(first, last, cells)) in z.iter().zip(&self.axes) {
                key = key * cells + cell(x, first, last) as u128;
            }
            key
        }
    }

    pub(crate) fn get(&self, key: &Key) -> Option<Cost> {
        match key {
            Key::Packed(k) => self.seen.get(k).copied(),
            Key::Whole(k) => self.wide.get(k).copied(),
        }
    }

    pub(crate) fn insert(&mut self, key: Key, cost: Cost) {
        match key {
            Key::Packed(k) => {
                self.seen.insert(k, cost);
            }
            Key::Whole(k) => {
                self.wide.insert(k, cost);
            }
        }
    }
}

/// A tuple of cells as the memo keeps it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Key {
    Packed(u128),
    Whole(Box<[u32]>),
}
