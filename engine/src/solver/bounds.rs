//! Utilities on the box of a problem's decision vector: the fast floor,
//! snapping to the centres of unit cells and clamping into the box.

/// floor() without a libm call (exact for |x| < 2^52, and on the bounds
/// the solvers use).
#[inline]
pub(crate) fn floor(x: f64) -> f64 {
    if x.abs() >= 4_503_599_627_370_496.0 {
        return x.floor();
    }
    let t = x as i64 as f64;
    if t > x { t - 1.0 } else { t }
}

/// Snap a vector to the centres of the unit cells of its coordinates (for
/// problems whose cost is constant on each cell, docs/model.md, paths and the decision vector).
pub fn snap_to_cells(z: &mut [f64], lower: &[f64], upper: &[f64]) {
    for ((x, lo), hi) in z.iter_mut().zip(lower).zip(upper) {
        let top = (hi - 1.0).max(*lo);
        let v = if x.is_finite() { *x } else { *lo };
        *x = v.floor().clamp(lo.floor(), top.floor()) + 0.5;
    }
}

/// Clamp a vector into the box, mapping NaN to the lower bound.
pub fn clamp_into(z: &mut [f64], lower: &[f64], upper: &[f64]) {
    for ((x, lo), hi) in z.iter_mut().zip(lower).zip(upper) {
        *x = if x.is_nan() { *lo } else { x.clamp(*lo, *hi) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_floor_matches_floor() {
        for x in [
            -2.5, -1.0, -0.5, -0.0, 0.0, 0.3, 1.0, 9.999, 10.0, 1e17, -1e17,
        ] {
            assert_eq!(floor(x), x.floor(), "{x}");
        }
    }
}
