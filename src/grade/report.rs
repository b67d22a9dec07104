//! The class summary of `robo grade --report DIR`: a histogram of the points, the pass rate of every task
//! (both SVG), and `summary.md` with the numbers and the most common feedback of the failed tasks.

use std::collections::HashMap;
use std::fmt::Write;
use std::path::Path;

use super::{Outcome, StudentResult};
use crate::value::format_number;

/// Writes `points.svg`, `tasks.svg` and `summary.md` into `dir`.
pub fn write(dir: &Path, results: &[StudentResult]) -> std::io::Result<()> {
    crate::caps::write_output(&dir.join("points.svg"), histogram(results).as_bytes())?;
    crate::caps::write_output(&dir.join("tasks.svg"), pass_rates(results).as_bytes())?;
    crate::caps::write_output(&dir.join("summary.md"), summary(results).as_bytes())
}

const W: f64 = 640.0;
const H: f64 = 360.0;
const LEFT: f64 = 60.0;
const BOTTOM: f64 = 50.0;
const TOP: f64 = 40.0;

fn svg_open(title: &str) -> String {
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = write!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = write!(
        s,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
        W / 2.0,
        crate::plot::escape(title)
    );
    s
}

/// Bars at x positions with labels; heights as fractions of the tallest (`max`), y-axis ticks labelled.
fn bars(s: &mut String, values: &[(String, f64)], max: f64, y_label: &str, percent: bool) {
    let plot_w = W - LEFT - 20.0;
    let plot_h = H - TOP - BOTTOM;
    let base = H - BOTTOM;
    let _ = write!(s, r##"<line x1="{LEFT}" y1="{base}" x2="{}" y2="{base}" stroke="#333"/>"##, W - 20.0);
    let _ = write!(s, r##"<line x1="{LEFT}" y1="{TOP}" x2="{LEFT}" y2="{base}" stroke="#333"/>"##);
    // counts get whole-number ticks; percentages five of 20 %
    let (ticks, max) = if percent {
        (5, max)
    } else {
        let step = (max / 5.0).ceil().max(1.0);
        let ticks = (max / step).ceil().max(1.0);
        (ticks as usize, ticks * step)
    };
    for k in 0..=ticks {
        let v = max * k as f64 / ticks as f64;
        let y = base - plot_h * k as f64 / ticks as f64;
        let label =
            if percent { format!("{}%", format_number(v.round())) } else { format_number((v * 10.0).round() / 10.0) };
        let _ = write!(s, r##"<line x1="{}" y1="{y}" x2="{LEFT}" y2="{y}" stroke="#333"/>"##, LEFT - 4.0);
        let _ = write!(s, r#"<text x="{}" y="{}" text-anchor="end">{label}</text>"#, LEFT - 7.0, y + 4.0);
    }
    let _ = write!(
        s,
        r#"<text x="16" y="{}" text-anchor="middle" transform="rotate(-90 16 {})">{}</text>"#,
        TOP + plot_h / 2.0,
        TOP + plot_h / 2.0,
        crate::plot::escape(y_label)
    );
    let n = values.len().max(1) as f64;
    let slot = plot_w / n;
    for (i, (label, v)) in values.iter().enumerate() {
        let h = if max > 0.0 { plot_h * v / max } else { 0.0 };
        let x = LEFT + slot * i as f64 + slot * 0.15;
        let _ = write!(
            s,
            r##"<rect x="{x:.1}" y="{:.1}" width="{:.1}" height="{h:.1}" fill="#4c78a8"/>"##,
            base - h,
            slot * 0.7
        );
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"#,
            x + slot * 0.35,
            base + 16.0,
            crate::plot::escape(label)
        );
    }
}

fn histogram(results: &[StudentResult]) -> String {
    let max = results.first().map(StudentResult::max).unwrap_or(0.0);
    // one bar per whole point (at most 20 bars: then bins of equal width)
    let bins = (max.ceil() as usize + 1).clamp(1, 21);
    let width = if max > 0.0 { max / (bins - 1).max(1) as f64 } else { 1.0 };
    let mut counts = vec![0usize; bins];
    for r in results {
        let b = ((r.score() / width).round() as usize).min(bins - 1);
        counts[b] += 1;
    }
    let values: Vec<(String, f64)> = counts
        .iter()
        .enumerate()
        .map(|(i, c)| (format_number((i as f64 * width * 10.0).round() / 10.0), *c as f64))
        .collect();
    let tallest = counts.iter().copied().max().unwrap_or(0).max(1) as f64;
    let mut s = svg_open(&format!("points of {} students (of {})", results.len(), format_number(max)));
    bars(&mut s, &values, tallest, "students", false);
    let _ = write!(s, r#"<text x="{}" y="{}" text-anchor="middle">points</text>"#, LEFT + (W - LEFT) / 2.0, H - 12.0);
    s.push_str("</svg>\n");
    s
}

/// Per task: (id, pass rate in %, mean points, max points).
fn task_stats(results: &[StudentResult]) -> Vec<(String, f64, f64, f64)> {
    let Some(first) = results.first() else { return Vec::new() };
    (0..first.tasks.len())
        .map(|i| {
            let passed =
                results.iter().filter(|r| r.tasks.get(i).is_some_and(|t| t.outcome == Outcome::Passed)).count();
            let mean =
                results.iter().filter_map(|r| r.tasks.get(i)).map(|t| t.score).sum::<f64>() / results.len() as f64;
            (first.tasks[i].id.clone(), 100.0 * passed as f64 / results.len() as f64, mean, first.tasks[i].max)
        })
        .collect()
}

fn pass_rates(results: &[StudentResult]) -> String {
    let stats = task_stats(results);
    let values: Vec<(String, f64)> = stats.iter().map(|(id, rate, _, _)| (id.clone(), *rate)).collect();
    let mut s = svg_open("pass rate per task");
    bars(&mut s, &values, 100.0, "students right", true);
    let _ = write!(s, r#"<text x="{}" y="{}" text-anchor="middle">task</text>"#, LEFT + (W - LEFT) / 2.0, H - 12.0);
    s.push_str("</svg>\n");
    s
}

fn summary(results: &[StudentResult]) -> String {
    let mut out = String::new();
    let title = results.first().map(|r| r.title.as_str()).unwrap_or("");
    let _ = writeln!(out, "# {title}: class summary\n");
    let scores: Vec<f64> = results.iter().map(StudentResult::score).collect();
    let max = results.first().map(StudentResult::max).unwrap_or(0.0);
    let mean = if scores.is_empty() { 0.0 } else { scores.iter().sum::<f64>() / scores.len() as f64 };
    let mut sorted = scores.clone();
    sorted.sort_by(f64::total_cmp);
    let median = if sorted.is_empty() {
        0.0
    } else if sorted.len() % 2 == 1 {
        sorted[sorted.len() / 2]
    } else {
        (sorted[sorted.len() / 2 - 1] + sorted[sorted.len() / 2]) / 2.0
    };
    let round = |x: f64| format_number((x * 100.0).round() / 100.0);
    let _ = writeln!(
        out,
        "{} students · mean {} · median {} of {} points · {} files stopped early\n",
        results.len(),
        round(mean),
        round(median),
        format_number(max),
        results.iter().filter(|r| r.error.is_some()).count()
    );
    let _ = writeln!(out, "![points](points.svg)\n\n![pass rate per task](tasks.svg)\n");
    let _ = writeln!(out, "| task | right | mean points | of |\n|---|---|---|---|");
    for (id, rate, mean, max) in task_stats(results) {
        let _ = writeln!(out, "| {id} | {}% | {} | {} |", format_number(rate.round()), round(mean), format_number(max));
    }
    // the most common hints and mistakes of failed tasks
    let mut common: HashMap<String, usize> = HashMap::new();
    for t in results.iter().flat_map(|r| &r.tasks).filter(|t| t.outcome == Outcome::Failed) {
        for h in &t.hints {
            *common.entry(format!("{}: hint \"{h}\"", t.id)).or_default() += 1;
        }
        if let (true, Some(note)) = (t.hints.is_empty(), &t.note) {
            *common.entry(format!("{}: {note}", t.id)).or_default() += 1;
        }
    }
    let unanswered = results.iter().flat_map(|r| &r.tasks).filter(|t| t.outcome == Outcome::Unanswered).count();
    let mut common: Vec<(String, usize)> = common.into_iter().collect();
    common.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let _ = writeln!(out, "\n## Most common failures\n");
    if common.is_empty() {
        let _ = writeln!(out, "(no failed task matched a hint or a known mistake)");
    }
    for (what, n) in common.iter().take(10) {
        let _ = writeln!(out, "- {n}× {what}");
    }
    let _ = writeln!(out, "\nUnanswered tasks: {unanswered}");
    out
}
