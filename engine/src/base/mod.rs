//! Layer 0: what every other layer uses (points and squares, numbers read
//! from files, text made safe to print).

pub mod geometry;
pub(crate) mod number;
pub mod text;
