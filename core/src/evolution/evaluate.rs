//! Evaluation (docs/model.md section 4): the one-batch entry point. The lockstep lane pool that does the
//! work is [`super::engine`]; what a trial takes and gives is [`super::trial`].

use super::engine::Engine;
use crate::evolution::trial::Outcome;
use crate::evolution::trial::Usage;
use crate::genome::types::NetType;
use crate::genome::Genome;
use crate::phenotype::{decode, Phenotype};
use crate::rng::WeightsKey;
use crate::settings::EvalSettings;
use gaswalk_kernels::SinCos;
use rayon::prelude::*;

/// Evaluate genomes of one type in one lane pool (both cores once it holds four chunks or
/// more). Results in input order.
pub fn evaluate(
    net: &'static NetType,
    phenotypes: &[Phenotype],
    s: &EvalSettings,
) -> (Vec<Outcome>, Usage) {
    struct Evaluate<'a>(&'static NetType, &'a [Phenotype], &'a EvalSettings);
    impl super::engine::AtLaneWidth for Evaluate<'_> {
        type Output = (Vec<Outcome>, Usage);
        fn run<L: SinCos>(self) -> Self::Output {
            evaluate_with::<L>(self.0, self.1, self.2)
        }
    }
    super::engine::at_lane_width(s.lane_width, Evaluate(net, phenotypes, s))
}

/// Decode and evaluate genomes of one type as evaluations `first_evaluation`, +1, ... of
/// run `seed` (which keys the fresh PNN weights).
pub fn evaluate_genomes(
    genomes: &[Genome],
    seed: u64,
    first_evaluation: u64,
    s: &EvalSettings,
) -> (Vec<Outcome>, Usage) {
    let Some(first) = genomes.first() else {
        return (Vec::new(), Usage::default());
    };
    let phenotypes: Vec<Phenotype> = genomes
        .par_iter()
        .enumerate()
        .map(|(i, g)| {
            let key = WeightsKey {
                seed,
                evaluation: first_evaluation + i as u64,
            };
            decode(g, &s.readings, key)
        })
        .collect();
    evaluate(first.net, &phenotypes, s)
}

fn evaluate_with<L: SinCos>(
    net: &'static NetType,
    phenotypes: &[Phenotype],
    s: &EvalSettings,
) -> (Vec<Outcome>, Usage) {
    let mut engine = Engine::<L, usize>::new(net, s);
    for (i, p) in phenotypes.iter().enumerate() {
        engine.submit(i, p);
    }
    let mut out = vec![None; phenotypes.len()];
    let mut finished = Vec::new();
    while engine.in_flight() > 0 {
        engine.step(&mut finished);
        for &(i, o) in &finished {
            out[i] = Some(o);
        }
    }
    (
        out.into_iter()
            .map(|o| o.expect("every genome evaluated"))
            .collect(),
        engine.usage,
    )
}
