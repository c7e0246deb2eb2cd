//! The flat encoding of a genome (docs/model.md section 3, "Flat encoding"): every gene as
//! coordinates of one real vector on a box, so that a continuous optimiser (CMA-ES, an
//! evolution strategy) can search a network type's genomes.
//!
//! The box is the genes' own ranges, not [0, 1]: a real gene is its own coordinate, so that
//! `decode(encode(g)) == g` bit for bit (a [0, 1] box cannot do that: [-1, 1] holds twice as
//! many f64 values as [0, 1]). Discrete genes take equal bins of width 1: index k of n values
//! is the bin [k, k + 1) of [0, n], encoded as its middle k + 0.5.
//!
//! Decoding accepts any finite point: real coordinates outside their range are clamped to it,
//! angles wrapped modulo 2 pi, bins clamped to the first or last.

use crate::genome::gene::TAU_EXPONENT_RANGE;
use crate::genome::gene::{Kind, Value};
use crate::genome::types::NetType;
use crate::genome::Genome;
use std::f64::consts::TAU;

/// The exponent f of a time constant (eq. 1) takes the integers of
/// [`TAU_EXPONENT_RANGE`] (mutation steps it by one; the initial draw
/// takes only the paper's list): 21 bins.
const TAU_EXPONENT_BINS: usize =
    (*TAU_EXPONENT_RANGE.end() - *TAU_EXPONENT_RANGE.start() + 1) as usize;

/// What one coordinate of the flat vector holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinate {
    /// e.g. "node3.bias", "node3.tau.f", `node3.weights[5]` (nodes 1-based, as in the files).
    pub name: String,
    pub lower: f64,
    pub upper: f64,
    /// Some(n): a discrete gene of n values, one bin of width 1 each.
    pub bins: Option<usize>,
    /// False for genes without effect on the network (docs/model.md section 3).
    pub expressed: bool,
}

/// The flat encoding of one network type.
#[derive(Clone, Debug)]
pub struct Encoding {
    pub net: &'static NetType,
    pub coordinates: Vec<Coordinate>,
}

impl Encoding {
    pub fn new(net: &'static NetType) -> Encoding {
        let mut coordinates = Vec::new();
        for node in 1..=net.cells {
            for spec in &net.genes {
                let mut push = |name: String, lower: f64, upper: f64, bins: Option<usize>| {
                    coordinates.push(Coordinate {
                        name,
                        lower,
                        upper,
                        bins,
                        expressed: spec.expressed,
                    })
                };
                let base = format!("node{node}.{}", spec.name);
                match &spec.kind {
                    Kind::Real { lo, hi, .. } => push(base, *lo, *hi, None),
                    Kind::Angle => push(base, 0.0, TAU, None),
                    Kind::Ordered { values } => {
                        push(base, 0.0, values.len() as f64, Some(values.len()))
                    }
                    Kind::Nominal { labels } => {
                        push(base, 0.0, labels.len() as f64, Some(labels.len()))
                    }
                    Kind::TimeConstant => {
                        let n = TAU_EXPONENT_BINS;
                        push(format!("{base}.f"), 0.0, n as f64, Some(n));
                        push(format!("{base}.r"), 0.0, 1.0, None);
                    }
                    Kind::Weights { lo, hi } => {
                        for j in 1..=net.cells {
                            push(format!("{base}[{j}]"), *lo, *hi, None);
                        }
                    }
                }
            }
        }
        Encoding { net, coordinates }
    }

    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.coordinates.len()
    }

    /// The genome as a point of the box (exact: [`Encoding::decode`] gives it back).
    pub fn encode(&self, g: &Genome) -> Result<Vec<f64>, String> {
        if g.net != self.net {
            return Err(format!(
                "the genome is of type {}, the encoding is for {}",
                g.net.id, self.net.id
            ));
        }
        let bin = |k: usize| k as f64 + 0.5;
        let mut x = Vec::with_capacity(self.dim());
        for node in g.values() {
            for v in &node {
                match v {
                    Value::Real(r) => x.push(*r),
                    Value::Index(k) => x.push(bin(*k)),
                    Value::Tau { f, r } => {
                        x.push(bin((f - *TAU_EXPONENT_RANGE.start()) as usize));
                        x.push(*r);
                    }
                    Value::Weights(w) => x.extend_from_slice(w),
                }
            }
        }
        Ok(x)
    }

    /// The genome at point `x` (any finite point; see the module's comment).
    pub fn decode(&self, x: &[f64]) -> Result<Genome, String> {
        if x.len() != self.dim() {
            return Err(format!(
                "type {} has {} coordinates, got {}",
                self.net.id,
                self.dim(),
                x.len()
            ));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "coordinate {i} ({}) is {}, not a finite number",
                self.coordinates[i].name, x[i]
            ));
        }
        let clamp = |i: usize| x[i].clamp(self.coordinates[i].lower, self.coordinates[i].upper);
        let bin = |i: usize, n: usize| (x[i].floor().clamp(0.0, (n - 1) as f64)) as usize;
        let mut i = 0;
        let mut nodes = Vec::with_capacity(self.net.cells);
        for _ in 0..self.net.cells {
            let mut node = Vec::with_capacity(self.net.genes.len());
            for spec in &self.net.genes {
                let v = match &spec.kind {
                    Kind::Real { .. } => Value::Real(clamp(i)),
                    Kind::Angle => {
                        let a = x[i].rem_euclid(TAU);
                        // rem_euclid of a tiny negative number rounds up to 2 pi itself
                        Value::Real(if a < TAU { a } else { 0.0 })
                    }
                    Kind::Ordered { values } => Value::Index(bin(i, values.len())),
                    Kind::Nominal { labels } => Value::Index(bin(i, labels.len())),
                    Kind::TimeConstant => {
                        let f = bin(i, TAU_EXPONENT_BINS) as i32 + *TAU_EXPONENT_RANGE.start();
                        i += 1;
                        Value::Tau { f, r: clamp(i) }
                    }
                    Kind::Weights { .. } => {
                        let w = (i..i + self.net.cells).map(clamp).collect();
                        i += self.net.cells - 1;
                        Value::Weights(w)
                    }
                };
                i += 1;
                node.push(v);
            }
            nodes.push(node);
        }
        Genome::from_values(self.net, &nodes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::genome::types;
    use crate::readings::Readings;
    use crate::rng::{Purpose, Stream};

    #[test]
    fn every_type_round_trips_random_genomes_bit_for_bit() {
        for net in types::all() {
            let enc = Encoding::new(net);
            for i in 0..20 {
                let mut rng = Stream::new(net.id, 7, Purpose::InitialPopulation, i);
                let g = Genome::random(net, &Readings::default(), &mut rng);
                let x = enc.encode(&g).unwrap();
                assert_eq!(x.len(), enc.dim());
                assert_eq!(enc.decode(&x).unwrap(), g, "{} genome {i}", net.id);
                for (c, v) in enc.coordinates.iter().zip(&x) {
                    assert!(*v >= c.lower && *v <= c.upper, "{} {}", net.id, c.name);
                }
            }
        }
    }

    #[test]
    fn bins_and_bounds_decode_as_documented() {
        let net = types::by_id("6R").unwrap();
        let enc = Encoding::new(net);
        let te = enc
            .coordinates
            .iter()
            .position(|c| c.name == "node1.te")
            .unwrap();
        let mut x: Vec<f64> = enc
            .coordinates
            .iter()
            .map(|c| (c.lower + c.upper) / 2.0)
            .collect();
        for (v, want) in [
            (-5.0, 0),
            (0.0, 0),
            (0.999, 0),
            (1.0, 1),
            (3.5, 3),
            (4.0, 3),
            (9.0, 3),
        ] {
            x[te] = v;
            let g = enc.decode(&x).unwrap();
            assert_eq!(g.gene(0, "te"), Value::Index(want), "x = {v}");
        }
        let bias = enc
            .coordinates
            .iter()
            .position(|c| c.name == "node1.bias")
            .unwrap();
        x[bias] = 1e9;
        let hi = enc.coordinates[bias].upper;
        assert_eq!(enc.decode(&x).unwrap().gene(0, "bias"), Value::Real(hi));
        x[bias] = f64::NAN;
        let e = enc.decode(&x).unwrap_err();
        assert!(e.contains("node1.bias"), "{e}");
        assert!(enc.decode(&x[1..]).unwrap_err().contains("coordinates"));
    }

    #[test]
    fn time_constant_exponents_span_minus_ten_to_ten() {
        let net = types::by_id("1R").unwrap();
        let enc = Encoding::new(net);
        let f = enc
            .coordinates
            .iter()
            .position(|c| c.name == "node1.tau.f")
            .unwrap();
        let mut x: Vec<f64> = enc.coordinates.iter().map(|c| c.lower).collect();
        for (v, want) in [(0.2, -10), (10.5, 0), (20.9, 10), (21.0, 10)] {
            x[f] = v;
            match enc.decode(&x).unwrap().gene(0, "tau") {
                Value::Tau { f, .. } => assert_eq!(f, want, "x = {v}"),
                other => panic!("{other:?}"),
            }
        }
    }
}
