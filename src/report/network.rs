//! The network diagram of a decoded genome: what evolved, drawn beside a per-node table.
//!
//! GasNets (6R-14I) are drawn on their plane: nodes at their evolved positions, the arc
//! connections by sign (none drawn for the fully recurrent 7R and 12I, where every pair is
//! connected with +1), and each emitting node's radius as a thin ring in its gas's colour.
//! The other types are drawn as a matrix of connections j -> i: the evolved weights (1R, 2R),
//! the evolved initial weights w0 (5R), or, for the PNNs (3R, 4R), whose weights start random
//! in every evaluation, what evolved about each synapse: the sign of its source node times the
//! learning rate of its target node. The table beside either gives every node's other genes
//! (bias, time constant, gain, rule, rate, emission), so nothing evolved is left out.

use super::plots::{both, Figure, FONT};
use crate::error::Result;
use crate::genome::types::{GAINS, RULES};
use crate::kernels::nets::layout::{Family, Sensor};
use crate::phenotype::Phenotype;
use crate::readings::{PnnSigns, Readings};
use crate::report::output::Output;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// What a network diagram shows: a decoded genome and the readings it was decoded under.
pub struct NetDiagram<'a> {
    pub title: String,
    pub p: &'a Phenotype,
    pub readings: &'a Readings,
}

const GAS_COLORS: [RGBColor; 2] = [RGBColor(150, 60, 190), RGBColor(0, 150, 150)];
const LEFT_FOOT: RGBColor = RGBColor(255, 200, 120);
const RIGHT_FOOT: RGBColor = RGBColor(150, 210, 255);
/// Figure size (px): the diagram on the left, the node table on the right.
const SIZE: (u32, u32) = (1320, 960);
const DIAGRAM_WIDTH: u32 = 900;

/// Draw `<stem>.png` and `<stem>.svg`.
pub fn network_diagram(out: &mut Output, stem: &Path, d: &NetDiagram) -> Result<()> {
    both(out, stem, SIZE, d)
}

impl Figure for NetDiagram<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let root = root.titled(&self.title, (FONT, 18))?;
        let (body, legend) = root.split_vertically(root.dim_in_pixel().1 - 64);
        let (diagram, table) = body.split_horizontally(DIAGRAM_WIDTH);
        let lines = if self.p.net.family.is_gasnet_family() {
            draw_plane(&diagram, self.p)?
        } else {
            draw_matrix(&diagram, self.p, self.readings)?
        };
        for (k, line) in lines.iter().enumerate() {
            legend.draw(&Text::new(
                line.clone(),
                (10, 4 + 20 * k as i32),
                (FONT, 13),
            ))?;
        }
        draw_table(&table, &node_table(self.p, self.readings))
    }
}

/// Motor name and sensor foot of node i (0-based): docs/model.md section 4.
fn roles(p: &Phenotype, i: usize) -> (Option<&'static str>, Sensor) {
    let motor = match i {
        0 => Some("LH"),
        4 => Some("RH"),
        8 => Some("LK"),
        12 => Some("RK"),
        _ => None,
    };
    (motor, p.net.layout.sensors()[i])
}

/// Node i's name: its number, its motor, its sensor foot ("9 LK", "2 Lf").
fn node_name(p: &Phenotype, i: usize) -> String {
    let (motor, sensor) = roles(p, i);
    let foot = match sensor {
        Sensor::Left => " Lf",
        Sensor::Right => " Rf",
        Sensor::None => "",
    };
    format!(
        "{}{}{foot}",
        i + 1,
        motor.map_or(String::new(), |m| format!(" {m}"))
    )
}

const ROLES_LINE: &str =
    "nodes: LH/RH/LK/RK = motor (left/right hip/knee), Lf/Rf = left/right foot contact sensor";

/// The plane of a GasNet; returns its legend lines.
fn draw_plane<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Phenotype,
) -> std::result::Result<Vec<String>, DrawingAreaErrorKind<DB::ErrorType>> {
    let n = p.n;
    let (lo, hi) = (-0.05, 1.05);
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .x_label_area_size(36)
        .y_label_area_size(44)
        .build_cartesian_2d(lo..hi, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("x (plane units)")
        .y_desc("y")
        .light_line_style(WHITE)
        .label_style((FONT, 12))
        .draw()?;
    let pos = |i: usize| (p.positions[i].x, p.positions[i].y);
    // emission radii: outlines only, so that thirty of them still leave the plane readable
    for (j, e) in p.emitters.iter().enumerate() {
        if e.trigger == 0 {
            continue;
        }
        let ring: Vec<(f64, f64)> = (0..=96)
            .map(|k| {
                let a = k as f64 / 96.0 * std::f64::consts::TAU;
                (pos(j).0 + e.radius * a.cos(), pos(j).1 + e.radius * a.sin())
            })
            .collect();
        let c = GAS_COLORS[e.gas.min(1)];
        chart.draw_series(std::iter::once(PathElement::new(
            ring,
            c.mix(0.35).stroke_width(1),
        )))?;
    }
    if !p.net.fully_recurrent {
        for j in 0..n {
            for i in (0..n).filter(|&i| i != j && p.weights[j * n + i] != 0.0) {
                let c = if p.weights[j * n + i] > 0.0 {
                    RED
                } else {
                    BLUE
                }
                .mix(0.45);
                let (a, b) = (pos(j), pos(i));
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![a, b],
                    c.stroke_width(1),
                )))?;
                // a dot 85 % of the way: the receiving end
                let at = (a.0 + 0.85 * (b.0 - a.0), a.1 + 0.85 * (b.1 - a.1));
                chart.draw_series(std::iter::once(Circle::new(at, 2, c.filled())))?;
            }
        }
    }
    const NODE: i32 = 11; // node radius, px
    for i in 0..n {
        let (motor, sensor) = roles(p, i);
        let fill = match sensor {
            Sensor::Left => LEFT_FOOT,
            Sensor::Right => RIGHT_FOOT,
            Sensor::None => WHITE,
        };
        if let Some(e) = p.emitters.get(i).filter(|e| e.trigger != 0) {
            let halo = GAS_COLORS[e.gas.min(1)].stroke_width(3);
            chart.draw_series(std::iter::once(Circle::new(pos(i), NODE + 3, halo)))?;
        }
        chart.draw_series(std::iter::once(Circle::new(pos(i), NODE, fill.filled())))?;
        let ring = BLACK.stroke_width(if motor.is_some() { 3 } else { 1 });
        chart.draw_series(std::iter::once(Circle::new(pos(i), NODE, ring)))?;
    }
    // labels placed where they cover no other label and no node
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let scale = (
        f64::from(xs.end - xs.start) / (hi - lo),
        f64::from(ys.end - ys.start) / (hi - lo),
    );
    let to_px = |(x, y): (f64, f64)| ((x - lo) * scale.0, (hi - y) * scale.1);
    let nodes: Vec<(f64, f64)> = (0..n).map(|i| to_px(pos(i))).collect();
    let names: Vec<String> = (0..n).map(|i| node_name(p, i)).collect();
    let boxes = place_labels(
        &nodes,
        &names,
        f64::from(NODE),
        (scale.0 * (hi - lo), scale.1 * (hi - lo)),
    );
    for (name, (x, y)) in names.into_iter().zip(boxes) {
        let at = (lo + x / scale.0, hi - y / scale.1);
        chart.draw_series(std::iter::once(Text::new(
            name,
            at,
            (FONT, LABEL_PX as u32),
        )))?;
    }
    let mut lines = vec![format!(
        "{ROLES_LINE}; node fill: orange = Lf, light blue = Rf; thick black ring = motor"
    )];
    if p.net.family.has_gas() {
        lines.push("coloured halo and thin ring: the node emits (purple gas 1, teal gas 2) within that radius; the table gives when".to_string());
    }
    lines.push(if p.net.fully_recurrent {
        "connections: every pair of distinct nodes, weight +1 (fully recurrent), not drawn; self-connections in the table".to_string()
    } else {
        "lines: connection j -> i from the arcs (red excitatory, blue inhibitory; the dot marks the receiving end)".to_string()
    });
    Ok(lines)
}

const LABEL_PX: i32 = 13;

/// Top-left corners (px, y down) for the labels of nodes at `nodes` (px): each label takes the
/// first of eight places around its node that overlaps no node and no label placed before it,
/// inside the `(width, height)` plot; the least-overlapping place when none is free.
fn place_labels(
    nodes: &[(f64, f64)],
    names: &[String],
    node: f64,
    plot: (f64, f64),
) -> Vec<(f64, f64)> {
    type Rect = (f64, f64, f64, f64); // x0, y0, x1, y1
    let overlap = |a: Rect, b: Rect| {
        let w = (a.2.min(b.2) - a.0.max(b.0)).max(0.0);
        let h = (a.3.min(b.3) - a.1.max(b.1)).max(0.0);
        w * h
    };
    let discs: Vec<Rect> = nodes
        .iter()
        .map(|&(x, y)| (x - node, y - node, x + node, y + node))
        .collect();
    let mut placed: Vec<Rect> = Vec::new();
    let h = f64::from(LABEL_PX) + 2.0;
    let gap = node + 3.0;
    for (&(x, y), name) in nodes.iter().zip(names) {
        let w = 0.62 * f64::from(LABEL_PX) * name.chars().count() as f64;
        let places = [
            (x + gap, y - h / 2.0),
            (x + gap * 0.7, y - gap * 0.7 - h),
            (x + gap * 0.7, y + gap * 0.7),
            (x - gap - w, y - h / 2.0),
            (x - gap * 0.7 - w, y - gap * 0.7 - h),
            (x - gap * 0.7 - w, y + gap * 0.7),
            (x - w / 2.0, y - gap - h),
            (x - w / 2.0, y + gap),
        ];
        let cost = |&(x0, y0): &(f64, f64)| {
            let r = (x0, y0, x0 + w, y0 + h);
            let outside = if x0 < 0.0 || y0 < 0.0 || x0 + w > plot.0 || y0 + h > plot.1 {
                w * h
            } else {
                0.0
            };
            discs
                .iter()
                .chain(&placed)
                .map(|&o| overlap(r, o))
                .sum::<f64>()
                + outside
        };
        // the first free place, else the least covered one (ties: the earlier place)
        let best = places
            .iter()
            .find(|q| cost(q) == 0.0)
            .copied()
            .unwrap_or_else(|| {
                *places
                    .iter()
                    .min_by(|a, b| cost(a).total_cmp(&cost(b)))
                    .expect("eight places")
            });
        placed.push((best.0, best.1, best.0 + w, best.1 + h));
    }
    placed.into_iter().map(|r| (r.0, r.1)).collect()
}

/// The connection matrix of a fully connected type; returns its legend lines.
fn draw_matrix<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Phenotype,
    readings: &Readings,
) -> std::result::Result<Vec<String>, DrawingAreaErrorKind<DB::ErrorType>> {
    let n = p.n;
    let (values, what): (Vec<f64>, &str) = match p.net.family {
        Family::Pnn { .. } => (
            (0..n * n).map(|k| pnn_sign(p, readings, k / n) * p.eta[k % n]).collect(),
            "the evolved sign of node j's outgoing synapses x the learning rate eta_i of node i's incoming ones",
        ),
        Family::CtrnnPnn => (
            (0..n * n).map(|k| p.weights[k] * p.plastic0[k]).collect(),
            "the evolved initial weight w0 = sign(w0) 4 m0 (its magnitude adapts during the trial)",
        ),
        Family::Ctrnn | Family::GasNet { .. } => (p.weights.clone(), "the evolved weight"),
    };
    let vmax = values.iter().fold(1e-9f64, |m, v| m.max(v.abs()));
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .x_label_area_size(60)
        .y_label_area_size(70)
        .build_cartesian_2d((0..n - 1).into_segmented(), (0..n - 1).into_segmented())?;
    let centre = |v: &SegmentValue<usize>| match v {
        SegmentValue::CenterOf(k) if *k < n => node_name(p, *k),
        _ => String::new(),
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("to node i")
        .y_desc("from node j")
        .x_labels(n)
        .y_labels(n)
        .x_label_formatter(&centre)
        .y_label_formatter(&centre)
        .label_style((FONT, 10))
        .draw()?;
    chart.draw_series(
        (0..n)
            .flat_map(|j| (0..n).map(move |i| (j, i)))
            .map(|(j, i)| {
                let v = values[j * n + i] / vmax;
                let c = if v >= 0.0 {
                    RED.mix(v.min(1.0))
                } else {
                    BLUE.mix((-v).min(1.0))
                };
                Rectangle::new(
                    [
                        (SegmentValue::Exact(i), SegmentValue::Exact(j)),
                        (SegmentValue::Exact(i + 1), SegmentValue::Exact(j + 1)),
                    ],
                    c.filled(),
                )
            }),
    )?;
    let mut lines = vec![
        format!("cell (j, i): {what}; red positive, blue negative, full colour = {vmax:.3}"),
        ROLES_LINE.to_string(),
    ];
    if p.net.family.draws_fresh_weights() {
        lines.push(
            "the weights themselves start random in [0, 0.1] in every evaluation and change by the rules in the table"
                .to_string(),
        );
    }
    Ok(lines)
}

/// The sign of PNN node j's outgoing synapses as expressed under the readings.
fn pnn_sign(p: &Phenotype, readings: &Readings, j: usize) -> f64 {
    match readings.pnn_signs {
        PnnSigns::Outgoing => p.sign[j],
        PnnSigns::None => 1.0,
    }
}

/// Column headings and one row per node: every per-node gene the diagram does not show.
struct NodeTable {
    head: Vec<&'static str>,
    rows: Vec<Vec<String>>,
    notes: Vec<String>,
}

fn node_table(p: &Phenotype, readings: &Readings) -> NodeTable {
    let family = p.net.family;
    let gasnet = family.is_gasnet_family();
    let emits = family.has_gas() && p.emitters.len() == p.n;
    let mut head = vec!["node"];
    if family.has_tau() || gasnet {
        head.push("bias");
    }
    if family.has_tau() {
        head.push("tau (s)");
    }
    if gasnet {
        head.extend(["k0", "self"]);
    }
    if family.is_pnn() {
        head.push("sign");
    }
    if family.is_plastic() {
        head.extend(["rule", "eta"]);
    }
    if emits {
        head.push("emits");
    }
    let rows = (0..p.n)
        .map(|i| {
            let mut r = vec![node_name(p, i)];
            if family.has_tau() || gasnet {
                r.push(format!("{:+.3}", p.bias[i]));
            }
            if family.has_tau() {
                r.push(format!("{:.3e}", p.tau[i]));
            }
            if gasnet {
                r.push(format!("{}", GAINS[p.gain_index[i]]));
                let w = p.weights[i * p.n + i];
                r.push(
                    if w > 0.0 {
                        "+1"
                    } else if w < 0.0 {
                        "-1"
                    } else {
                        "-"
                    }
                    .to_string(),
                );
            }
            if family.is_pnn() {
                r.push(format!("{:+}", pnn_sign(p, readings, i)));
            }
            if family.is_plastic() {
                r.push(RULES[p.rule[i]].to_string());
                r.push(format!("{}", p.eta[i]));
            }
            if let Some(e) = p.emitters.get(i).filter(|_| emits) {
                let when = ["never", "elec", "g1>0.1", "g2>0.1"][e.trigger.min(3)];
                r.push(if e.trigger == 0 {
                    "-".to_string()
                } else {
                    format!("g{} {:.2} {when}", e.gas + 1, e.radius)
                });
            }
            r
        })
        .collect();
    let mut notes = Vec::new();
    if gasnet {
        notes.push("k0: gain index's value in P; self: rec gene".to_string());
    }
    if emits {
        notes.push("emits: gas, radius (plane units), when".to_string());
        notes.push(
            "(elec = when electrically active, g1>0.1 = while gas 1 > 0.1 at it)".to_string(),
        );
    }
    if family.is_pnn() && readings.pnn_signs == PnnSigns::None {
        notes.push("pnn_signs = none: every synapse excitatory".to_string());
    }
    NodeTable { head, rows, notes }
}

/// The node table, columns sized to their longest entry.
fn draw_table<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    t: &NodeTable,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let height = area.dim_in_pixel().1 as i32;
    let lines = t.rows.len() as i32 + 2 + t.notes.len() as i32;
    let row = (height / lines.max(1)).clamp(12, 26);
    let size = (row - 3).min(14);
    let char_px = 0.6 * f64::from(size);
    let mut x = 8;
    for (c, head) in t.head.iter().enumerate() {
        let widest = t
            .rows
            .iter()
            .map(|r| r[c].chars().count())
            .chain([head.len()])
            .max()
            .unwrap_or(1);
        area.draw(&Text::new(head.to_string(), (x, 24), (FONT, size as u32)))?;
        for (k, r) in t.rows.iter().enumerate() {
            area.draw(&Text::new(
                r[c].clone(),
                (x, 24 + row * (k as i32 + 1)),
                (FONT, size as u32),
            ))?;
        }
        x += (char_px * widest as f64) as i32 + 12;
    }
    let rule = 24 + row - 4;
    area.draw(&PathElement::new(
        vec![(8, rule), (x, rule)],
        BLACK.stroke_width(1),
    ))?;
    for (k, note) in t.notes.iter().enumerate() {
        let y = 24 + row * (t.rows.len() as i32 + 1 + k as i32) + 6;
        area.draw(&Text::new(note.clone(), (8, y), (FONT, (size - 1) as u32)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::genome::{types, Genome};
    use crate::rng::{Purpose, Stream};

    #[test]
    fn every_type_has_one_table_row_per_node_with_every_column() {
        let readings = Readings::default();
        for net in types::all() {
            let mut rng = Stream::new(net.id, 0, Purpose::InitialPopulation, 0);
            let g = Genome::random(net, &readings, &mut rng);
            let p = crate::phenotype::decode(&g, &readings, crate::records::genome_file::NO_KEY);
            let t = node_table(&p, &readings);
            assert_eq!(t.rows.len(), net.cells, "{}", net.id);
            assert!(t.rows.iter().all(|r| r.len() == t.head.len()), "{}", net.id);
            // what evolved per node is in the table: a time constant where eq. 2 has one,
            // the rule and rate of every plastic node, the emission of every gas node
            assert_eq!(
                t.head.contains(&"tau (s)"),
                net.family.has_tau(),
                "{}",
                net.id
            );
            assert_eq!(
                t.head.contains(&"rule"),
                net.family.is_plastic(),
                "{}",
                net.id
            );
            assert_eq!(
                t.head.contains(&"emits"),
                net.family.has_gas(),
                "{}",
                net.id
            );
        }
    }

    #[test]
    fn labels_cover_no_node_and_no_other_label_when_there_is_room() {
        // a tight cluster of six nodes, 30 px apart, in a large plot
        let nodes: Vec<(f64, f64)> = (0..6)
            .map(|k| {
                (
                    300.0 + 30.0 * f64::from(k % 3),
                    300.0 + 30.0 * f64::from(k / 3),
                )
            })
            .collect();
        let names: Vec<String> = (0..6).map(|k| format!("{} LK", k + 1)).collect();
        let at = place_labels(&nodes, &names, 11.0, (800.0, 800.0));
        let h = f64::from(LABEL_PX) + 2.0;
        let rect = |k: usize| {
            let w = 0.62 * f64::from(LABEL_PX) * names[k].chars().count() as f64;
            (at[k].0, at[k].1, at[k].0 + w, at[k].1 + h)
        };
        let meets = |a: (f64, f64, f64, f64), b: (f64, f64, f64, f64)| {
            a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
        };
        for a in 0..6 {
            for b in 0..6 {
                let (x, y) = nodes[b];
                assert!(
                    !meets(rect(a), (x - 11.0, y - 11.0, x + 11.0, y + 11.0)),
                    "label {a} on node {b}"
                );
                if a != b {
                    assert!(!meets(rect(a), rect(b)), "labels {a} and {b}");
                }
            }
        }
    }
}
