use gaswalk::evaluate::*;
use gaswalk::genome::{types, Genome};
use gaswalk::phenotype::decode;
use gaswalk::rng::{Purpose, Stream};
fn main() {
    let s = EvalSettings::default();
    for net in types::all() {
        let mut rng = Stream::new(0, Purpose::InitialPopulation, 0);
        let ph: Vec<_> = (0..200).map(|_| decode(&Genome::random(net, &mut rng))).collect();
        let t = std::time::Instant::now();
        let (o, u) = evaluate(net, &ph, &s);
        let dt = t.elapsed().as_secs_f64();
        let best = o.iter().map(|x| x.fitness).fold(f64::MIN, f64::max);
        let fell = o.iter().filter(|x| x.ending == Ending::Fell).count();
        let ex = o.iter().filter(|x| x.ending == Ending::Exploded).count();
        let mean_t: f64 = o.iter().map(|x| x.t_end).sum::<f64>() / o.len() as f64;
        println!("{:>4} {:7.1} evals/s best {:6.3} fell {fell} exploded {ex} mean t_end {mean_t:5.2} util {:.2}", net.id, 200.0 / dt, best, u.utilisation());
    }
}
