//! The distance field of a grid: for every cell, how far its centre is
//! from the centre of the nearest obstacle cell (an exact Euclidean
//! distance transform, Felzenszwalb and Huttenlocher's two passes of lower
//! envelopes of parabolas). It bounds the clearance of a segment from
//! above, so that the exact clearance is found among the few obstacles
//! within that bound instead of among all of them.

/// Squared centre-to-centre distances to the nearest obstacle cell, in
/// cells; `u32::MAX` where the grid has no obstacle.
#[derive(Debug)]
pub(super) struct Field {
    width: usize,
    squared: Vec<u32>,
}

impl Field {
    /// The field of a `width` x `height` grid whose cell `i` (row * width
    /// + col) is an obstacle when `obstacle[i]`.
    pub(super) fn of(width: usize, height: usize, obstacle: &[bool]) -> Field {
        let far = f64::INFINITY;
        // Along each row, then along each column of the row results.
        let mut rows = vec![far; width * height];
        let mut line = vec![0.0; width.max(height)];
        let mut out = vec![0.0; width.max(height)];
        let mut work = Envelope::new(width.max(height));
        for r in 0..height {
            for c in 0..width {
                line[c] = if obstacle[r * width + c] { 0.0 } else { far };
            }
            work.transform(&line[..width], &mut out[..width]);
            rows[r * width..(r + 1) * width].copy_from_slice(&out[..width]);
        }
        let mut squared = vec![u32::MAX; width * height];
        for c in 0..width {
            for r in 0..height {
                line[r] = rows[r * width + c];
            }
            work.transform(&line[..height], &mut out[..height]);
            for r in 0..height {
                let d = out[r];
                squared[r * width + c] = if d.is_finite() { d as u32 } else { u32::MAX };
            }
        }
        Field { width, squared }
    }

    /// The distance from the centre of cell (col, row) to the centre of
    /// the nearest obstacle cell; infinite without obstacles.
    pub(super) fn at(&self, col: usize, row: usize) -> f64 {
        match self.squared[row * self.width + col] {
            u32::MAX => f64::INFINITY,
            d => f64::from(d).sqrt(),
        }
    }
}

/// The buffers of the one-dimensional transform.
struct Envelope {
    /// Positions of the parabolas of the lower envelope.
    v: Vec<usize>,
    /// Where each parabola of the envelope begins.
    z: Vec<f64>,
}

impl Envelope {
    fn new(n: usize) -> Self {
        Envelope {
            v: vec![0; n],
            z: vec![0.0; n + 1],
        }
    }

    /// `out[q]` = min over p of `(q - p)^2 + f[p]`, where `f` is 0 or
    /// infinite (the values are then exact integers).
    fn transform(&mut self, f: &[f64], out: &mut [f64]) {
        let n = f.len();
        let first = f.iter().position(|x| x.is_finite());
        let Some(first) = first else {
            out[..n].fill(f64::INFINITY);
            return;
        };
        let (v, z) = (&mut self.v, &mut self.z);
        let mut k = 0;
        v[0] = first;
        z[0] = f64::NEG_INFINITY;
        z[1] = f64::INFINITY;
        let sq = |x: usize| (x * x) as f64;
        for q in first + 1..n {
            if !f[q].is_finite() {
                continue;
            }
            loop {
                let p = v[k];
                let s = ((f[q] + sq(q)) - (f[p] + sq(p))) / (2.0 * (q as f64 - p as f64));
                if s <= z[k] && k > 0 {
                    k -= 1;
                    continue;
                }
                if s <= z[k] {
                    // k == 0: the new parabola replaces the first.
                    v[0] = q;
                    z[1] = f64::INFINITY;
                    break;
                }
                k += 1;
                v[k] = q;
                z[k] = s;
                z[k + 1] = f64::INFINITY;
                break;
            }
        }
        let mut k = 0;
        for (q, o) in out.iter_mut().enumerate().take(n) {
            while z[k + 1] < q as f64 {
                k += 1;
            }
            let p = v[k];
            let d = q as f64 - p as f64;
            *o = d * d + f[p];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_field_is_the_distance_to_the_nearest_obstacle_centre() {
        let (w, h) = (9, 7);
        let mut obstacle = vec![false; w * h];
        for i in [3, 17, 40, 62] {
            obstacle[i] = true;
        }
        let field = Field::of(w, h, &obstacle);
        for r in 0..h {
            for c in 0..w {
                let want = (0..w * h)
                    .filter(|&i| obstacle[i])
                    .map(|i| {
                        let (dc, dr) = ((i % w) as f64 - c as f64, (i / w) as f64 - r as f64);
                        (dc * dc + dr * dr).sqrt()
                    })
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(field.at(c, r), want, "({c}, {r})");
            }
        }
        let empty = Field::of(4, 3, &[false; 12]);
        assert_eq!(empty.at(2, 1), f64::INFINITY);
    }
}
