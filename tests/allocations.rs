//! The evaluator allocates nothing per evaluation once its lane pool has grown: decoding a
//! child (into one scratch phenotype), loading its lane block and stepping the pool (both
//! cores) reuse what the first batch allocated. Counted with a counting global allocator,
//! which is why this file holds a single test: nothing else runs while it counts. The thread
//! pool itself may allocate once in a while on a loaded machine (not per evaluation): the
//! test asks for a batch of 100 that allocates nothing within three tries, and for no try
//! to allocate more than a handful.

use gaswalk::engine::Engine;
use gaswalk::evolution::trial::Outcome;
use gaswalk::genome::{types, Genome};
use gaswalk::phenotype::{decode_into, Phenotype};
use gaswalk::readings::Readings;
use gaswalk::rng::WeightsKey;
use gaswalk::rng::{Purpose, Stream};
use gaswalk::settings::EvalSettings;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};
use wide::f32x16;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

struct Counting;

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Decode, submit and run `genomes` to their ends; the outcomes in order.
fn batch(
    engine: &mut Engine<f32x16, usize>,
    scratch: &mut Phenotype,
    finished: &mut Vec<(usize, Outcome)>,
    genomes: &[Genome],
    outcomes: &mut [f64],
) {
    let readings = Readings::default();
    for (i, g) in genomes.iter().enumerate() {
        let key = WeightsKey {
            seed: 1,
            evaluation: i as u64,
        };
        decode_into(g, &readings, key, scratch);
        engine.submit(i, scratch);
    }
    while engine.in_flight() > 0 {
        engine.step(finished);
        for &(i, o) in finished.iter() {
            outcomes[i] = o.fitness;
        }
    }
}

#[test]
fn the_evaluator_allocates_nothing_per_evaluation_in_the_steady_state() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    // 100 genomes: 7 chunks of 16 lanes, so each network step is spread over both workers
    let settings = EvalSettings {
        steps: 120,
        lane_width: 16,
        ..EvalSettings::default()
    };
    let readings = Readings::default();
    for net in types::all() {
        let draw = |purpose_seed: u64| -> Vec<Genome> {
            (0..100)
                .map(|i| {
                    Genome::random(
                        net,
                        &readings,
                        &mut Stream::new(net.id, purpose_seed, Purpose::InitialPopulation, i),
                    )
                })
                .collect()
        };
        let (first, second) = (draw(1), draw(2));
        let mut outcomes = vec![f64::NAN; 100];
        let counted = pool.install(|| {
            let mut engine = Engine::<f32x16, usize>::new(net, &settings);
            let mut scratch = Phenotype::empty(net);
            let mut finished = Vec::new();
            // the first batch grows the pool, its spare blocks and the scratch phenotype
            batch(
                &mut engine,
                &mut scratch,
                &mut finished,
                &first,
                &mut outcomes,
            );
            // then batches of 100 counted, until one allocates nothing (at most three): an
            // allocation per evaluation would show in every one (100 or more each), while a
            // one-off of the thread pool under a loaded machine (a worker's first sleep,
            // seen as 2 allocations once while other builds ran) does not repeat
            let mut counts = Vec::new();
            for attempt in 0..3 {
                let genomes = if attempt % 2 == 0 { &second } else { &first };
                let before = ALLOCATIONS.load(Ordering::SeqCst);
                batch(
                    &mut engine,
                    &mut scratch,
                    &mut finished,
                    genomes,
                    &mut outcomes,
                );
                counts.push(ALLOCATIONS.load(Ordering::SeqCst) - before);
                if counts.last() == Some(&0) {
                    break;
                }
            }
            counts
        });
        assert!(
            outcomes.iter().all(|f| f.is_finite()),
            "{}: every genome of the second batch evaluated",
            net.id
        );
        assert!(
            counted.last() == Some(&0) && counted.iter().all(|&c| c <= 8),
            "{}: allocations while decoding and evaluating batches of 100 after the first: {counted:?}",
            net.id
        );
    }
}
