//! Genetic algorithm (paper section III.B): binary chromosomes decoded to
//! real coordinates, selection, single-point crossover, bit-flip mutation and
//! elites, in the shape of MATLAB's `ga`.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::extensions::{Extensions, GlobalExtensions, HasExtensions};

use super::bounds::{clamp_into, floor};
use super::counted::{Counted, REFUSED};
use super::executor::Solver;
use super::local::{Descent, descent_allowance};
use super::operators::{self, Coding, Encoding};
use super::{Candidates, Problem, Stop};
use super::{Cost, Ranking};
use crate::number::{SettingError, check_at_most, check_count, check_range};

/// How parents are chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Selection {
    /// MATLAB's default: rank scaling (expectation proportional to
    /// 1/sqrt(rank)) and evenly spaced pointers on the roulette.
    #[default]
    StochasticUniform,
    /// The best of `tournament` individuals drawn at random.
    Tournament,
}

/// Settings (the `[planner.ga]` table).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaSettings {
    /// Individuals per generation.
    pub population: usize,
    /// Maximum generations.
    pub generations: usize,
    /// Stop after this many generations without a better best.
    pub stall: usize,
    pub encoding: Encoding,
    /// Bits per coordinate (binary and Gray), 1..=52.
    pub bits: u32,
    pub selection: Selection,
    /// Tournament size, with `selection = "tournament"`.
    pub tournament: usize,
    /// Share of the non-elite children made by crossover (MATLAB: 0.8); the
    /// rest are mutated copies of one parent.
    pub crossover_fraction: f64,
    /// Share of the population kept unchanged (MATLAB: 5%, at least one).
    pub elite_fraction: f64,
    /// Probability to flip each bit (binary, Gray) or to mutate each gene
    /// (real) of a mutation child; 0 means one over the chromosome length.
    pub mutation_rate: f64,
    /// Also apply mutation to the crossover children (the classic GA: cross,
    /// then mutate); MATLAB mutates only the mutation children.
    pub mutate_crossover_children: bool,
    /// Distribution index of SBX crossover (real coding).
    pub sbx_eta: f64,
    /// Distribution index of polynomial mutation (real coding).
    pub mutation_eta: f64,
    /// Probability that a child (crossover or mutation) also gets one
    /// waypoint redrawn: the coordinate pair (2j, 2j+1) of a random j set to
    /// uniformly random bits. An extension, not in the paper: a move bit
    /// flips rarely make, since a waypoint moves as an (x, y) pair.
    pub waypoint_mutation: f64,
    /// When the population stalls, re-seed it this many times (keeping the
    /// elites) before stopping: every second new individual is uniformly
    /// random, the others are the best with `restart_perturb` coordinates
    /// redrawn. An extension against premature convergence, not in the paper.
    pub restarts: usize,
    /// The extensions all three solvers share ([`Extensions`]).
    #[serde(flatten)]
    pub ext: Extensions,
    /// The extensions of the GA and PSO ([`GlobalExtensions`]).
    #[serde(flatten)]
    pub global: GlobalExtensions,
}

impl Default for GaSettings {
    fn default() -> Self {
        GaSettings {
            population: 50,
            generations: 200,
            stall: 12,
            encoding: Encoding::Binary,
            bits: 8,
            selection: Selection::StochasticUniform,
            tournament: 4,
            crossover_fraction: 0.8,
            elite_fraction: 0.05,
            mutation_rate: 0.0,
            mutate_crossover_children: true,
            sbx_eta: 15.0,
            mutation_eta: 20.0,
            waypoint_mutation: 0.0,
            restarts: 10,
            ext: Extensions {
                polish: true,
                local_radius: 3,
                window: 3,
                links_start: true,
                cells_first: true,
                restart_perturb: 2,
            },
            global: GlobalExtensions {
                local_search: 7,
                hybrid: false,
            },
        }
    }
}

impl HasExtensions for GaSettings {
    fn extensions(&self) -> &Extensions {
        &self.ext
    }
    fn extensions_mut(&mut self) -> &mut Extensions {
        &mut self.ext
    }
    fn global(&self) -> Option<&GlobalExtensions> {
        Some(&self.global)
    }
    fn global_mut(&mut self) -> Option<&mut GlobalExtensions> {
        Some(&mut self.global)
    }
}

impl GaSettings {
    /// The paper's GA without our extensions: no local search, polish,
    /// restarts or cell phase; 100 generations, stop after 30 without a better best.
    pub fn plain() -> Self {
        GaSettings {
            generations: 100,
            stall: 30,
            restarts: 0,
            ext: GaSettings::default().ext.plain(),
            global: GaSettings::default().global.plain(),
            ..GaSettings::default()
        }
    }

    /// Checks every value; the error names the bad one.
    pub fn validate(&self) -> Result<(), SettingError> {
        check_count("population", self.population, 2, 100_000)?;
        check_count("generations", self.generations, 1, 10_000_000)?;
        check_count("stall", self.stall, 1, 10_000_000)?;
        check_count("bits", self.bits as usize, 1, 52)?;
        check_count("tournament", self.tournament, 1, 100_000)?;
        check_at_most("tournament", self.tournament, "population", self.population)?;
        check_range("crossover_fraction", self.crossover_fraction, 0.0, 1.0)?;
        check_range("elite_fraction", self.elite_fraction, 0.0, 1.0)?;
        check_range("mutation_rate", self.mutation_rate, 0.0, 1.0)?;
        check_range("sbx_eta", self.sbx_eta, 0.0, 1e6)?;
        check_range("mutation_eta", self.mutation_eta, 0.0, 1e6)?;
        check_range("waypoint_mutation", self.waypoint_mutation, 0.0, 1.0)?;
        check_count("restarts", self.restarts, 0, 1_000_000)?;
        check_at_most(
            "local_search",
            self.global.local_search,
            "population",
            self.population,
        )?;
        self.ext.validate()?;
        Ok(())
    }

    /// Elites per generation: ceil(elite_fraction x population), at most
    /// population - 1 so that something new is always tried.
    pub fn elites(&self) -> usize {
        let e = (self.elite_fraction * self.population as f64).ceil() as usize;
        e.min(self.population.saturating_sub(1))
    }
}

/// The genetic algorithm of section III.B.
///
/// A generation keeps the elites, fills `crossover_fraction` of the rest with
/// single-point crossover children of two selected parents and the remainder
/// with bit-flip mutants of one selected parent (MATLAB's scheme), then
/// evaluates the new individuals.
pub struct Genetic {
    settings: GaSettings,
    ranking: Ranking,
    warm: Option<Vec<f64>>,
    coding: Coding,
    /// Chromosomes: one word of `bits` bits per coordinate (binary, Gray).
    genes: Vec<Vec<u64>>,
    /// The decoded population (the genes themselves with real coding).
    decoded: Vec<Vec<f64>>,
    costs: Vec<Cost>,
    next_costs: Vec<Cost>,
    next_genes: Vec<Vec<u64>>,
    next_decoded: Vec<Vec<f64>>,
    order: Vec<usize>,
    parents: Vec<usize>,
    /// Children chosen for the memetic step.
    picked: Vec<usize>,
    stall: usize,
    restarts_done: usize,
    descent: Descent,
}

impl Genetic {
    /// A GA over `dim` variables; a warm start becomes individual 0.
    pub fn new(settings: &GaSettings, dim: usize, warm: Option<Vec<f64>>) -> Self {
        let p = settings.population;
        Genetic {
            settings: settings.clone(),
            ranking: Ranking::default(),
            warm,
            coding: Coding::new(settings.encoding, settings.bits),
            genes: vec![vec![0; dim]; p],
            decoded: vec![vec![0.0; dim]; p],
            costs: vec![REFUSED; p],
            next_costs: vec![REFUSED; p],
            next_genes: vec![vec![0; dim]; p],
            next_decoded: vec![vec![0.0; dim]; p],
            order: (0..p).collect(),
            parents: Vec::with_capacity(2 * p),
            picked: Vec::with_capacity(p),
            stall: 0,
            restarts_done: 0,
            descent: Descent::with_window(settings.ext.window),
        }
    }

    fn mutation_rate(&self, dim: usize) -> f64 {
        if self.settings.mutation_rate > 0.0 {
            self.settings.mutation_rate
        } else {
            1.0 / (dim as f64 * self.coding.genes_per_coordinate() as f64)
        }
    }
}

impl Genetic {
    /// Replaces every individual but the elites (the first `elites` after a
    /// step) by a random one (even slots) or the best with
    /// `restart_perturb` coordinates redrawn (odd slots), and evaluates them.
    fn reseed(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng, elites: usize) {
        let (lo, hi) = (problem.lower().to_vec(), problem.upper().to_vec());
        let dim = lo.len();
        for i in elites.max(1)..self.genes.len() {
            if i % 2 == 0 || dim == 0 {
                self.coding
                    .random(rng, &lo, &hi, &mut self.genes[i], &mut self.decoded[i]);
            } else {
                let best = problem.best().0.to_vec();
                self.coding
                    .encode(&best, &lo, &hi, &mut self.genes[i], &mut self.decoded[i]);
                for _ in 0..self.settings.ext.restart_perturb.min(dim) {
                    let c = rng.random_range(0..dim);
                    self.coding.redraw(
                        rng,
                        c,
                        (&lo, &hi),
                        &mut self.genes[i],
                        &mut self.decoded[i],
                    );
                }
            }
            self.costs[i] = problem.cost(&self.decoded[i]);
        }
    }
}

impl Genetic {
    /// The memetic step: local descents from `local_search` new children
    /// drawn at random (the best children sit next to the elites, whose
    /// basins are known), written back into their chromosomes; then, if
    /// the best improved, a descent from it that may also put one waypoint
    /// at any cell (`polish`). True if it found a new best.
    fn improve_children(
        &mut self,
        problem: &mut Counted<'_>,
        rng: &mut ChaCha8Rng,
        elites: usize,
    ) -> bool {
        let p = self.genes.len();
        let count = self.settings.global.local_search.min(p - elites);
        if count == 0 || !problem.has_moves() {
            return false;
        }
        let ranking = self.ranking;
        let before = problem.best().1;
        let (lo, hi) = (problem.lower().to_vec(), problem.upper().to_vec());
        // The first `count` of a partial Fisher-Yates shuffle of the children.
        self.picked.clear();
        self.picked.extend(elites..p);
        for k in 0..count {
            let pick = rng.random_range(k..self.picked.len());
            self.picked.swap(k, pick);
        }
        for k in 0..count {
            let i = self.picked[k];
            let moved = self.descent.run(
                problem,
                (&mut self.decoded[i], &mut self.costs[i]),
                self.settings.ext.local_radius,
                false,
                rng,
            );
            if moved && self.settings.encoding != Encoding::Real {
                // Back into the chromosome: the nearest lattice point to the
                // descended cell centres. With enough bits per coordinate it
                // lies in the same cells, whose cost is known; otherwise
                // (a coarse lattice) it is evaluated.
                let z = self.decoded[i].clone();
                self.coding
                    .encode(&z, &lo, &hi, &mut self.genes[i], &mut self.decoded[i]);
                let same_cells = z
                    .iter()
                    .zip(&self.decoded[i])
                    .all(|(a, b)| floor(*a) == floor(*b));
                if !same_cells {
                    self.costs[i] = problem.cost(&self.decoded[i]);
                }
            }
        }
        if self.settings.ext.polish && problem.best().1.better(&before, ranking) {
            self.descent
                .polish(problem, self.settings.ext.local_radius, rng);
        }
        problem.best().1.better(&before, ranking)
    }
}

/// How a generation is made: the elites kept, then the crossover
/// children, then the mutants (MATLAB's scheme).
struct Brood {
    elites: usize,
    crossovers: usize,
    mutants: usize,
}

impl Genetic {
    /// The parents of the next generation: two per crossover child, one per
    /// mutant, by the selection of the settings.
    fn select_parents(&mut self, brood: &Brood, rng: &mut ChaCha8Rng) {
        let s = &self.settings;
        let wanted = 2 * brood.crossovers + brood.mutants;
        match s.selection {
            Selection::StochasticUniform => {
                operators::stochastic_uniform(&self.order, wanted, rng, &mut self.parents)
            }
            Selection::Tournament => operators::tournament(
                &self.costs,
                self.ranking,
                s.tournament,
                wanted,
                rng,
                &mut self.parents,
            ),
        }
    }

    /// The next generation into `next_*`: the elites copied, the crossover
    /// children (mutated too with `mutate_crossover_children`), the
    /// mutants, then a waypoint redrawn in some children
    /// (`waypoint_mutation`).
    fn breed(&mut self, brood: &Brood, (lo, hi): (&[f64], &[f64]), rng: &mut ChaCha8Rng) {
        let s = &self.settings;
        let (p, dim) = (s.population, lo.len());
        let Brood {
            elites,
            crossovers,
            mutants,
        } = *brood;
        let rate = self.mutation_rate(dim);
        let (eta_c, eta_m) = (s.sbx_eta, s.mutation_eta);
        for k in 0..elites {
            let src = self.order[k];
            self.next_genes[k].copy_from_slice(&self.genes[src]);
            self.next_decoded[k].copy_from_slice(&self.decoded[src]);
            self.next_costs[k] = self.costs[src];
        }
        for k in 0..crossovers {
            let (a, b) = (self.parents[2 * k], self.parents[2 * k + 1]);
            let child = elites + k;
            self.coding.crossover(
                rng,
                (&self.genes[a], &self.decoded[a]),
                (&self.genes[b], &self.decoded[b]),
                (&mut self.next_genes[child], &mut self.next_decoded[child]),
                (lo, hi, eta_c),
                !s.mutate_crossover_children,
            );
            if s.mutate_crossover_children {
                self.coding.mutate(
                    rng,
                    rate,
                    (&mut self.next_genes[child], &mut self.next_decoded[child]),
                    (lo, hi, eta_m),
                );
            }
        }
        for k in 0..mutants {
            let a = self.parents[2 * crossovers + k];
            let child = elites + crossovers + k;
            self.next_genes[child].copy_from_slice(&self.genes[a]);
            self.next_decoded[child].copy_from_slice(&self.decoded[a]);
            self.coding.mutate(
                rng,
                rate,
                (&mut self.next_genes[child], &mut self.next_decoded[child]),
                (lo, hi, eta_m),
            );
        }
        if s.waypoint_mutation > 0.0 {
            for child in elites..p {
                if rng.random::<f64>() < s.waypoint_mutation {
                    let j = 2 * rng.random_range(0..dim.div_ceil(2));
                    for c in j..(j + 2).min(dim) {
                        self.coding.redraw(
                            rng,
                            c,
                            (lo, hi),
                            &mut self.next_genes[child],
                            &mut self.next_decoded[child],
                        );
                    }
                }
            }
        }
    }
}

impl Solver for Genetic {
    fn start(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) {
        self.ranking = problem.ranking();
        let (lo, hi) = (problem.lower().to_vec(), problem.upper().to_vec());
        if let Some(w) = self.warm.take() {
            let mut w = w;
            clamp_into(&mut w, &lo, &hi);
            // The warm start as given, so a GA never returns worse than it.
            problem.cost(&w);
            self.coding
                .encode(&w, &lo, &hi, &mut self.genes[0], &mut self.decoded[0]);
            for i in 1..self.genes.len() {
                self.coding
                    .random(rng, &lo, &hi, &mut self.genes[i], &mut self.decoded[i]);
            }
        } else {
            for i in 0..self.genes.len() {
                self.coding
                    .random(rng, &lo, &hi, &mut self.genes[i], &mut self.decoded[i]);
            }
        }
        for i in 0..self.decoded.len() {
            self.costs[i] = problem.cost(&self.decoded[i]);
        }
    }

    fn step(&mut self, problem: &mut Counted<'_>, rng: &mut ChaCha8Rng) -> Option<Stop> {
        let s = &self.settings;
        let p = s.population;
        let (lo, hi) = (problem.lower().to_vec(), problem.upper().to_vec());
        let costs = &self.costs;
        let ranking = self.ranking;
        self.order
            // A total order (ties broken by index), so the unstable sort
            // gives the one sorted order.
            .sort_unstable_by(|&a, &b| costs[a].compare(&costs[b], ranking).then(a.cmp(&b)));
        let elites = s.elites();
        let rest = p - elites;
        let crossovers = ((s.crossover_fraction * rest as f64).round() as usize).min(rest);
        let brood = Brood {
            elites,
            crossovers,
            mutants: rest - crossovers,
        };
        self.select_parents(&brood, rng);
        self.breed(&brood, (&lo, &hi), rng);
        std::mem::swap(&mut self.genes, &mut self.next_genes);
        std::mem::swap(&mut self.decoded, &mut self.next_decoded);
        std::mem::swap(&mut self.costs, &mut self.next_costs);
        let before = problem.best().1;
        for i in elites..p {
            self.costs[i] = problem.cost(&self.decoded[i]);
        }
        self.improve_children(problem, rng, elites);
        let improved = problem.best().1.better(&before, ranking);
        self.stall = if improved { 0 } else { self.stall + 1 };
        if self.stall < self.settings.stall {
            return None;
        }
        if self.restarts_done < self.settings.restarts {
            self.restarts_done += 1;
            self.stall = 0;
            self.reseed(problem, rng, elites);
            return None;
        }
        Some(Stop::Stall)
    }

    fn candidates(&self) -> Candidates<'_> {
        Candidates::Population(&self.decoded)
    }

    /// Every individual of every generation, plus for each local descent
    /// `DESCENT_ALLOWANCE` evaluations per variable.
    fn default_limits(&self, dim: usize) -> (usize, usize) {
        let s = &self.settings;
        let per_generation = s
            .population
            .saturating_add(descent_allowance(s.global.local_search, dim));
        (
            s.generations,
            per_generation
                .saturating_mul(s.generations.saturating_add(1))
                .saturating_mul(s.restarts.saturating_add(1))
                .saturating_add(1),
        )
    }
}
