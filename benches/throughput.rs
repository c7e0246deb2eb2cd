//! Throughput benchmarks (criterion). Units: lane-substeps per second for the biped,
//! lane-steps (network updates) per second for the networks, lane-steps (a whole network
//! step of a trial: sensors, network, substeps) for 1R's trials, evaluations per second for a
//! pseudo-generation, trials per second under both evaluation protocols. Run: `cargo bench`, or `cargo bench -- biped` for one group.

use gaswalk::readings::Readings;
use gaswalk::rng::WeightsKey;
const KEY0: WeightsKey = WeightsKey {
    seed: 0,
    evaluation: 0,
};
use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use gaswalk::evaluate::evaluate_genomes;
use gaswalk::genome::{types, Genome};
use gaswalk::kernels::biped::model::BipedModel;
use gaswalk::kernels::biped::{self, BipedLanes, Consts};
use gaswalk::kernels::nets;
use gaswalk::kernels::nets::layout::GasNetInput;
use gaswalk::kernels::soa;
use gaswalk::kernels::SinCos;
use gaswalk::phenotype::{decode, layout_for};
use gaswalk::rng::{Purpose, Stream};
use gaswalk::settings::EvalSettings;
use rayon::prelude::*;
use std::hint::black_box;
use wide::{f32x16, f32x8};

/// Walking-like chunks: varied postures and rest angles so contacts make and break.
fn chunks<L: SinCos>(model: &BipedModel, n: usize) -> Vec<BipedLanes<L>> {
    let c = Consts::<L>::new(model, true);
    (0..n)
        .map(|ci| {
            let mut b = BipedLanes::<L>::standing(model);
            for i in 0..L::WIDTH {
                let f = (ci * L::WIDTH + i) as f64;
                b.q[2] = b.q[2].replace(i, 0.01 * (f * 0.37).sin());
                b.rest[0] = b.rest[0].replace(i, 0.3 * (f * 0.11).sin());
                b.rest[1] = b.rest[1].replace(i, -0.3 * (f * 0.17).cos());
                b.rest[2] = b.rest[2].replace(i, -0.4);
            }
            b.start_trial(&c);
            b
        })
        .collect()
}

const SUBSTEPS: usize = 25;

fn bench_width<L: SinCos>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
) {
    let model = BipedModel::default();
    let c = Consts::<L>::new(&model, true);
    let n_chunks = 64 / L::WIDTH.min(64);
    let start = chunks::<L>(&model, n_chunks.max(1));
    g.throughput(Throughput::Elements(
        (start.len() * L::WIDTH * SUBSTEPS) as u64,
    ));
    g.bench_function(BenchmarkId::new("one_thread", name), |bench| {
        let mut state = start.clone();
        let mut t = 0.0;
        bench.iter(|| {
            for b in state.iter_mut() {
                biped::substeps(&c, black_box(b), SUBSTEPS);
            }
            t += 0.025;
            if t > 2.0 {
                state.clone_from(&start);
                t = 0.0;
            }
        })
    });
}

fn biped_group(cr: &mut Criterion) {
    let mut g = cr.benchmark_group("biped_lane_substeps");
    bench_width::<f32>(&mut g, "f32");
    bench_width::<f32x8>(&mut g, "f32x8");
    bench_width::<f32x16>(&mut g, "f32x16");
    // 1000 lanes on every rayon worker (both cores), widest lanes.
    let model = BipedModel::default();
    let c = Consts::<f32x16>::new(&model, true);
    let start = chunks::<f32x16>(&model, 1000 / 16 + 1);
    g.throughput(Throughput::Elements((start.len() * 16 * SUBSTEPS) as u64));
    g.bench_function(
        BenchmarkId::new("all_cores_1000_lanes", "f32x16"),
        |bench| {
            let mut state = start.clone();
            let mut t = 0.0;
            bench.iter(|| {
                state.par_iter_mut().for_each(|b| {
                    biped::substeps(&c, b, SUBSTEPS);
                });
                t += 0.025;
                if t > 2.0 {
                    state.clone_from(&start);
                    t = 0.0;
                }
            })
        },
    );
    g.finish();
}

/// One network step per lane, every type, lane widths 1 and 16 (lane-steps per second).
fn network_group(cr: &mut Criterion) {
    let mut g = cr.benchmark_group("network_lane_steps");
    for net in types::all() {
        bench_net::<f32>(&mut g, net, "f32");
        bench_net::<f32x8>(&mut g, net, "f32x8");
        bench_net::<f32x16>(&mut g, net, "f32x16");
    }
    g.finish();
}

fn bench_net<L: SinCos>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    net: &'static gaswalk::genome::types::NetType,
    width: &str,
) {
    let lay = layout_for(net, GasNetInput::Paper, &Readings::default());
    let chunks = 64 / L::WIDTH;
    let mut blocks = vec![L::zero(); chunks * lay.stride];
    for lane in 0..chunks * L::WIDTH {
        let genome = Genome::random(
            net,
            &Readings::default(),
            &mut Stream::new(net.id, 1, Purpose::InitialPopulation, lane as u64),
        );
        soa::write_lane(
            &mut blocks,
            lay.stride,
            lane,
            &decode(&genome, &Readings::default(), KEY0).trial_block(&lay),
        );
    }
    let start = blocks.clone();
    g.throughput(Throughput::Elements((chunks * L::WIDTH) as u64));
    g.bench_function(BenchmarkId::new(width, net.id), |bench| {
        let mut state = start.clone();
        let mut step = 0;
        bench.iter(|| {
            for (c, blk) in state.chunks_mut(lay.stride).enumerate() {
                let contact = if (step + c) % 7 < 3 {
                    [L::one(), L::zero()]
                } else {
                    [L::zero(), L::one()]
                };
                black_box(nets::step(&lay, blk, contact));
            }
            step += 1;
            if step == 800 {
                state.clone_from(&start);
                step = 0;
            }
        })
    });
}

/// Whole network steps of a trial (contact sensors, network update, 25 physics substeps) for
/// 64 lanes of random 1R networks at f32x16, one thread (lane-steps per second); the first
/// second of a trial, over and over.
fn trial_group(cr: &mut Criterion) {
    let mut g = cr.benchmark_group("trial_lane_steps");
    let net = types::by_id("1R").expect("type 1R");
    let settings = EvalSettings::default();
    let lay = layout_for(net, settings.gasnet_input, &settings.readings);
    let model =
        gaswalk::kernels::trial::TrialModel::<f32x16>::new(&settings.model, net.output_range());
    let n_chunks = 4;
    let mut nets_start = vec![<f32x16 as gaswalk::kernels::Lane>::zero(); n_chunks * lay.stride];
    for lane in 0..n_chunks * 16 {
        let genome = Genome::random(
            net,
            &settings.readings,
            &mut Stream::new(net.id, 1, Purpose::InitialPopulation, lane as u64),
        );
        let block = decode(&genome, &settings.readings, KEY0).trial_block(&lay);
        soa::write_lane(&mut nets_start, lay.stride, lane, &block);
    }
    let bodies_start = chunks::<f32x16>(&settings.model, n_chunks);
    g.throughput(Throughput::Elements((n_chunks * 16) as u64));
    g.bench_function(BenchmarkId::new("f32x16", net.id), |bench| {
        let (mut bodies, mut nets) = (bodies_start.clone(), nets_start.clone());
        let mut step = 0;
        bench.iter(|| {
            for (b, n) in bodies.iter_mut().zip(nets.chunks_mut(lay.stride)) {
                gaswalk::kernels::trial::network_step(&model, &lay, black_box(b), n);
            }
            step += 1;
            // from the start again before random networks have felled most bipeds
            if step == 40 {
                bodies.clone_from(&bodies_start);
                nets.clone_from(&nets_start);
                step = 0;
            }
        })
    });
    g.finish();
}

/// A pseudo-generation: 100 evaluations (full 20 s trials for the ones that do not fall) of
/// each type on both cores, as evaluations per second.
fn generation_group(cr: &mut Criterion) {
    let mut g = cr.benchmark_group("pseudo_generation_evaluations");
    g.sample_size(10);
    let settings = EvalSettings::default();
    for net in types::all() {
        let genomes = gaswalk::ga::initial_population(
            net,
            0,
            &Readings::default(),
            &gaswalk::settings::GaParams::default(),
        );
        g.throughput(Throughput::Elements(genomes.len() as u64));
        g.bench_function(BenchmarkId::new("initial_population", net.id), |bench| {
            bench.iter(|| black_box(evaluate_genomes(&genomes, 0, 0, &settings)))
        });
    }
    // 1,000 random genomes of each type (streams 0..999 of seed 0), the batch that
    // python/benches/bench.py evaluates through the Python module: the same work, side by side
    for net in types::all() {
        let genomes: Vec<Genome> = (0..1000)
            .map(|i| {
                let mut rng = Stream::new(net.id, 0, Purpose::InitialPopulation, i);
                Genome::random(net, &Readings::default(), &mut rng)
            })
            .collect();
        g.throughput(Throughput::Elements(genomes.len() as u64));
        g.bench_function(BenchmarkId::new("random_1000", net.id), |bench| {
            bench.iter(|| black_box(evaluate_genomes(&genomes, 0, 0, &settings)))
        });
    }
    g.finish();
}

/// Evaluation under variation (docs/model.md section 13) against the paper's protocol: the
/// initial population of a type (100 genomes) evaluated on both cores, as trials per second
/// (one per evaluation, or five under `varied`): the two should run at the same trial rate,
/// since a varied evaluation's five trials fill lanes as five genomes would.
fn varied_group(cr: &mut Criterion) {
    let mut g = cr.benchmark_group("evaluation_trials");
    g.sample_size(10);
    for id in ["1R", "6R", "3R"] {
        let net = types::by_id(id).expect("a type of Table 1");
        let genomes = gaswalk::ga::initial_population(
            net,
            0,
            &Readings::default(),
            &gaswalk::settings::GaParams::default(),
        );
        for evaluation in [
            gaswalk::readings::Evaluation::Paper,
            gaswalk::readings::Evaluation::Varied,
        ] {
            let settings = EvalSettings {
                evaluation,
                ..EvalSettings::default()
            };
            let trials = genomes.len() * settings.trials_per_evaluation();
            g.throughput(Throughput::Elements(trials as u64));
            g.bench_function(BenchmarkId::new(evaluation.name(), id), |bench| {
                bench.iter(|| black_box(evaluate_genomes(&genomes, 0, 0, &settings)))
            });
        }
    }
    g.finish();
}

criterion_group!(
    benches,
    biped_group,
    network_group,
    trial_group,
    generation_group,
    varied_group
);
// criterion's HTML report draws its plots with plotters, whose text needs a registered font.
fn main() {
    gaswalk::report::plots::register_font();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
