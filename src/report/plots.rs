//! Figures, drawn with plotters into PNG (bitmap, with the bundled DejaVu Sans font) and SVG:
//! fitness curves per type, Figure 1 (joint angles over time) and Figure 2 (stick-figure
//! frames); plus the animated SVG of a whole trial (hand-written SMIL, which plotters cannot
//! animate).

use crate::error::{Error, Result};
use crate::report::output::Output;
use crate::simulate::Sample;
use gaswalk_kernels::biped::model::BipedModel;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

pub(super) const FONT: &str = "sans-serif";

/// Register the bundled DejaVu Sans with plotters (its `ab_glyph` text needs registered fonts),
/// under the three generic families, so that every figure drawn in this process has text:
/// ours, and criterion's benchmark plots.
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        for family in [FONT, "serif", "monospace"] {
            let _ = plotters::style::register_font(
                family,
                FontStyle::Normal,
                include_bytes!("../../assets/DejaVuSans.ttf"),
            );
        }
    });
}

fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> Error + '_ {
    move |e| {
        // plotters reports an I/O failure as a debug dump of nested errors: keep the OS's
        // own words when they are in it
        let text = e.to_string();
        let os = ["message: \"", "error: \""].iter().find_map(|key| {
            text.split_once(key)
                .and_then(|(_, rest)| rest.split_once('"'))
                .map(|(m, _)| m.to_string())
        });
        Error::Run(match os {
            Some(m) => format!("{}: could not write the figure ({m})", path.display()),
            None => format!("{}: could not draw the figure: {text}", path.display()),
        })
    }
}

/// A figure that can be drawn on any plotters backend.
pub(super) trait Figure {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
}

/// Draw the same figure as `<stem>.png` and `<stem>.svg` into `out`.
pub(super) fn both<F: Figure>(
    out: &mut Output,
    stem: &Path,
    size: (u32, u32),
    fig: &F,
) -> Result<()> {
    register_font();
    // the stem is a name, dots and all: `net.1` gives net.1.png, not net.png
    let with = |ext: &str| {
        let mut name = stem.as_os_str().to_owned();
        name.push(format!(".{ext}"));
        std::path::PathBuf::from(name)
    };
    let (png, svg) = (with("png"), with("svg"));
    let (width, height) = size;
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        root.fill(&WHITE).map_err(err(&png))?;
        fig.draw(&root).map_err(err(&png))?;
        root.present().map_err(err(&png))?;
    }
    let png_bytes = encode_png(&pixels, size).map_err(err(&png))?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        root.fill(&WHITE).map_err(err(&svg))?;
        fig.draw(&root).map_err(err(&svg))?;
        root.present().map_err(err(&svg))?;
    }
    out.add(png, png_bytes);
    out.add(svg, text.into_bytes());
    Ok(())
}

/// An RGB image as PNG bytes, losslessly and as small as the png crate makes it: no row
/// filter and its best deflate level. Plots are flat colour with long runs, on which the
/// unfiltered rows compress 2-4x better than the filters plotters' own encoder picks
/// (measured on docs/results/figures, 2026-12-22). Pure Rust (miniz_oxide), so the bytes are
/// the same on every platform.
fn encode_png(
    rgb: &[u8],
    (width, height): (u32, u32),
) -> std::result::Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Best);
    encoder.set_filter(png::FilterType::NoFilter);
    encoder.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(bytes)
}

/// One type's curve: generation -> (mean, min, max) over its runs of the best-so-far.
pub struct Curve {
    pub label: String,
    pub points: Vec<(f64, f64, f64, f64)>,
    /// The paper's Table 2 peak for the type, drawn as a reference line.
    pub paper_peak: Option<f64>,
}

struct Curves<'a>(&'a [Curve]);

/// Fitness curves: one panel per type (each with its own scale), mean best-so-far over runs
/// with the min-max band, and the paper's Table 2 peak as a dashed line.
pub fn fitness_curves(out: &mut Output, stem: &Path, curves: &[Curve]) -> Result<()> {
    let rows = curves.len().div_ceil(4) as u32;
    both(out, stem, (1600, 330 * rows.max(1) + 40), &Curves(curves))
}

impl Figure for Curves<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let curves = self.0;
        let rows = curves.len().div_ceil(4);
        let (root, legend) = root.split_vertically(root.dim_in_pixel().1 - 40);
        legend.draw(&Text::new(
            "line: mean over runs of the best fitness so far; band: its lowest to highest run; dashed: the paper's Table 2 peak (m). Each panel has its own scale.",
            (12, 10),
            (FONT, 15),
        ))?;
        let panels = root.split_evenly((rows, 4));
        for (panel, c) in panels.iter().zip(curves) {
            let ymax = c
                .points
                .iter()
                .map(|p| p.3)
                .chain(c.paper_peak)
                .fold(0.1, f64::max)
                * 1.08;
            let ymin = c.points.iter().map(|p| p.2).fold(0.0, f64::min);
            let gmax = c.points.last().map_or(1.0, |p| p.0.max(1.0));
            let mut chart = ChartBuilder::on(panel)
                .caption(&c.label, (FONT, 18))
                .margin(10)
                .x_label_area_size(38)
                .y_label_area_size(52)
                .build_cartesian_2d(0.0..gmax, ymin..ymax)?;
            let digits = if ymax < 3.0 { 1 } else { 0 };
            chart
                .configure_mesh()
                .x_desc("generation")
                .y_desc("best so far (m)")
                .x_labels(6)
                .y_labels(6)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_label_formatter(&|v| format!("{v:.digits$}"))
                .light_line_style(WHITE)
                .label_style((FONT, 13))
                .draw()?;
            if let Some(pp) = c.paper_peak {
                let dashes = (0..40).map(|k| {
                    let (a, b) = (k as f64 * gmax / 40.0, (k as f64 + 0.5) * gmax / 40.0);
                    PathElement::new(vec![(a, pp), (b, pp)], BLACK.mix(0.6).stroke_width(1))
                });
                chart.draw_series(dashes)?;
            }
            let mut band: Vec<(f64, f64)> = c.points.iter().map(|p| (p.0, p.3)).collect();
            band.extend(c.points.iter().rev().map(|p| (p.0, p.2)));
            chart.draw_series(std::iter::once(Polygon::new(band, BLUE.mix(0.18))))?;
            chart.draw_series(LineSeries::new(
                c.points.iter().map(|p| (p.0, p.1)),
                BLUE.stroke_width(2),
            ))?;
        }
        Ok(())
    }
}

struct Angles<'a>(&'a [Sample], &'a str, (f64, f64));

/// Figure 1: hip and knee angles (degrees) over time (s): the window `window` (s) on top,
/// where the gait can be read, the whole trace below; the legend beside the panels.
pub fn joint_angles(
    out: &mut Output,
    stem: &Path,
    samples: &[Sample],
    title: &str,
    window: (f64, f64),
) -> Result<()> {
    both(out, stem, (1300, 760), &Angles(samples, title, window))
}

const ANGLE_SERIES: [(&str, usize, RGBColor); 4] = [
    ("left hip", 3, RED),
    ("right hip", 4, BLUE),
    ("left knee", 5, RGBColor(230, 140, 0)),
    ("right knee", 6, RGBColor(0, 150, 60)),
];

impl Figure for Angles<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (samples, title, window) = (self.0, self.1, self.2);
        let root = root.titled(title, (FONT, 20))?;
        let (plots, legend) = root.split_horizontally(root.dim_in_pixel().0 - 150);
        for (k, (name, _, color)) in ANGLE_SERIES.iter().enumerate() {
            let y = 60 + 28 * k as i32;
            legend.draw(&PathElement::new(
                vec![(8, y), (38, y)],
                color.stroke_width(3),
            ))?;
            legend.draw(&Text::new(*name, (46, y - 8), (FONT, 15)))?;
        }
        let tmax = samples.last().map_or(1.0, |s| s.t.max(0.1));
        let deg = 180.0 / std::f64::consts::PI;
        let all = samples
            .iter()
            .flat_map(|s| s.q[3..7].iter().map(move |v| v * deg));
        let (lo, hi) = all.fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        let (w0, w1) = (window.0.max(0.0), window.1.min(tmax).max(window.0 + 0.1));
        // the readable window and the whole trial; one panel when the window is the trial
        let whole = w0 <= 0.0 && w1 >= tmax - 1e-9;
        let panels = plots.split_evenly((if whole { 1 } else { 2 }, 1));
        for (p, panel) in panels.iter().enumerate() {
            let p = if whole { 1 } else { p };
            let (t0, t1, caption) = if p == 0 {
                (w0, w1, format!("{w0:.1} to {w1:.1} s"))
            } else {
                (0.0, tmax, format!("all of it (0 to {tmax:.1} s)"))
            };
            let mut chart = ChartBuilder::on(panel)
                .caption(caption, (FONT, 15))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(t0..t1, (lo - 5.0)..(hi + 5.0))?;
            chart
                .configure_mesh()
                .x_desc("time (s)")
                .y_desc("joint angle (deg)")
                .label_style((FONT, 13))
                .draw()?;
            // a replay simulated past the trial's end marks where it ended
            if let Some(end) = samples.iter().position(|s| s.status != 0.0) {
                let t_end = samples[end].t;
                if end + 1 < samples.len() && t_end >= t0 && t_end <= t1 {
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(t_end, lo - 5.0), (t_end, hi + 5.0)],
                        BLACK.mix(0.6).stroke_width(2),
                    )))?;
                    chart.draw_series(std::iter::once(Text::new(
                        " trial over",
                        (t_end, hi + 4.0),
                        (FONT, 13),
                    )))?;
                }
            }
            for (_, k, color) in ANGLE_SERIES {
                chart.draw_series(LineSeries::new(
                    samples
                        .iter()
                        .filter(|s| s.t >= t0 - 1e-9 && s.t <= t1 + 1e-9)
                        .map(|s| (s.t, s.q[k] * deg)),
                    color.stroke_width(2),
                ))?;
            }
        }
        Ok(())
    }
}

/// Points of the stick figure in the plane: head, hip, knees, feet.
pub fn stick(s: &Sample, m: &BipedModel) -> [(f64, f64); 6] {
    let (x, z, p) = (s.q[0], s.q[1], s.q[2]);
    let trunk = 2.0 * m.trunk_com;
    let head = (x - trunk * p.sin(), z + trunk * p.cos());
    let knee = |h: f64| {
        (
            x + m.thigh_length * (p + h).sin(),
            z - m.thigh_length * (p + h).cos(),
        )
    };
    [
        head,
        (x, z),
        knee(s.q[3]),
        (s.foot[0], s.foot[1]),
        knee(s.q[4]),
        (s.foot[2], s.foot[3]),
    ]
}

struct Frames<'a>(&'a [Sample], &'a [usize], &'a BipedModel, &'a str);

/// Figure 2: stick-figure frames at the chosen sample indices, one panel each, with the
/// ground line and the feet marked (filled: in contact).
pub fn stick_frames(
    out: &mut Output,
    stem: &Path,
    samples: &[Sample],
    frames: &[usize],
    m: &BipedModel,
    title: &str,
) -> Result<()> {
    // two rows from five frames on, so that a page 800 px wide still shows readable ticks
    let (rows, cols) = frame_grid(frames.len());
    both(
        out,
        stem,
        (400 * cols as u32, 60 + 430 * rows as u32),
        &Frames(samples, frames, m, title),
    )
}

/// Rows and columns of Figure 2's panels.
fn frame_grid(n: usize) -> (usize, usize) {
    let rows = if n > 4 { 2 } else { 1 };
    (rows, n.max(1).div_ceil(rows))
}

impl Figure for Frames<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (samples, frames, m, title) = (self.0, self.1, self.2, self.3);
        let root = root.titled(title, (FONT, 24))?;
        let (root, legend) = root.split_vertically(root.dim_in_pixel().1 - 32);
        legend.draw(&Text::new(
            "red: left leg, blue: right leg; foot filled: on the ground; metres, equal scale",
            (10, 4),
            (FONT, 20),
        ))?;
        let (rows, cols) = frame_grid(frames.len());
        let panels = root.split_evenly((rows, cols));
        let (z_lo, z_hi) = (-0.05, 1.55);
        for (k, (panel, &i)) in panels.iter().zip(frames.iter()).enumerate() {
            let s = &samples[i.min(samples.len() - 1)];
            let x0 = s.q[0];
            // equal aspect: the x span follows the plot area's shape (1 m across = 1 m up)
            let (y_label, x_label, margin, caption) =
                (if k % cols == 0 { 60 } else { 20 }, 50, 8, 30);
            let (pw, ph) = panel.dim_in_pixel();
            let plot_w = pw.saturating_sub(y_label + 2 * margin).max(10) as f64;
            let plot_h = ph.saturating_sub(x_label + 2 * margin + caption).max(10) as f64;
            let half = 0.5 * (z_hi - z_lo) * plot_w / plot_h;
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    if s.status != 0.0 {
                        format!("t = {:.2} s (trial over)", s.t)
                    } else {
                        format!("t = {:.2} s", s.t)
                    },
                    (FONT, 20),
                )
                .margin(margin)
                .x_label_area_size(x_label)
                .y_label_area_size(y_label)
                .build_cartesian_2d((x0 - half)..(x0 + half), z_lo..z_hi)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(3)
                .y_labels(4)
                .x_desc("x (m)")
                .y_desc(if k % cols == 0 { "z (m)" } else { "" })
                .x_label_formatter(&|v| format!("{v:.1}"))
                .label_style((FONT, 17))
                .draw()?;
            chart.draw_series(LineSeries::new(
                [(x0 - half, 0.0), (x0 + half, 0.0)],
                BLACK.stroke_width(2),
            ))?;
            let p = stick(s, m);
            let line = |a: (f64, f64), b: (f64, f64), c: RGBColor| {
                PathElement::new(vec![a, b], c.stroke_width(3))
            };
            chart.draw_series([
                line(p[0], p[1], BLACK),
                line(p[1], p[2], RED),
                line(p[2], p[3], RED),
                line(p[1], p[4], BLUE),
                line(p[4], p[5], BLUE),
            ])?;
            for (foot, at, c) in [(0, p[3], RED), (1, p[5], BLUE)] {
                let style = if s.contact[foot] > 0.5 {
                    c.filled()
                } else {
                    c.stroke_width(2)
                };
                chart.draw_series(std::iter::once(Circle::new(at, 5, style)))?;
            }
            chart.draw_series(std::iter::once(Circle::new(p[0], 7, BLACK.filled())))?;
        }
        Ok(())
    }
}

/// An animated SVG of the trial (plays in a browser): one frame per `every` samples, each
/// shown for its share of the trial's duration, the camera following the hip.
pub fn animation_svg(samples: &[Sample], m: &BipedModel, every: usize, title: &str) -> String {
    use std::fmt::Write;
    let frames: Vec<&Sample> = samples.iter().step_by(every.max(1)).collect();
    let duration = samples.last().map_or(1.0, |s| s.t.max(0.1));
    let (w, h, scale) = (800.0, 400.0, 220.0);
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"><rect width="100%" height="100%" fill="white"/><text x="10" y="22" font-family="sans-serif" font-size="16">{title}</text>"#
    );
    let ground = h - 40.0;
    let _ = write!(
        svg,
        r#"<line x1="0" y1="{ground}" x2="{w}" y2="{ground}" stroke="black" stroke-width="2"/>"#
    );
    let n = frames.len();
    for (k, s) in frames.iter().enumerate() {
        let p = stick(s, m);
        let x0 = s.q[0];
        let tx = |pt: (f64, f64)| (w / 2.0 + (pt.0 - x0) * scale, ground - pt.1 * scale);
        let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        // the first frame is visible without animation, so a static viewer shows it
        let _ = if k == 0 {
            write!(
                svg,
                r#"<g visibility="visible"><animate attributeName="visibility" values="visible;hidden" keyTimes="0;{b:.5}" dur="{duration:.2}s" repeatCount="indefinite" calcMode="discrete"/>"#
            )
        } else {
            write!(
                svg,
                r#"<g visibility="hidden"><animate attributeName="visibility" values="hidden;visible;hidden" keyTimes="0;{a:.5};{b:.5}" dur="{duration:.2}s" repeatCount="indefinite" calcMode="discrete"/>"#
            )
        };
        // ground ticks every 0.5 m, moving with the camera
        let first = ((x0 - 2.0) / 0.5).floor() as i64;
        for t in first..first + 9 {
            let gx = w / 2.0 + (t as f64 * 0.5 - x0) * scale;
            let _ = write!(
                svg,
                r#"<line x1="{gx:.1}" y1="{ground}" x2="{gx:.1}" y2="{:.1}" stroke="gray"/><text x="{gx:.1}" y="{:.1}" font-family="sans-serif" font-size="11" fill="gray">{:.1} m</text>"#,
                ground + 8.0,
                ground + 22.0,
                t as f64 * 0.5
            );
        }
        for (i, j, c) in [
            (0, 1, "black"),
            (1, 2, "red"),
            (2, 3, "red"),
            (1, 4, "blue"),
            (4, 5, "blue"),
        ] {
            let (u, v) = (tx(p[i]), tx(p[j]));
            let _ = write!(
                svg,
                r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{c}" stroke-width="4" stroke-linecap="round"/>"#,
                u.0, u.1, v.0, v.1
            );
        }
        for (foot, at, c) in [(0, p[3], "red"), (1, p[5], "blue")] {
            let f = tx(at);
            let fill = if s.contact[foot] > 0.5 { c } else { "white" };
            let _ = write!(
                svg,
                r#"<circle cx="{:.1}" cy="{:.1}" r="6" fill="{fill}" stroke="{c}" stroke-width="2"/>"#,
                f.0, f.1
            );
        }
        let hd = tx(p[0]);
        let _ = write!(
            svg,
            r#"<circle cx="{:.1}" cy="{:.1}" r="8" fill="black"/>"#,
            hd.0, hd.1
        );
        let _ = write!(
            svg,
            r#"<text x="10" y="44" font-family="sans-serif" font-size="14">t = {:.2} s, x = {:.2} m (red: left leg, blue: right leg; filled foot: in contact)</text></g>"#,
            s.t, x0
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// The bars, the loss's caption, and where to draw a reference line (version 2's 0.5).
/// The sweep plot's loss panel: which loss, and the calibration's choice when it makes one.
pub struct SweepLoss<'a> {
    /// "L3" or "L" (version 2).
    pub name: &'a str,
    /// Whether the sweep chooses a body by this loss (else the loss is shown as a figure of
    /// closeness only).
    pub chooses: bool,
    /// The chosen variant and the tie band [lowest, lowest + tie] it was chosen in.
    pub chosen: Option<(&'a str, f64, f64)>,
}

struct SweepBars<'a>(
    &'a [(String, f64, usize)],
    String,
    Option<(&'a str, f64, f64)>,
);

/// The sweep at a glance: the calibration loss per variant (top; the chosen variant in orange
/// and the tie band it was chosen in shaded) and how many principal results hold (bottom),
/// one bar per variant in sweep order. Per variant: (name, loss, results holding).
pub fn sweep_bars(
    out: &mut Output,
    stem: &Path,
    bars: &[(String, f64, usize)],
    loss: &SweepLoss,
) -> Result<()> {
    // each bar's slot wide enough for its label (about 7 px per character at size 12)
    let longest = bars.iter().map(|b| b.0.chars().count()).max().unwrap_or(0) as u32;
    let slot = (7 * longest + 16).max(70);
    let width = (160 + slot * bars.len() as u32).max(700);
    let caption = match (loss.chooses, loss.chosen) {
        (true, Some((name, ..))) => format!(
            "calibration loss {} per variant (lower: closer to the paper); chosen: {name} (orange), in the shaded tie band",
            loss.name
        ),
        (true, None) => format!("calibration loss {} per variant (lower: closer to the paper)", loss.name),
        (false, _) => format!(
            "calibration loss {} of each variant's study (lower: closer to the paper; this sweep chooses nothing)",
            loss.name
        ),
    };
    // and wide enough for the caption (about 8 px per character at its size)
    let width = width.max(8 * caption.chars().count() as u32 + 60);
    both(
        out,
        stem,
        (width, 760),
        &SweepBars(bars, caption, loss.chosen),
    )
}

impl Figure for SweepBars<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let bars = self.0;
        let n = bars.len().max(1);
        let panels = root.split_evenly((2, 1));
        let lmax = bars.iter().map(|b| b.1).fold(0.5, f64::max) * 1.1;
        let label = |x: &f64| -> String {
            let k = x.round() as usize;
            if (x - k as f64).abs() < 1e-6 && k < n {
                bars[k].0.clone()
            } else {
                String::new()
            }
        };
        for (p, panel) in panels.iter().enumerate() {
            let (title, ymax, ydesc) = if p == 0 {
                (self.1.as_str(), lmax, "loss")
            } else {
                (
                    "principal results that hold (of 11)",
                    11.0,
                    "results holding",
                )
            };
            let mut chart = ChartBuilder::on(panel)
                .caption(title, (FONT, 18))
                .margin(12)
                .x_label_area_size(70)
                .y_label_area_size(50)
                .build_cartesian_2d(-0.6..(n as f64 - 0.4), 0.0..ymax)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(n)
                .x_label_formatter(&label)
                .y_label_formatter(&|y: &f64| {
                    if p == 0 {
                        format!("{y:.1}")
                    } else {
                        format!("{y:.0}")
                    }
                })
                .y_desc(ydesc)
                .label_style((FONT, 12))
                .draw()?;
            if let (0, Some((_, low, high))) = (p, self.2) {
                let orange = RGBColor(235, 130, 0);
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(-0.6, low), (n as f64 - 0.4, high)],
                    orange.mix(0.3).filled(),
                )))?;
                for y in [low, high] {
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(-0.6, y), (n as f64 - 0.4, y)],
                        orange.stroke_width(1),
                    )))?;
                }
            }
            let chosen = self.2.map(|c| c.0);
            chart.draw_series(bars.iter().enumerate().map(|(k, b)| {
                let v = if p == 0 { b.1 } else { b.2 as f64 };
                let c = match p {
                    0 if chosen == Some(b.0.as_str()) => RGBColor(235, 130, 0).mix(0.85),
                    0 => BLUE.mix(0.6),
                    _ => GREEN.mix(0.6),
                };
                Rectangle::new([(k as f64 - 0.35, 0.0), (k as f64 + 0.35, v)], c.filled())
            }))?;
        }
        Ok(())
    }
}

struct NetworkTrace<'a>(&'a crate::trace::Trace, &'a str);

/// What the network did over the trial (`replay --trace`): every node's output (top), the
/// gas concentrations at the nodes (gas 1 red, gas 2 blue; types with gas) and the plastic
/// weights' mean and range (plastic types), against time.
pub fn network_trace(
    out: &mut Output,
    stem: &Path,
    trace: &crate::trace::Trace,
    title: &str,
) -> Result<()> {
    let t = trace.traced;
    let panels = 1 + t.gas as u32 + t.plastic as u32;
    both(
        out,
        stem,
        (1300, 60 + 320 * panels),
        &NetworkTrace(trace, title),
    )
}

impl Figure for NetworkTrace<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (trace, title) = (self.0, self.1);
        let root = root.titled(title, (FONT, 20))?;
        let t = trace.traced;
        let n_panels = 1 + t.gas as usize + t.plastic as usize;
        let panels = root.split_evenly((n_panels, 1));
        let tmax = trace.steps.last().map_or(1.0, |s| s.t.max(0.1));
        let series = |f: &dyn Fn(&crate::trace::TraceStep) -> f32| {
            trace
                .steps
                .iter()
                .map(|s| (s.t, f(s) as f64))
                .collect::<Vec<(f64, f64)>>()
        };
        let range = |lines: &[Vec<(f64, f64)>]| {
            let (lo, hi) = lines
                .iter()
                .flatten()
                .map(|p| p.1)
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            if lo.is_finite() && hi > lo {
                (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
            } else {
                (lo.min(0.0) - 0.5, hi.max(0.0) + 0.5)
            }
        };
        let mut k = 0;
        let mut panel = |caption: &str,
                         y_desc: &str,
                         lines: Vec<(Vec<(f64, f64)>, RGBColor)>|
         -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
            let ys: Vec<Vec<(f64, f64)>> = lines.iter().map(|l| l.0.clone()).collect();
            let (lo, hi) = range(&ys);
            let mut chart = ChartBuilder::on(&panels[k])
                .caption(caption, (FONT, 15))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..tmax, lo..hi)?;
            chart
                .configure_mesh()
                .x_desc("time (s)")
                .y_desc(y_desc)
                .label_style((FONT, 13))
                .draw()?;
            for (points, color) in lines {
                chart.draw_series(LineSeries::new(points, color.mix(0.7).stroke_width(1)))?;
            }
            k += 1;
            Ok(())
        };
        let palette = |i: usize| Palette99::pick(i).to_rgba().rgb();
        let nodes = trace.nodes;
        panel(
            &format!("output of each of the {nodes} nodes"),
            "node output",
            (0..nodes)
                .map(|i| {
                    let (r, g, b) = palette(i);
                    (series(&|s| s.output[i]), RGBColor(r, g, b))
                })
                .collect(),
        )?;
        if t.gas {
            let mut lines: Vec<(Vec<(f64, f64)>, RGBColor)> = Vec::new();
            for i in 0..nodes {
                lines.push((series(&|s| s.gas1[i]), RED));
                lines.push((series(&|s| s.gas2[i]), BLUE));
            }
            panel(
                "gas concentration at each node (gas 1 red, gas 2 blue)",
                "concentration",
                lines,
            )?;
        }
        if t.plastic {
            let at =
                |k: usize| move |s: &crate::trace::TraceStep| s.plastic.map_or(f32::NAN, |p| p[k]);
            panel(
                "adaptive weights: mean (black), minimum and maximum (grey)",
                "weight",
                vec![
                    (series(&at(1)), RGBColor(150, 150, 150)),
                    (series(&at(2)), RGBColor(150, 150, 150)),
                    (series(&at(0)), BLACK),
                ],
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod png_encoding {
    /// The encoder is lossless: a drawn figure's pixels come back from its PNG bytes.
    #[test]
    fn a_figure_png_decodes_to_the_pixels_drawn() {
        let (w, h) = (37u32, 11u32);
        let rgb: Vec<u8> = (0..w * h * 3).map(|i| (i * 7 % 251) as u8).collect();
        let bytes = super::encode_png(&rgb, (w, h)).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
            .read_info()
            .unwrap();
        let mut back = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut back).unwrap();
        assert_eq!((info.width, info.height), (w, h));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(&back[..info.buffer_size()], &rgb[..]);
    }
}
