//! The random streams are part of the results: these are the first draws of each purpose's
//! stream as the committed results were made with (xoshiro256++ seeded by SplitMix64 through
//! rand_xoshiro). A dependency upgrade that moves any stream fails here, before it silently
//! changes every study.

use gaswalk::rng::{fold, splitmix64, type_key, Purpose, Stream};

fn first_bits(type_id: &str, seed: u64, purpose: Purpose, index: u64) -> Vec<u64> {
    let mut s = Stream::new(type_id, seed, purpose, index);
    (0..4).map(|_| s.uniform().to_bits()).collect()
}

#[test]
fn every_purposes_stream_starts_with_its_pinned_draws() {
    assert_eq!(
        first_bits("1R", 0, Purpose::InitialPopulation, 0),
        [
            4603437259389420580,
            4606424087083917098,
            4604761685490364331,
            4604505035618747003
        ]
    );
    assert_eq!(
        first_bits("3R", 7, Purpose::PnnWeights, 12345),
        [
            4599169514242312926,
            4595310398533304744,
            4593768205677218024,
            4589455432022851424
        ]
    );
    assert_eq!(
        first_bits("12I", 3, Purpose::Tournament, 19_999),
        [
            4603677682854787566,
            4606974069351764829,
            4606323485318166861,
            4595886101964832908
        ]
    );
}

#[test]
fn the_stream_keys_and_derived_draws_are_pinned() {
    assert_eq!(splitmix64(0), 16294208416658607535);
    assert_eq!(fold([1, 2, 3]), 14038467369764160493);
    assert_eq!(type_key("6R"), 14268753746524187774);
    let mut s = Stream::new("5R", 1, Purpose::PnnWeights, 2);
    assert_eq!(s.normal().to_bits(), 4610961575902621384);
    assert_eq!(s.below(100), 74);
    assert_eq!(s.range(-1.0, 3.0).to_bits(), 4612154456646360797);
}
