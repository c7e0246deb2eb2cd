//! The distributed steady-state GA of docs/model.md section 5: a 10 x 10 toroidal grid, tournaments of three
//! found by short random walks, the principal-fittest rule, single-point crossover between
//! nodes and mutation by gene kind. Pure logic: no I/O, no evaluation.

use crate::genome::gene::Kind;
use crate::genome::types::NetType;
use crate::genome::Genome;
use crate::readings::{Readings, RealMutation, WeightMutation};
use crate::records::generations::Stats;
use crate::rng::{Purpose, Stream};
use crate::settings::Batching;
use crate::settings::{GaParams, RunSpec};
use std::f64::consts::TAU;

/// The three cells of a tournament, in draw order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Members {
    pub principal: usize,
    pub others: [usize; 2],
}

/// One of the 8 neighbours of `cell` on the torus of side `grid`, chosen uniformly.
fn neighbour(cell: usize, grid: usize, rng: &mut Stream) -> usize {
    const STEPS: [(isize, isize); 8] = [
        (-1, -1),
        (-1, 0),
        (-1, 1),
        (0, -1),
        (0, 1),
        (1, -1),
        (1, 0),
        (1, 1),
    ];
    let (dr, dc) = STEPS[rng.below(8)];
    let g = grid as isize;
    let (r, c) = ((cell / grid) as isize, (cell % grid) as isize);
    (((r + dr).rem_euclid(g)) * g + (c + dc).rem_euclid(g)) as usize
}

/// A random walk of uniform length 1..=walk_max (paper: 4) from `start`.
fn walk(start: usize, ga: &GaParams, rng: &mut Stream) -> usize {
    let len = 1 + rng.below(ga.walk_max);
    (0..len).fold(start, |cell, _| neighbour(cell, ga.grid, rng))
}

/// The principal (uniform) and two co-competitors by random walks, distinct from the
/// principal and from each other (a walk is redrawn otherwise).
pub fn draw_members(ga: &GaParams, rng: &mut Stream) -> Members {
    let principal = rng.below(ga.population());
    let a = loop {
        let c = walk(principal, ga, rng);
        if c != principal {
            break c;
        }
    };
    let b = loop {
        let c = walk(principal, ga, rng);
        if c != principal && c != a {
            break c;
        }
    };
    Members {
        principal,
        others: [a, b],
    }
}

/// Torus distance in moves (king moves) between two cells of a grid of side `grid`.
pub fn torus_moves(a: usize, b: usize, grid: usize) -> usize {
    let d = |x: usize, y: usize| {
        let d = x.abs_diff(y);
        d.min(grid - d)
    };
    d(a / grid, b / grid).max(d(a % grid, b % grid))
}

/// What a tournament decided, before its child is evaluated.
#[derive(Clone, Debug)]
pub struct Offspring {
    /// Global tournament index n (evaluation 100 + n of the run).
    pub tournament: u64,
    pub members: Members,
    /// The cell the child replaces (the weakest member).
    pub target: usize,
    /// True: mutated copy of the principal; false: crossover of the two fittest, mutated.
    pub from_principal: bool,
    pub child: Genome,
}

/// The stream of tournament n of a run.
pub fn tournament_stream(net: &NetType, seed: u64, n: u64) -> Stream {
    Stream::new(net.id, seed, Purpose::Tournament, n)
}

/// Play tournament n against the population as given (docs/model.md section 5).
pub fn tournament(
    seed: u64,
    n: u64,
    readings: &Readings,
    ga: &GaParams,
    population: &[Genome],
    fitness: &[f64],
) -> Offspring {
    tournament_on(seed, n, readings, ga, |c| &population[c], fitness)
}

/// [`tournament`] against a population given cell by cell.
pub(crate) fn tournament_on<'a>(
    seed: u64,
    n: u64,
    readings: &Readings,
    ga: &GaParams,
    population: impl Fn(usize) -> &'a Genome,
    fitness: &[f64],
) -> Offspring {
    let net = population(0).net;
    let mut rng = tournament_stream(net, seed, n);
    let members = draw_members(ga, &mut rng);
    let order = [members.principal, members.others[0], members.others[1]];
    let target = weakest(order, fitness).expect("three members");
    let fp = fitness[members.principal];
    let principal_fittest = fp >= fitness[order[1]] && fp >= fitness[order[2]];
    let (from_principal, mut child) = if principal_fittest {
        (true, population(members.principal).clone())
    } else {
        // the two others, in draw order (the members are distinct cells)
        let fittest: Vec<usize> = order.into_iter().filter(|&c| c != target).collect();
        // the paper always crosses them: no draw then, so its streams are unchanged
        let crossed = ga.crossover_chance >= 1.0 || rng.chance(ga.crossover_chance);
        let child = if crossed {
            crossover(population(fittest[0]), population(fittest[1]), &mut rng)
        } else {
            // the fitter of the two (the earlier drawn among equals)
            let fitter = if fitness[fittest[1]] > fitness[fittest[0]] {
                fittest[1]
            } else {
                fittest[0]
            };
            population(fitter).clone()
        };
        (false, child)
    };
    mutate(&mut child, net, readings, ga, &mut rng);
    Offspring {
        tournament: n,
        members,
        target,
        from_principal,
        child,
    }
}

/// The weakest of `cells`, given in draw order: lowest fitness, ties to the later-drawn
/// (the tournament's replacement rule; the exact scheduler predicts targets with it too).
pub fn weakest(cells: impl IntoIterator<Item = usize>, fitness: &[f64]) -> Option<usize> {
    let mut weakest: Option<usize> = None;
    for c in cells {
        if weakest.is_none_or(|w| fitness[c] <= fitness[w]) {
            weakest = Some(c);
        }
    }
    weakest
}

/// Single-point crossover between nodes: a cut uniform over the N-1 inner points; nodes
/// before the cut from one parent, after from the other; which parent first, at random.
pub fn crossover(a: &Genome, b: &Genome, rng: &mut Stream) -> Genome {
    let n = a.net.cells;
    let cut = 1 + rng.below(n - 1);
    let (first, second) = if rng.chance(0.5) { (a, b) } else { (b, a) };
    Genome::spliced(first, second, cut)
}

/// +/- 4 % of `range` with probability 0.2, else +/- 1 % (the paper's; `[ga]` sets the
/// three); sign uniform. The Gaussian reading draws a normal step with that standard
/// deviation instead.
fn real_step(range: f64, how: RealMutation, ga: &GaParams, rng: &mut Stream) -> f64 {
    let size = if rng.chance(ga.large_step_chance) {
        ga.large_step
    } else {
        ga.small_step
    };
    match how {
        RealMutation::Fixed => {
            let sign = if rng.chance(0.5) { 1.0 } else { -1.0 };
            sign * size * range
        }
        RealMutation::Gaussian => rng.normal() * size * range,
    }
}

/// Mutation (docs/model.md section 5, the paper's 3.4): round(0.2 N) distinct nodes (the
/// fraction from `[ga]`); in each, one non-weight gene chosen uniformly is mutated by its
/// kind, and the node's weight vector (if any) has every weight moved. Returns the mutated
/// nodes.
pub fn mutate(
    g: &mut Genome,
    net: &NetType,
    readings: &Readings,
    ga: &GaParams,
    rng: &mut Stream,
) -> Vec<usize> {
    let n = net.cells;
    let k = ga.mutated_nodes(n);
    // k distinct nodes: a partial Fisher-Yates shuffle
    let mut idx: Vec<usize> = (0..n).collect();
    for i in 0..k {
        let j = i + rng.below(n - i);
        idx.swap(i, j);
    }
    let weights_apart = readings.weight_mutation == WeightMutation::AllWeights;
    // the weight vector (a type has at most one), moved apart from the gene drawn
    let weight_gene = net
        .genes
        .iter()
        .position(|s| matches!(s.kind, Kind::Weights { .. }))
        .filter(|_| weights_apart);
    let drawn_from = net.genes.len() - weight_gene.is_some() as usize;
    let how = readings.real_mutation;
    for &node in &idx[..k] {
        // the r-th gene other than the weight vector
        let r = rng.below(drawn_from);
        let gi = match weight_gene {
            Some(w) if r >= w => r + 1,
            _ => r,
        };
        mutate_gene(&net.genes[gi].kind, g.gene_mut(node, gi), how, ga, rng);
        if let Some(wi) = weight_gene {
            mutate_gene(&net.genes[wi].kind, g.gene_mut(node, wi), how, ga, rng);
        }
    }
    idx.truncate(k);
    idx
}

/// Mutate one gene by its kind, given as its numbers in a flat genome (a weight vector:
/// every weight moves; an index or a time constant's exponent is a whole number).
pub fn mutate_gene(
    kind: &Kind,
    numbers: &mut [f64],
    how: RealMutation,
    ga: &GaParams,
    rng: &mut Stream,
) {
    match kind {
        Kind::Real { lo, hi, step_range } => {
            let x = &mut numbers[0];
            *x = (*x + real_step(*step_range, how, ga, rng)).clamp(*lo, *hi)
        }
        Kind::Angle => {
            let x = &mut numbers[0];
            *x = (*x + real_step(TAU, how, ga, rng)).rem_euclid(TAU)
        }
        Kind::Weights { lo, hi } => {
            for x in numbers.iter_mut() {
                *x = (*x + real_step(hi - lo, how, ga, rng)).clamp(*lo, *hi);
            }
        }
        Kind::Ordered { values } => {
            let (i, count) = (numbers[0] as usize, values.len());
            let moved = if rng.chance(ga.neighbour_chance) {
                if rng.chance(0.5) {
                    (i + 1).min(count - 1)
                } else {
                    i.saturating_sub(1)
                }
            } else {
                redraw_other(i, count, rng)
            };
            numbers[0] = moved as f64;
        }
        Kind::Nominal { labels } => {
            let (i, count) = (numbers[0] as usize, labels.len());
            let moved = if rng.chance(ga.neighbour_chance) {
                if rng.chance(0.5) {
                    (i + 1) % count
                } else {
                    (i + count - 1) % count
                }
            } else {
                redraw_other(i, count, rng)
            };
            numbers[0] = moved as f64;
        }
        Kind::TimeConstant => {
            if rng.chance(ga.tau_exponent_chance) {
                let f = numbers[0] as i32;
                let range = crate::genome::gene::TAU_EXPONENT_RANGE;
                let moved = f + if rng.chance(0.5) { 1 } else { -1 };
                numbers[0] = moved.clamp(*range.start(), *range.end()) as f64;
            } else {
                numbers[1] = rng.uniform();
            }
        }
    }
}

/// A uniformly drawn value in 0..count different from `current`.
fn redraw_other(current: usize, count: usize, rng: &mut Stream) -> usize {
    let k = rng.below(count - 1);
    if k >= current {
        k + 1
    } else {
        k
    }
}

/// The initial population: genome i from its own stream (type, seed, initial population, i).
pub fn initial_population(
    net: &'static NetType,
    seed: u64,
    readings: &Readings,
    ga: &GaParams,
) -> Vec<Genome> {
    (0..ga.population() as u64)
        .map(|i| Genome::initial(net, seed, i, readings))
        .collect()
}

/// Draw the next batch of tournaments starting at tournament `first` (docs/model.md section 5), at most
/// `limit` of them (the rest of the generation). Exact: stop before the first tournament
/// that reads a cell an earlier tournament of the batch replaces.
pub(crate) fn next_batch(
    spec: &RunSpec,
    first: u64,
    limit: u64,
    population: &[Genome],
    fitness: &[f64],
) -> Vec<Offspring> {
    let (seed, readings, ga) = (spec.seed, &spec.eval.readings, &spec.ga);
    let net = population[0].net;
    let mut batch: Vec<Offspring> = Vec::new();
    let mut written = vec![false; population.len()];
    for n in first..first + limit {
        if spec.batching == Batching::Exact {
            // The members depend only on the stream, so they can be checked before playing.
            let m = draw_members(ga, &mut tournament_stream(net, seed, n));
            if written[m.principal] || m.others.iter().any(|&c| written[c]) {
                break;
            }
        }
        let o = tournament(seed, n, readings, ga, population, fitness);
        written[o.target] = true;
        batch.push(o);
    }
    batch
}

pub fn stats(fitness: &[f64]) -> Stats {
    let mut s = fitness.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let median = if n.is_multiple_of(2) {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    } else {
        s[n / 2]
    };
    Stats {
        best: s[n - 1],
        mean: s.iter().sum::<f64>() / n as f64,
        median,
    }
}
