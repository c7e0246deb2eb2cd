//! The network types of Table 1, each one description: its node genes (names, kinds,
//! ranges), sensor layout, cell count and kernel family. Adding a type means adding one
//! entry to [`all`] (and a kernel in `kernels/src/nets` if its dynamics are new).

use super::gene::{GeneSpec, Kind};
use crate::readings::{HybridGenes, Readings};
use gaswalk_kernels::nets::layout::{Family, Sensor, MAX_NODES};
use std::f64::consts::TAU;
use std::sync::OnceLock;

/// Sensor layout of docs/model.md section 4.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SensorLayout {
    R,
    I,
}

impl SensorLayout {
    /// Which foot feeds each node (1-based node numbers in the comments, as in the paper).
    pub fn sensors(self) -> [Sensor; MAX_NODES] {
        let mut s = [Sensor::None; MAX_NODES];
        let (right, left): (&[usize], &[usize]) = match self {
            SensorLayout::R => (&[2, 6, 10, 14], &[3, 7, 11, 15]),
            SensorLayout::I => (&[8, 9, 10], &[11, 12, 13, 14]),
        };
        for &i in right {
            s[i - 1] = Sensor::Right;
        }
        for &i in left {
            s[i - 1] = Sensor::Left;
        }
        s
    }
}

/// One network type.
#[derive(Debug)]
pub struct NetType {
    pub id: &'static str,
    pub name: &'static str,
    pub layout: SensorLayout,
    pub cells: usize,
    pub family: Family,
    /// Fully recurrent GasNet (eq. 20): every ordered pair connected, arcs unexpressed.
    pub fully_recurrent: bool,
    /// Center-crossing initialisation of the biases (eq. 4), 2R.
    pub center_crossing: bool,
    pub genes: Vec<GeneSpec>,
    /// Genes per node in the paper's Table 1; None for a type the paper does not have (the
    /// report leaves it out of every comparison with the paper).
    pub paper_genes: Option<usize>,
    /// Where and why our count differs from the paper's (empty when it does not).
    pub note: &'static str,
    /// The flat genome's layout, worked out on first use from `genes` (which are fixed
    /// once a type is built): numbers per node, and where each gene starts in a node.
    flat: OnceLock<(usize, Vec<usize>)>,
}

impl NetType {
    pub fn gene_index(&self, name: &str) -> Option<usize> {
        self.genes.iter().position(|g| g.name == name)
    }
    fn flat(&self) -> &(usize, Vec<usize>) {
        self.flat.get_or_init(|| {
            let mut offsets = Vec::with_capacity(self.genes.len());
            let mut width = 0;
            for g in &self.genes {
                offsets.push(width);
                width += g.kind.width(self.cells);
            }
            (width, offsets)
        })
    }
    /// Numbers per node in a flat genome: every gene's [`Kind::width`].
    pub fn node_width(&self) -> usize {
        self.flat().0
    }
    /// Where gene `k` starts among a node's numbers in a flat genome.
    pub fn gene_offset(&self, k: usize) -> usize {
        self.flat().1[k]
    }
    /// Genes per node as Table 1 counts them: a weight vector counts one gene per weight.
    pub fn genes_per_node(&self) -> usize {
        self.genes
            .iter()
            .map(|g| {
                if matches!(g.kind, Kind::Weights { .. }) {
                    self.cells
                } else {
                    1
                }
            })
            .sum()
    }
    /// A GasNet as Table 1 names them: gas and no leak, the conventional and the fully
    /// recurrent ones (6R, 7R, 10I, 11I, 12I; the CTRNN/GasNet hybrids are not).
    pub fn is_gasnet(&self) -> bool {
        self.family
            == Family::GasNet {
                leaky: false,
                gas: true,
            }
    }
    /// A conventional GasNet: wired by its arcs, not fully recurrent (6R, 10I, 11I).
    pub fn is_conventional_gasnet(&self) -> bool {
        self.is_gasnet() && !self.fully_recurrent
    }
    /// Output range of the motor nodes.
    pub fn output_range(&self) -> (f64, f64) {
        match self.family {
            Family::GasNet { .. } => (-1.0, 1.0),
            Family::Ctrnn | Family::CtrnnPnn | Family::Pnn { .. } => (0.0, 1.0),
        }
    }
}

pub const RULES: &[&str] = &["plain_hebb", "postsynaptic", "presynaptic", "covariance"];
pub(crate) const ETAS: &[f64] = &[0.0, 0.3, 0.6, 0.9];
pub(crate) const SIGNS: &[&str] = &["+1", "-1"];
/// The GasNet gain set P of docs/model.md section 3.
pub const GAINS: &[f64] = &[
    -4.0, -2.0, -1.0, -0.5, -0.25, -0.125, 0.0, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0,
];
pub(crate) const REC: &[&str] = &["none", "+1", "-1"];
pub(crate) const TE: &[&str] = &["never", "electrical", "gas1", "gas2"];
pub(crate) const CE: &[&str] = &["gas1", "gas2"];

fn real(name: &'static str, lo: f64, hi: f64, doc: &'static str) -> GeneSpec {
    GeneSpec {
        name,
        kind: Kind::Real {
            lo,
            hi,
            step_range: hi - lo,
        },
        expressed: true,
        doc,
    }
}
fn angle(name: &'static str, doc: &'static str) -> GeneSpec {
    GeneSpec {
        name,
        kind: Kind::Angle,
        expressed: true,
        doc,
    }
}
fn ordered(name: &'static str, values: &'static [f64], doc: &'static str) -> GeneSpec {
    GeneSpec {
        name,
        kind: Kind::Ordered { values },
        expressed: true,
        doc,
    }
}
fn nominal(name: &'static str, labels: &'static [&'static str], doc: &'static str) -> GeneSpec {
    GeneSpec {
        name,
        kind: Kind::Nominal { labels },
        expressed: true,
        doc,
    }
}
fn tau() -> GeneSpec {
    GeneSpec {
        name: "tau",
        kind: Kind::TimeConstant,
        expressed: true,
        doc: "time constant tau = 1 + r 10^f (eq. 1)",
    }
}
fn weights(name: &'static str, doc: &'static str) -> GeneSpec {
    GeneSpec {
        name,
        kind: Kind::Weights { lo: -4.0, hi: 4.0 },
        expressed: true,
        doc,
    }
}
fn unexpressed(mut g: GeneSpec) -> GeneSpec {
    g.expressed = false;
    g
}

/// x, y, the six arc genes and rec of docs/model.md section 3.
fn gasnet_geometry() -> Vec<GeneSpec> {
    vec![
        real("x", 0.0, 1.0, "position on the unit plane"),
        real("y", 0.0, 1.0, "position on the unit plane"),
        real("exc_radius", 0.0, 0.5, "excitatory input arc radius R+"),
        real(
            "exc_extent",
            0.0,
            TAU,
            "excitatory arc extent E+ (rad, clamped)",
        ),
        angle(
            "exc_orientation",
            "excitatory arc orientation O+ (rad, wraps)",
        ),
        real("inh_radius", 0.0, 0.5, "inhibitory input arc radius R-"),
        real(
            "inh_extent",
            0.0,
            TAU,
            "inhibitory arc extent E- (rad, clamped)",
        ),
        angle(
            "inh_orientation",
            "inhibitory arc orientation O- (rad, wraps)",
        ),
        nominal("rec", REC, "self-connection: none, +1 or -1"),
    ]
}

/// TE, CE, s, emission radius of docs/model.md section 3.
fn gasnet_emission() -> Vec<GeneSpec> {
    vec![
        nominal(
            "te",
            TE,
            "when the node emits: never, electrically (output > 0.5), or when gas 1 / gas 2 > 0.1",
        ),
        nominal("ce", CE, "which gas it emits"),
        real("s", 1.0, 11.0, "build-up / decay time in network steps"),
        real("emission_radius", 0.1, 0.6, "radius r of its gas cloud"),
    ]
}

fn k_index() -> GeneSpec {
    ordered("k", GAINS, "index into the gain set P")
}

fn ctrnn_genes(bias_lo: f64, bias_hi: f64, step: f64) -> Vec<GeneSpec> {
    vec![
        weights("weights", "incoming weights w_1i..w_Ni"),
        tau(),
        GeneSpec {
            name: "bias",
            kind: Kind::Real {
                lo: bias_lo,
                hi: bias_hi,
                step_range: step,
            },
            expressed: true,
            doc: "bias theta_i",
        },
    ]
}

fn pnn_genes() -> Vec<GeneSpec> {
    vec![
        nominal("sign", SIGNS, "sign of all the node's outgoing synapses"),
        nominal(
            "rule",
            RULES,
            "Hebbian rule of the node's incoming synapses",
        ),
        ordered("eta", ETAS, "learning rate of the node's incoming synapses"),
    ]
}

fn gasnet_genes(bias: f64, fully_recurrent: bool, leaky: bool, gas: bool) -> Vec<GeneSpec> {
    let mut g = gasnet_geometry();
    if fully_recurrent {
        for gene in &mut g[2..8] {
            gene.expressed = false;
        }
    }
    if gas {
        g.extend(gasnet_emission());
    }
    g.push(k_index());
    g.push(real("bias", -bias, bias, "bias b_i"));
    if leaky {
        g.push(tau());
    }
    g
}

/// Every network type, in Table 1 order.
pub fn all() -> &'static [NetType] {
    static TYPES: OnceLock<Vec<NetType>> = OnceLock::new();
    TYPES.get_or_init(build)
}

/// Look a type up by its id ("6R"), case-insensitively.
pub fn by_id(id: &str) -> Option<&'static NetType> {
    all().iter().find(|t| t.id.eq_ignore_ascii_case(id))
}

/// [`by_id`], or the one message every surface gives for a type it does not know.
pub fn find(id: &str) -> crate::error::Result<&'static NetType> {
    by_id(id).ok_or_else(|| {
        crate::error::Error::Input(format!(
            "unknown network type `{id}` (the types: {}; `gaswalk types` describes them)",
            all().iter().map(|t| t.id).collect::<Vec<_>>().join(", ")
        ))
    })
}

/// The types whose genes change under the reading `hybrid_genes = "gasnet_block"`: 8R and
/// 13I carry the whole 15-gene GasNet block (its gas genes inert) plus tau, 16 genes.
fn gasnet_block_hybrids() -> &'static [NetType] {
    static TYPES: OnceLock<Vec<NetType>> = OnceLock::new();
    TYPES.get_or_init(|| {
        build()
            .into_iter()
            .filter(|t| t.id == "8R" || t.id == "13I")
            .map(|mut t| {
                let bias = if t.id == "8R" { 1.0 } else { 4.0 };
                t.genes = gasnet_genes(bias, false, true, true)
                    .into_iter()
                    .map(|g| {
                        if ["te", "ce", "s", "emission_radius"].contains(&g.name) {
                            unexpressed(g)
                        } else {
                            g
                        }
                    })
                    .collect();
                t.note = "16 genes (reading hybrid_genes = gasnet_block): the 15 of 6R, gas genes inert, plus tau";
                t
            })
            .collect()
    })
}

/// The type as the readings define it (the same type unless its genes are a reading).
pub fn under(net: &'static NetType, readings: &Readings) -> &'static NetType {
    match readings.hybrid_genes {
        HybridGenes::Compact => all().iter().find(|t| t.id == net.id).unwrap_or(net),
        HybridGenes::GasnetBlock => gasnet_block_hybrids()
            .iter()
            .find(|t| t.id == net.id)
            .unwrap_or(net),
    }
}

/// The form of a type whose genes include `gene` (for genome files of either reading).
pub(crate) fn with_gene(net: &'static NetType, gene: &str) -> &'static NetType {
    if net.gene_index(gene).is_some() {
        return net;
    }
    gasnet_block_hybrids()
        .iter()
        .chain(all())
        .find(|t| t.id == net.id && t.gene_index(gene).is_some())
        .unwrap_or(net)
}

fn build() -> Vec<NetType> {
    use SensorLayout::{I, R};
    let gas_leaky = Family::GasNet {
        leaky: true,
        gas: true,
    };
    let nogas_leaky = Family::GasNet {
        leaky: true,
        gas: false,
    };
    let gasnet = Family::GasNet {
        leaky: false,
        gas: true,
    };
    let t = |id,
             name,
             layout,
             cells,
             family,
             fully_recurrent,
             genes: Vec<GeneSpec>,
             paper_genes,
             note| NetType {
        id,
        name,
        layout,
        cells,
        family,
        fully_recurrent,
        center_crossing: id == "2R",
        genes,
        paper_genes: Some(paper_genes),
        note,
        flat: OnceLock::new(),
    };
    let mut pnn4 = pnn_genes();
    for mut g in gasnet_geometry() {
        if g.name != "x" && g.name != "y" {
            g = unexpressed(g);
        }
        pnn4.push(g);
    }
    pnn4.extend(gasnet_emission());
    pnn4.push(unexpressed(k_index()));
    let mut hybrid5 = vec![
        weights(
            "weights",
            "initial incoming weights w0_1i..w0_Ni (sign kept, magnitude adapts)",
        ),
        tau(),
    ];
    hybrid5.push(real("bias", -2.0, 2.0, "bias theta_i"));
    hybrid5.push(nominal(
        "rule",
        RULES,
        "Hebbian rule of the node's incoming synapses",
    ));
    hybrid5.push(ordered(
        "eta",
        ETAS,
        "learning rate of the node's incoming synapses",
    ));
    #[allow(unused_mut)]
    let mut v = vec![
        t("1R", "Conventional CTRNN", R, 16, Family::Ctrnn, false, ctrnn_genes(-2.0, 2.0, 4.0), 18, ""),
        t("2R", "Center-Crossing CTRNN", R, 16, Family::Ctrnn, false, ctrnn_genes(-32.0, 32.0, 4.0), 18,
            "bias range widened to [-32, 32] so eq. 4's values fit; mutation steps keep 1R's width"),
        t("3R", "Basic PNN", R, 16, Family::Pnn { gas: false }, false, pnn_genes(), 3, ""),
        t("4R", "Gas-Modulated PNN", R, 16, Family::Pnn { gas: true }, false, pnn4, 17,
            "arc, rec and k genes carried (and mutated) but not expressed"),
        t("5R", "CTRNN/PNN Hybrid", R, 16, Family::CtrnnPnn, false, hybrid5, 20, ""),
        t("6R", "Conventional GasNet", R, 16, gasnet, false, gasnet_genes(1.0, false, false, true), 15, ""),
        t("7R", "Fully Recurrent GasNet", R, 16, gasnet, true, gasnet_genes(1.0, true, false, true), 15,
            "arc genes carried but not expressed; every pair connected with weight +1"),
        t("8R", "CTRNN/GasNet Hybrid no Gas", R, 16, nogas_leaky, false, gasnet_genes(1.0, false, true, false), 5,
            "12 genes: arc connectivity needs x, y, six arc genes and rec, plus k, bias, tau; 5 cannot hold it"),
        t("9R", "CTRNN/GasNet Hybrid with Gas", R, 16, gas_leaky, false, gasnet_genes(1.0, false, true, true), 18,
            "16 genes: the 15 of 6R plus tau"),
        t("10I", "Conventional GasNet 16 Cell", I, 16, gasnet, false, gasnet_genes(4.0, false, false, true), 15,
            "bias range [-4, 4]"),
        t("11I", "Conventional GasNet 32 Cell", I, 32, gasnet, false, gasnet_genes(4.0, false, false, true), 15,
            "bias range [-4, 4]; cells 17-32 hidden"),
        t("12I", "Fully Recurrent GasNet", I, 16, gasnet, true, gasnet_genes(4.0, true, false, true), 15,
            "bias range [-4, 4]; arc genes carried but not expressed"),
        t("13I", "CTRNN/GasNet Hybrid no Gas", I, 16, nogas_leaky, false, gasnet_genes(4.0, false, true, false), 5,
            "12 genes, as 8R (the paper's text says based on 9R; its name says no gas)"),
        t("14I", "CTRNN/GasNet Hybrid with Gas", I, 16, gas_leaky, false, gasnet_genes(4.0, false, true, true), 18,
            "16 genes, as 9R"),
    ];
    // ARCHITECTURE.md "Adding a network type", followed by tests/extension.rs: one entry, built with
    // `--features example-type`
    #[cfg(feature = "example-type")]
    v.push(NetType {
        paper_genes: None,
        ..t(
            "15I",
            "Conventional CTRNN, I layout (example)",
            I,
            16,
            Family::Ctrnn,
            false,
            ctrnn_genes(-2.0, 2.0, 4.0),
            0,
            "the extension guide's example type; not in the paper",
        )
    });
    v
}

impl PartialEq for NetType {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

/// Every type's node genes as a Markdown table (docs/model.md section 3 holds this table;
/// a test keeps the two equal): gene, kind and range, how mutation moves it (the default
/// reading `real_mutation = "fixed"`; "gaussian" draws the step from a normal of that size).
pub fn gene_table_markdown() -> String {
    // at most 9 decimals, no trailing zeros
    let fmt = |v: f64| format!("{}", (v * 1e9).round() / 1e9);
    let mut out = String::from(
        "| types | gene | range | mutation (when the gene is chosen) | expressed |\n|---|---|---|---|---|\n",
    );
    // group the types whose gene lists are the same
    let mut groups: Vec<(Vec<&str>, &NetType)> = Vec::new();
    for t in all() {
        let key = |n: &NetType| -> String {
            n.genes
                .iter()
                .map(|g| format!("{} {:?} {}", g.name, g.kind, g.expressed))
                .collect::<Vec<_>>()
                .join("; ")
        };
        match groups.iter_mut().find(|g| key(g.1) == key(t)) {
            Some(g) => g.0.push(t.id),
            None => groups.push((vec![t.id], t)),
        }
    }
    for (ids, t) in groups {
        for g in &t.genes {
            let (range, mutation) = match &g.kind {
                Kind::Real { lo, hi, step_range } => (
                    format!("[{}, {}]", fmt(*lo), fmt(*hi)),
                    format!(
                        "+-{} (p 0.8) or +-{} (p 0.2), clamped",
                        fmt(0.01 * step_range),
                        fmt(0.04 * step_range)
                    ),
                ),
                Kind::Angle => (
                    "[0, 2 pi)".into(),
                    "+-0.01 or +-0.04 of 2 pi (p 0.8 / 0.2), wrapped".into(),
                ),
                Kind::Ordered { values } => (
                    values
                        .iter()
                        .map(|v| fmt(*v))
                        .collect::<Vec<_>>()
                        .join(", "),
                    "next or previous value (p 0.8, clamped at the ends), else another at random"
                        .into(),
                ),
                Kind::Nominal { labels } => (
                    labels.join(", "),
                    "next or previous label, cyclic (p 0.8), else another at random".into(),
                ),
                Kind::TimeConstant => (
                    "tau = 1 + r 10^f, f in -10..10, r in [0, 1)".into(),
                    "f +-1 (p 0.2, clamped), else r redrawn".into(),
                ),
                Kind::Weights { lo, hi } => (
                    format!("each in [{}, {}]", fmt(*lo), fmt(*hi)),
                    format!(
                        "every weight +-{} or +-{} (p 0.8 / 0.2), clamped",
                        fmt(0.01 * (hi - lo)),
                        fmt(0.04 * (hi - lo))
                    ),
                ),
            };
            out.push_str(&format!(
                "| {} | {} | {} | {} | {} |\n",
                ids.join(", "),
                g.name,
                range,
                mutation,
                if g.expressed { "yes" } else { "no" }
            ));
        }
    }
    out
}
