//! Layer 1: what every other layer uses (points and squares, numbers read
//! from files, text made safe to print, files saved whole).

pub mod geometry;
pub mod number;
pub mod save;
pub mod text;
