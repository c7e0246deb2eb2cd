//! Throughput benchmarks (criterion). Units: lane-substeps per second for the biped,
//! lane-steps (network updates) per second for the networks, evaluations per second for a
//! pseudo-generation. Run: `cargo bench`, or `cargo bench -- biped` for one group.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use gaswalk::kernels::biped::{self, BipedLanes, BipedModel, Consts};
use gaswalk::kernels::{Lane, SinCos};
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

fn bench_width<L: SinCos>(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>, name: &str) {
    let model = BipedModel::default();
    let c = Consts::<L>::new(&model, true);
    let n_chunks = 64 / L::WIDTH.min(64);
    let start = chunks::<L>(&model, n_chunks.max(1));
    g.throughput(Throughput::Elements((start.len() * L::WIDTH * SUBSTEPS) as u64));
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
    g.bench_function(BenchmarkId::new("all_cores_1000_lanes", "f32x16"), |bench| {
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
    });
    g.finish();
}

criterion_group!(benches, biped_group);
criterion_main!(benches);
