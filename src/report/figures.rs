//! The report's figures: fitness curves, Figures 1 and 2 and the network of each type's
//! best run, and the gallery of the census classes.
use crate::error::Result;
use crate::replay::replay;
use crate::report::load::RunResult;
use crate::report::load::TypeResult;
use crate::report::network;
use crate::report::output::Output;
use crate::report::paper::paper_rows;
use crate::report::plots;
use crate::report::stats;
use rayon::prelude::*;
use std::fmt::Write;
use std::path::PathBuf;

/// Mean, min and max over runs of the best-so-far, per generation.
pub(super) fn curve_of(t: &TypeResult) -> plots::Curve {
    let len = t.runs.iter().map(|r| r.curve.len()).min().unwrap_or(0);
    let points = (0..len)
        .map(|g| {
            let v: Vec<f64> = t.runs.iter().map(|r| r.curve[g].1).collect();
            (
                t.runs[0].curve[g].0,
                stats::mean(&v),
                v.iter().cloned().fold(f64::INFINITY, f64::min),
                v.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            )
        })
        .collect();
    plots::Curve {
        label: format!("{} {}", t.net.id, t.net.name),
        points,
        paper_peak: paper_rows().get(t.net.id).map(|p| p.peak),
    }
}

/// Figure 1 and Figure 2 of a type's best run (its highest-peak genome), and its network.
pub(super) fn figures_for(name: &str, t: &TypeResult) -> Result<Output> {
    let mut out = Output::new();
    let r = t.best_run();
    let (rep, title) = replay_titled(t, r);
    let samples = &rep.samples[..=rep.end()];
    let frames = frame_indices(samples.len(), 8);
    let p = crate::phenotype::decode(&r.peak.genome, &r.spec.eval.readings, r.peak.weights_key());
    network::network_diagram(
        &mut out,
        &figure(&format!("{name}_network")),
        &network::NetDiagram {
            title: format!("Network of {title}"),
            p: &p,
            readings: &r.spec.eval.readings,
        },
    )?;
    plots::joint_angles(
        &mut out,
        &figure(&format!("{name}_figure1")),
        samples,
        &format!("Joint angles, {title}"),
        figure_window(&frames, r.spec.eval.model.network_dt),
    )?;
    stick_figure(&mut out, &format!("{name}_figure2"), &rep, r, &title)?;
    Ok(out)
}

/// A figure's stem below the report's folder.
fn figure(stem: &str) -> PathBuf {
    PathBuf::from("figures").join(stem)
}

/// The peak genome's trial replayed, and the title its figures carry.
pub(super) fn replay_titled(t: &TypeResult, r: &RunResult) -> (crate::replay::Replay, String) {
    let rep = replay(
        &r.peak.genome,
        r.peak.weights_key(),
        &r.spec.eval,
        r.spec.eval.steps,
    );
    let ending = if rep.ended_at.is_some() {
        format!(", fell at {:.2} s", rep.duration(&r.spec.eval))
    } else {
        ", upright at the end".to_string()
    };
    let title = match &r.trials {
        None => format!(
            "{} ({}), seed {}: fitness {:.2} m{ending}",
            t.net.id, t.net.name, r.seed, r.peak.fitness
        ),
        // a varied run: the figures show the nominal trial, the fitness is the worst trial's
        Some(v) => format!(
            "{} ({}), seed {}: fitness {:.2} m (worst of five trials); nominal trial {:.2} m{ending}",
            t.net.id, t.net.name, r.seed, r.peak.fitness, v.peak.each[0].1
        ),
    };
    (rep, title)
}

/// Figure 2 of a replayed trial: 8 stick frames spread over the trial to its end or fall.
pub(super) fn stick_figure(
    out: &mut Output,
    file: &str,
    rep: &crate::replay::Replay,
    r: &RunResult,
    title: &str,
) -> Result<()> {
    let samples = &rep.samples[..=rep.end()];
    let frames = frame_indices(samples.len(), 8);
    plots::stick_frames(
        out,
        &figure(file),
        samples,
        &frames,
        &r.spec.eval.model,
        &format!("Stick figures, {title}"),
    )
}

/// The gallery: Figure 2 of the best run (highest peak) of each census class that occurs,
/// as `figures/gallery_<class>_figure2`; returns its Markdown.
pub(super) fn gallery(out: &mut Output, types_res: &[TypeResult]) -> Result<String> {
    let mut best: Vec<(&'static str, &TypeResult, &RunResult)> = Vec::new();
    for t in types_res {
        for r in &t.runs {
            let Some(c) = r.census.as_ref() else { continue };
            match best.iter_mut().find(|b| b.0 == c.class) {
                Some(b) if r.peak.fitness > b.2.peak.fitness => *b = (c.class, t, r),
                Some(_) => {}
                None => best.push((c.class, t, r)),
            }
        }
    }
    best.sort_by_key(|b| super::census::CLASSES.iter().position(|c| *c == b.0));
    let rows = best
        .par_iter()
        .map(|(class, t, r)| {
            let file = format!("gallery_{}_figure2", class.replace([' ', '/'], "_"));
            let (rep, title) = replay_titled(t, r);
            let mut out = Output::new();
            stick_figure(&mut out, &file, &rep, r, &format!("{class}: {title}"))?;
            // the whole trial as an animated SVG (every 4th network step: 10 frames per s)
            let animation = format!("{}_animation.svg", file.trim_end_matches("_figure2"));
            let samples = &rep.samples[..=rep.end()];
            out.add(
                figure(&animation),
                plots::animation_svg(samples, &r.spec.eval.model, 4, &format!("{class}: {title}")).into_bytes(),
            );
            let c = r.census.as_ref().expect("classified");
            let text = format!(
                "### `{class}`: {} seed {}, {:.2} m, {} steps, {}\n\n![{class}](figures/{file}.png)\n\n![{class}, animated](figures/{animation})\n",
                t.net.id,
                r.seed,
                r.peak.fitness,
                c.steps,
                c.ending_text()
            );
            Ok((text, out))
        })
        .collect::<Result<Vec<(String, Output)>>>()?;
    let rows: Vec<String> = rows
        .into_iter()
        .map(|(text, files)| {
            out.extend(files);
            text
        })
        .collect();
    Ok(format!(
        "## Gallery of the census classes\n\nFigure 2 of the best run (highest peak) of each class that occurs among the runs' peak genomes, and its whole trial animated.\n\n{}",
        rows.join("\n")
    ))
}

/// Figure 1's readable window: 4 s around Figure 2's frames (s).
pub fn figure_window(frames: &[usize], dt: f64) -> (f64, f64) {
    // Figure 1 shows the span of Figure 2's frames (the whole trial by default), at least 1 s
    let first = frames.first().copied().unwrap_or(0) as f64 * dt;
    let last = frames.last().copied().unwrap_or(0) as f64 * dt;
    (first, last.max(first + 1.0))
}

/// `n` frames evenly spread over all `len` samples: the trial to its end or its fall (or
/// the window a replay was asked for), so that a 20 s trial shows its last seconds too.
pub fn frame_indices(len: usize, n: usize) -> Vec<usize> {
    let span = len.max(2) - 1;
    (0..n).map(|k| k * span / (n - 1).max(1)).collect()
}

/// The figures section: fitness curves, Figures 1-2 and the networks, the gallery.
pub(super) fn figures_section(
    md: &mut String,
    out: &mut Output,
    types_res: &[TypeResult],
) -> Result<()> {
    let curves: Vec<plots::Curve> = types_res.iter().map(curve_of).collect();
    plots::fitness_curves(out, std::path::Path::new("fitness_curves"), &curves)?;
    let _ = writeln!(md, "\n## Figures\n\n![fitness curves](fitness_curves.png)\n\nFitness curves: mean over runs of the best fitness so far (line) and its range over runs (band). The dashed line is the paper's Table 2 peak of the type, a maximum over its runs: compare it with the top of the band, not with the mean.\n");
    let gasnets: Vec<&TypeResult> = types_res
        .iter()
        .filter(|t| t.net.is_conventional_gasnet())
        .collect();
    let mut figure_runs: Vec<(String, &TypeResult)> = Vec::new();
    if let Some(best) = gasnets.iter().max_by(|a, b| a.peak().total_cmp(&b.peak())) {
        figure_runs.push(("best_gasnet".into(), best));
    }
    for t in types_res {
        figure_runs.push((t.net.id.to_string(), t));
    }
    for files in figure_runs
        .par_iter()
        .map(|(name, t)| figures_for(name, t))
        .collect::<Result<Vec<Output>>>()?
    {
        out.extend(files);
    }
    let gallery_md = gallery(out, types_res)?;
    if figure_runs.first().is_some_and(|f| f.0 == "best_gasnet") {
        let _ = writeln!(md, "Figure 1 (joint angles) and Figure 2 (stick figures) of the best conventional GasNet:\n\n![Figure 1](figures/best_gasnet_figure1.png)\n\n![Figure 2](figures/best_gasnet_figure2.png)\n\nIts network, with every gene that evolved (the plane and its connections; each node's bias, gain, self-connection and emission in the table):\n\n![network](figures/best_gasnet_network.png)\n\nThe same for the best run of every type: `figures/<type>_figure1.png`, `figures/<type>_figure2.png`, `figures/<type>_network.png` (and SVG).\n");
    }
    md.push_str(&gallery_md);
    Ok(())
}
