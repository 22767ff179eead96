//! The genetic operators of section III.B: chromosome coding (binary, Gray,
//! real), selection, crossover and mutation.

// Genes, bounds and decoded values are parallel arrays: index loops read best.
#![allow(clippy::needless_range_loop)]

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::{Cost, Ranking};
use serde::{Deserialize, Serialize};

/// How a chromosome encodes the decision vector.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Encoding {
    /// `bits` plain binary bits per coordinate (the paper).
    #[default]
    Binary,
    /// `bits` Gray-coded bits per coordinate: neighbouring values differ in
    /// one bit.
    Gray,
    /// Real-coded genes with SBX crossover and polynomial mutation (Deb and
    /// Agrawal). An extension: not in the paper.
    Real,
}

/// Encodes decision vectors as chromosomes and applies the variation
/// operators. With binary and Gray coding each coordinate is one word of
/// `bits` bits whose value k in 0..=2^bits-1 decodes uniformly onto the
/// bounds: lo + (hi - lo) k / (2^bits - 1).
#[derive(Clone, Copy, Debug)]
pub struct Coding {
    encoding: Encoding,
    bits: u32,
    mask: u64,
}

/// Bounds and a distribution index, for the real-coded operators.
pub type Box3<'a> = (&'a [f64], &'a [f64], f64);

impl Coding {
    pub fn new(encoding: Encoding, bits: u32) -> Self {
        let bits = bits.clamp(1, 52);
        Coding {
            encoding,
            bits,
            mask: (1u64 << bits) - 1,
        }
    }

    /// Bits (or real genes) per coordinate.
    pub fn genes_per_coordinate(&self) -> u32 {
        match self.encoding {
            Encoding::Real => 1,
            _ => self.bits,
        }
    }

    fn decode_word(&self, word: u64, lo: f64, hi: f64) -> f64 {
        let k = match self.encoding {
            Encoding::Gray => gray_to_binary(word & self.mask),
            _ => word & self.mask,
        };
        lo + (hi - lo) * (k as f64 / self.mask as f64)
    }

    fn decode(&self, genes: &[u64], lo: &[f64], hi: &[f64], out: &mut [f64]) {
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.decode_word(genes[j], lo[j], hi[j]);
        }
    }

    /// The chromosome nearest to `z` (real coding: `z` itself).
    pub fn encode(&self, z: &[f64], lo: &[f64], hi: &[f64], genes: &mut [u64], out: &mut [f64]) {
        if self.encoding == Encoding::Real {
            out.copy_from_slice(z);
            return;
        }
        for j in 0..z.len() {
            let span = hi[j] - lo[j];
            let t = if span > 0.0 {
                (z[j] - lo[j]) / span
            } else {
                0.0
            };
            let k = (t * self.mask as f64).round().clamp(0.0, self.mask as f64) as u64;
            genes[j] = match self.encoding {
                Encoding::Gray => k ^ (k >> 1),
                _ => k,
            };
        }
        self.decode(genes, lo, hi, out);
    }

    /// A uniformly random chromosome.
    pub fn random(
        &self,
        rng: &mut ChaCha8Rng,
        lo: &[f64],
        hi: &[f64],
        genes: &mut [u64],
        out: &mut [f64],
    ) {
        if self.encoding == Encoding::Real {
            for j in 0..out.len() {
                out[j] = lo[j] + (hi[j] - lo[j]) * rng.random::<f64>();
            }
            return;
        }
        for g in genes.iter_mut() {
            *g = rng.random::<u64>() & self.mask;
        }
        self.decode(genes, lo, hi, out);
    }

    /// Redraws coordinate `j` uniformly at random (all of its bits, or the
    /// real gene) and decodes it; the other coordinates are left as they are.
    pub fn redraw(
        &self,
        rng: &mut ChaCha8Rng,
        j: usize,
        (lo, hi): (&[f64], &[f64]),
        genes: &mut [u64],
        out: &mut [f64],
    ) {
        if self.encoding == Encoding::Real {
            out[j] = lo[j] + (hi[j] - lo[j]) * rng.random::<f64>();
            return;
        }
        genes[j] = rng.random::<u64>() & self.mask;
        out[j] = self.decode_word(genes[j], lo[j], hi[j]);
    }

    /// One child of two parents: single-point crossover of the whole bit
    /// string (binary, Gray), or SBX per variable (real). With `decode`
    /// false a binary or Gray child's decoded values are left stale (for a
    /// child that [`Coding::mutate`] decodes next).
    pub fn crossover(
        &self,
        rng: &mut ChaCha8Rng,
        a: (&[u64], &[f64]),
        b: (&[u64], &[f64]),
        child: (&mut [u64], &mut [f64]),
        (lo, hi, eta): Box3<'_>,
        decode: bool,
    ) {
        let (genes, out) = child;
        if self.encoding == Encoding::Real {
            for j in 0..out.len() {
                out[j] = if rng.random::<f64>() < 0.5 {
                    sbx(rng, a.1[j], b.1[j], eta).clamp(lo[j], hi[j])
                } else {
                    a.1[j]
                };
            }
            return;
        }
        let bits = self.bits as usize;
        let total = bits * genes.len();
        let cut = if total > 1 {
            rng.random_range(1..total)
        } else {
            total
        };
        for j in 0..genes.len() {
            let first = j * bits;
            genes[j] = if first + bits <= cut {
                a.0[j]
            } else if first >= cut {
                b.0[j]
            } else {
                let low = (1u64 << (cut - first)) - 1;
                (a.0[j] & low) | (b.0[j] & !low & self.mask)
            };
        }
        if decode {
            self.decode(genes, lo, hi, out);
        }
    }

    /// Bit-flip mutation with probability `rate` per bit (binary, Gray), or
    /// polynomial mutation with probability `rate` per gene (real).
    pub fn mutate(
        &self,
        rng: &mut ChaCha8Rng,
        rate: f64,
        child: (&mut [u64], &mut [f64]),
        (lo, hi, eta): Box3<'_>,
    ) {
        let (genes, out) = child;
        if self.encoding == Encoding::Real {
            for j in 0..out.len() {
                if rng.random::<f64>() < rate {
                    out[j] = polynomial(rng, out[j], lo[j], hi[j], eta);
                }
            }
            return;
        }
        // Flip each of the bits with probability `rate`: jump from flip to
        // flip with geometric gaps, one random number per flip.
        let bits = self.bits as usize;
        let total = bits * genes.len();
        if rate >= 1.0 {
            for g in genes.iter_mut() {
                *g ^= self.mask;
            }
        } else if rate > 0.0 {
            let scale = 1.0 / (1.0 - rate).ln();
            let mut pos = 0usize;
            loop {
                let u: f64 = rng.random();
                let gap = ((1.0 - u).ln() * scale).floor();
                // ln(1 - u) is in (-inf, 0], so gap is in [0, +inf]; a gap
                // past the end (or a NaN from a degenerate rate) stops.
                if gap.is_nan() || gap >= (total - pos) as f64 {
                    break;
                }
                pos += gap as usize;
                genes[pos / bits] ^= 1 << (pos % bits);
                pos += 1;
                if pos >= total {
                    break;
                }
            }
        }
        self.decode(genes, lo, hi, out);
    }
}

fn gray_to_binary(mut g: u64) -> u64 {
    let mut shift = 1;
    while shift < 64 {
        g ^= g >> shift;
        shift <<= 1;
    }
    g
}

/// Simulated binary crossover (Deb and Agrawal 1995): one of the two
/// children, chosen at random.
fn sbx(rng: &mut ChaCha8Rng, x1: f64, x2: f64, eta: f64) -> f64 {
    let u: f64 = rng.random();
    let beta = if u <= 0.5 {
        (2.0 * u).powf(1.0 / (eta + 1.0))
    } else {
        (1.0 / (2.0 * (1.0 - u))).powf(1.0 / (eta + 1.0))
    };
    let (c1, c2) = (
        0.5 * ((1.0 + beta) * x1 + (1.0 - beta) * x2),
        0.5 * ((1.0 - beta) * x1 + (1.0 + beta) * x2),
    );
    if rng.random::<f64>() < 0.5 { c1 } else { c2 }
}

/// Polynomial mutation (Deb and Goyal 1996) of one gene, kept in bounds.
fn polynomial(rng: &mut ChaCha8Rng, x: f64, lo: f64, hi: f64, eta: f64) -> f64 {
    let u: f64 = rng.random();
    let delta = if u < 0.5 {
        (2.0 * u).powf(1.0 / (eta + 1.0)) - 1.0
    } else {
        1.0 - (2.0 * (1.0 - u)).powf(1.0 / (eta + 1.0))
    };
    (x + delta * (hi - lo)).clamp(lo, hi)
}

/// Stochastic uniform selection over rank-scaled expectations (MATLAB's
/// defaults): the individual of rank r (1 = best) expects 1/sqrt(r) shares;
/// `wanted` evenly spaced pointers with one random offset pick the parents,
/// which are then shuffled so that crossover pairs are random.
pub fn stochastic_uniform(
    order: &[usize],
    wanted: usize,
    rng: &mut ChaCha8Rng,
    out: &mut Vec<usize>,
) {
    out.clear();
    if wanted == 0 || order.is_empty() {
        return;
    }
    let total: f64 = (1..=order.len()).map(|r| 1.0 / (r as f64).sqrt()).sum();
    let step = total / wanted as f64;
    let mut pointer = rng.random::<f64>() * step;
    let mut cumulative = 0.0;
    let mut r = 0;
    while out.len() < wanted {
        let share = 1.0 / ((r + 1) as f64).sqrt();
        if pointer < cumulative + share || r + 1 == order.len() {
            out.push(order[r]);
            pointer += step;
        } else {
            cumulative += share;
            r += 1;
        }
    }
    shuffle(out, rng);
}

/// Tournament selection: each parent is the best of `size` random draws.
pub fn tournament(
    costs: &[Cost],
    ranking: Ranking,
    size: usize,
    wanted: usize,
    rng: &mut ChaCha8Rng,
    out: &mut Vec<usize>,
) {
    out.clear();
    for _ in 0..wanted {
        let mut best = rng.random_range(0..costs.len());
        for _ in 1..size {
            let c = rng.random_range(0..costs.len());
            if costs[c].better(&costs[best], ranking) {
                best = c;
            }
        }
        out.push(best);
    }
}

fn shuffle(v: &mut [usize], rng: &mut ChaCha8Rng) {
    for i in (1..v.len()).rev() {
        let j = rng.random_range(0..=i);
        v.swap(i, j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn gray_round_trip() {
        for k in 0..1024u64 {
            assert_eq!(gray_to_binary(k ^ (k >> 1)), k);
        }
    }

    #[test]
    fn encode_decode_hits_the_bounds() {
        let c = Coding::new(Encoding::Gray, 8);
        let (lo, hi) = ([0.0, 0.0], [10.0, 10.0]);
        let (mut g, mut out) = ([0u64; 2], [0.0; 2]);
        c.encode(&[0.0, 10.0], &lo, &hi, &mut g, &mut out);
        assert_eq!(out, [0.0, 10.0]);
        c.encode(&[5.0, 2.5], &lo, &hi, &mut g, &mut out);
        assert!((out[0] - 5.0).abs() <= 5.0 / 255.0 && (out[1] - 2.5).abs() <= 5.0 / 255.0);
    }

    #[test]
    fn single_point_crossover_takes_a_prefix_and_a_suffix() {
        let c = Coding::new(Encoding::Binary, 4);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (lo, hi) = ([0.0; 3], [15.0; 3]);
        for _ in 0..50 {
            let (mut g, mut out) = ([0u64; 3], [0.0; 3]);
            c.crossover(
                &mut rng,
                (&[0; 3], &[0.0; 3]),
                (&[15; 3], &[15.0; 3]),
                (&mut g, &mut out),
                (&lo, &hi, 0.0),
                true,
            );
            // Bits from a (zeros) below the cut, from b (ones) above it.
            let joined = g[0] | g[1] << 4 | g[2] << 8;
            let ones = joined.count_ones();
            assert!((1..12).contains(&ones), "{joined:b}");
            assert_eq!(joined >> (12 - ones), (1 << ones) - 1, "{joined:b}");
        }
    }

    #[test]
    fn bit_flip_rate_is_per_bit() {
        let c = Coding::new(Encoding::Binary, 10);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (lo, hi) = ([0.0; 10], [1.0; 10]);
        let mut flips = 0;
        for _ in 0..1000 {
            let (mut g, mut out) = ([0u64; 10], [0.0; 10]);
            c.mutate(&mut rng, 0.02, (&mut g, &mut out), (&lo, &hi, 0.0));
            flips += g.iter().map(|w| w.count_ones()).sum::<u32>();
        }
        // 1000 x 100 bits x 0.02 = 2000 expected flips.
        assert!((1800..2200).contains(&flips), "{flips}");
        let (mut g, mut out) = ([0u64; 10], [0.0; 10]);
        c.mutate(&mut rng, 1.0, (&mut g, &mut out), (&lo, &hi, 0.0));
        assert!(g.iter().all(|&w| w == 1023));
    }

    #[test]
    fn stochastic_uniform_favours_the_best_ranks() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let order: Vec<usize> = (0..20).collect();
        let mut out = Vec::new();
        stochastic_uniform(&order, 40, &mut rng, &mut out);
        assert_eq!(out.len(), 40);
        let first = out.iter().filter(|&&i| i == 0).count();
        let last = out.iter().filter(|&&i| i == 19).count();
        assert!(first >= 4 && last <= 2, "{first} {last}");
    }
}
